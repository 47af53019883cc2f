"""The dressing head in the cloth world: where it stands, its collider, its distance field.

The protocol fixes the head's shape (:class:`~clothlab.platform.head.HeadCfg`) and lets the user
place it anywhere in the robots' workspace, fixed. clothlab stands it on a podium on the table
top (:class:`HeadPlacementCfg`): the crown is at a fixed height, so the small and the big head
present their tops at the same place to the robots and the podium makes up the difference.

Collider: the head's top part — crown hemisphere, 15 mm cylinder, lower hemisphere — is exactly
a capsule above the cut plane, and Newton's capsule is an exact signed-distance primitive, so the
cloth meets the true surface wherever dressing happens. Below the cut plane the capsule's round
bottom stands in for the flat cut face (it reaches ``R − 20 mm`` lower), and a cone for the
5 mm-tipped stand; a box is the podium. :func:`head_distance` is the same solid's distance field
in numpy (contacts for the force sensing, clearances, the success test).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from clothlab.errors import ConfigError
from clothlab.platform.head import HeadCfg
from clothlab.validate import require_positive, require_range

#: Labels of the head's collider shapes in the Newton model.
HEAD_SHAPES = ("head", "head_stand", "head_podium")


@dataclass(frozen=True)
class HeadPlacementCfg:
    """A benchmark head fixed on a podium on the table top."""

    head: HeadCfg = field(default_factory=HeadCfg)
    """The head (size and the T-shirt's neck length L_n)."""
    xy_m: tuple[float, float] = (0.0, -0.05)
    """World x, y of the head's axis [m]: 0.40 m in front of the dressing team's bases, between
    them (:data:`clothlab.robots.mjcf.TEAMS` ``panda-pair-dressing``)."""
    crown_height_m: float = 0.25
    """Height of the crown above the table top [m]. The paper's crown was 0.38 m above its
    robots' bases; lower here so that the hands can hold the 0.5 m T-shirt clear above it
    within the Pandas' reach (0.855 m) with the bases 0.83 m apart."""
    podium_half_size_m: float = 0.02
    """Half side of the square podium under the stand [m] (the protocol allows a custom stand
    narrower than the head)."""
    friction: float = 0.3
    """Coulomb friction of the printed head's surface (PLA) against cloth [-]."""

    def __post_init__(self) -> None:
        require_range("crown height", self.crown_height_m, 0.05, 1.5, "m")
        require_positive("podium half size", self.podium_half_size_m, "m")
        require_range("head friction", self.friction, 0.0, 2.0)
        if self.podium_height_m < 0.0:
            raise ConfigError(
                f"the {self.head.size} head is {self.head.height_m:.3f} m tall, above the crown "
                f"height {self.crown_height_m} m; raise crown_height_m"
            )
        if 2 * self.podium_half_size_m >= self.head.diameter_m:
            raise ConfigError("the podium must be narrower than the head (protocol)")

    @classmethod
    def from_dict(cls, d: dict) -> HeadPlacementCfg:
        """The placement a recording's metadata holds (``dataclasses.asdict`` of one)."""
        d = dict(d)
        return cls(**{**d, "head": HeadCfg(**d["head"]), "xy_m": tuple(d["xy_m"])})

    @property
    def podium_height_m(self) -> float:
        """Height of the podium between the table top and the stand's base [m]."""
        return self.crown_height_m - self.head.height_m

    def base_z(self, table_height_m: float) -> float:
        """World z of the stand's base (the head's own z = 0) [m]."""
        return table_height_m + self.podium_height_m

    def frame(self, table_height_m: float) -> np.ndarray:
        """World position of the head's own origin (axis on the stand's base) [m]."""
        return np.array([*self.xy_m, self.base_z(table_height_m)])

    def capsule(self, table_height_m: float) -> tuple[np.ndarray, np.ndarray, float]:
        """The top part as a capsule: world segment ends (bottom, top) [m] and radius [m]."""
        h, o = self.head, self.frame(table_height_m)
        lo = o + np.array([0.0, 0.0, h.z_cylinder_bottom_m])
        hi = o + np.array([0.0, 0.0, h.z_cylinder_top_m])
        return lo, hi, h.radius_m

    def planes(self, table_height_m: float) -> dict[str, float]:
        """World z of the head's planes: ``crown``, ``cut`` (the top part's lower plane) [m]."""
        o = self.base_z(table_height_m)
        return {"crown": o + self.head.z_crown_m, "cut": o + self.head.z_cut_m}


def add_head(builder, placement: HeadPlacementCfg, table_height_m: float, wp, shape_cfg) -> None:
    """Add the head, its stand and its podium to a Newton builder as static colliders."""
    h = placement.head
    cfg = shape_cfg.copy()
    cfg.mu = placement.friction
    x, y = placement.xy_m
    z0 = placement.base_z(table_height_m)
    zc = z0 + 0.5 * (h.z_cylinder_bottom_m + h.z_cylinder_top_m)
    q = wp.quat_identity()
    half = 0.5 * h.cylinder_height_m
    builder.add_shape_capsule(-1, xform=wp.transform((x, y, zc), q), radius=h.radius_m,
                              half_height=half, cfg=cfg, label="head")  # fmt: skip
    builder.add_shape_cone(-1, xform=wp.transform((x, y, z0 + 0.5 * h.cone_height_m), q),
                           radius=h.cone_base_radius_m, half_height=0.5 * h.cone_height_m,
                           cfg=cfg, label="head_stand")  # fmt: skip
    if placement.podium_height_m > 1e-4:
        s, ph = placement.podium_half_size_m, placement.podium_height_m
        builder.add_shape_box(-1, xform=wp.transform((x, y, table_height_m + 0.5 * ph), q),
                              hx=s, hy=s, hz=0.5 * ph, cfg=cfg, label="head_podium")  # fmt: skip


def _segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Distance of points ``p`` to segment ``ab`` and the unit directions from it."""
    ab = b - a
    t = np.clip((p - a) @ ab / max(float(ab @ ab), 1e-18), 0.0, 1.0)
    d = p - (a + t[:, None] * ab)
    n = np.linalg.norm(d, axis=1)
    return n, d / np.maximum(n, 1e-12)[:, None]


def head_distance(
    placement: HeadPlacementCfg, table_height_m: float, points: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Signed distance of points to the head solid (negative inside) and outward normals.

    Exact for the top part (the capsule) and the podium box's sides; the stand is a cone whose
    distance is taken horizontally (within a few per cent where the cloth can reach it).

    Args:
        placement: The head.
        table_height_m: The table top's height [m].
        points: ``(N, 3)`` world points [m].

    Returns:
        ``(N,)`` distances [m] and ``(N, 3)`` unit outward normals.
    """
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    lo, hi, r = placement.capsule(table_height_m)
    d_cap, n_cap = _segment_distance(p, lo, hi)
    d_cap = d_cap - r
    h, o = placement.head, placement.frame(table_height_m)
    rel = p - o
    rho = np.linalg.norm(rel[:, :2], axis=1)
    radial = np.c_[rel[:, :2] / np.maximum(rho, 1e-12)[:, None], np.zeros(len(p))]
    z = np.clip(rel[:, 2], 0.0, h.z_cut_m)
    cone_r = (
        h.cone_base_radius_m + (h.cone_tip_radius_m - h.cone_base_radius_m) * z / h.cone_height_m
    )
    d_cone = np.where((rel[:, 2] >= 0) & (rel[:, 2] <= h.z_cut_m), rho - cone_r, np.inf)
    s, top = placement.podium_half_size_m, placement.podium_height_m
    z_world = p[:, 2] - table_height_m
    box = np.maximum(np.abs(rel[:, :2]).max(axis=1) - s, 0.0)
    d_pod = np.where((z_world >= 0) & (z_world <= top), box, np.inf)
    d = np.minimum(np.minimum(d_cap, d_cone), d_pod)
    n = np.where((d == d_cap)[:, None], n_cap, radial)
    return d, n


def head_contacts(
    placement: HeadPlacementCfg, table_height_m: float, positions: np.ndarray, reach_m: float
) -> tuple[np.ndarray, np.ndarray]:
    """Vertices within ``reach_m`` of the head's surface, and the head's normals there."""
    d, n = head_distance(placement, table_height_m, positions)
    idx = np.flatnonzero(d <= reach_m)
    return idx, n[idx]


def head_obstacles(placement: HeadPlacementCfg, table_height_m: float) -> tuple:
    """The head as MuJoCo obstacles of the team model: top-part capsule, stand, podium.

    The IK keeps the forearms off them, and :func:`robot_head_clearance` measures every robot
    geom's distance to them. The stand is a capsule as wide as the cone's base (conservative).
    """
    from clothlab.robots.mjcf import BoxCfg, CapsuleCfg

    lo, hi, r = placement.capsule(table_height_m)
    o, h = placement.frame(table_height_m), placement.head
    stand_r = h.cone_base_radius_m
    out = [
        CapsuleCfg("head", tuple(lo), tuple(hi), r),
        CapsuleCfg(
            "head_stand",
            tuple(o + np.array([0.0, 0.0, stand_r])),
            tuple(o + np.array([0.0, 0.0, h.z_cut_m])),
            stand_r,
        ),
    ]
    if placement.podium_height_m > 1e-4:
        s, ph = placement.podium_half_size_m, placement.podium_height_m
        out.append(
            BoxCfg("head_podium", (*placement.xy_m, table_height_m + 0.5 * ph), (2 * s, 2 * s, ph))
        )
    return tuple(out)


def head_geoms(team_model) -> list[int]:
    """Geom ids of the head's obstacles in a team model (empty if it has none)."""
    return [team_model.model.geom(n).id for n in HEAD_SHAPES if _has_geom(team_model.model, n)]


def robot_head_clearance(
    team_model, qpos: np.ndarray, margin_m: float = 0.05, heads: list[int] | None = None
) -> tuple[float, str]:
    """Smallest distance between any robot collision geom and the head's obstacles.

    Args:
        team_model: A :class:`~clothlab.robots.mjcf.TeamModel` built with :func:`head_obstacles`.
        qpos: The team's joint positions.
        margin_m: Distances beyond this are reported as this [m].
        heads: The head's geom ids (:func:`head_geoms`), looked up once by a caller that asks
            every frame; looked up here if not given.

    Returns:
        ``(distance [m], member prefix)`` of the closest pair (``""`` when all are beyond
        the margin); negative distances are penetrations.
    """
    import mujoco

    m, d = team_model.model, team_model.data
    d.qpos[:] = qpos
    mujoco.mj_kinematics(m, d)
    heads = head_geoms(team_model) if heads is None else heads
    best, who = margin_m, ""
    fromto = np.zeros(6)
    for prefix, mem in team_model.members.items():
        for g in (*mem.hand_geoms, *mem.body_geoms):
            for h in heads:
                dist = mujoco.mj_geomDistance(m, d, g, h, margin_m, fromto)
                if dist < best:
                    best, who = float(dist), prefix
    return best, who


def _has_geom(model, name: str) -> bool:
    try:
        model.geom(name)
    except KeyError:
        return False
    return True


#: Colour of the printed head in the top view (BGR; not blue-dominant like the cloth).
HEAD_BGR = (60, 200, 240)


def hidden_faces(
    placement: HeadPlacementCfg, table_height_m: float, positions, faces
) -> np.ndarray:
    """``(F,)`` True for triangles the head hides from the top camera (centroid under it)."""
    p = np.asarray(positions, dtype=float)[np.asarray(faces)]
    c = p.mean(axis=1)
    rel = c[:, :2] - np.asarray(placement.xy_m)
    rho = np.linalg.norm(rel, axis=1)
    inside = rho < placement.head.radius_m
    top = placement.frame(table_height_m)[2] + _surface_height(placement.head, rho)
    return inside & (c[:, 2] < top)


def _surface_height(head: HeadCfg, rho: np.ndarray) -> np.ndarray:
    """Height of the head's top surface above its base at radius ``rho`` (inside the radius)."""
    r = head.radius_m
    return head.z_cylinder_top_m + np.sqrt(np.clip(r * r - rho * rho, 0.0, None))


def paint_head(view, placement: HeadPlacementCfg) -> np.ndarray:
    """The top view's image with the head painted where no (visible) cloth covers it."""
    img = view.image.copy()
    h, w = img.shape[:2]
    x0, y0 = view.origin_xy
    mpp = view.metres_per_pixel
    cols = x0 + (np.arange(w) + 0.5) * mpp
    rows = y0 - (np.arange(h) + 0.5) * mpp
    dx = cols[None, :] - placement.xy_m[0]
    dy = rows[:, None] - placement.xy_m[1]
    disc = dx * dx + dy * dy < placement.head.radius_m**2
    img[disc & ~view.cloth_mask] = HEAD_BGR
    return img


def top_view_with_head(positions, faces, table, placement: HeadPlacementCfg | None):
    """The top camera's view of a cloth state with the head, as the robots see it.

    The head hides the cloth under it (:func:`hidden_faces`) and is painted where no cloth
    covers it (:func:`paint_head`); without a head it is the plain top view.

    Args:
        positions: ``(N, 3)`` world vertex positions [m].
        faces: ``(F, 3)`` triangles.
        table: The table (:class:`~clothlab.platform.table.TableCfg`).
        placement: The head, or None.

    Returns:
        ``(image, view)``: the BGR picture and the :class:`~clothlab.cloth.measure.topview.TopView`
        it came from (pixel size, origin, masks).
    """
    from clothlab.cloth.measure.topview import render_top_view

    faces = np.asarray(faces)
    if placement is not None:
        faces = faces[~hidden_faces(placement, table.height_m, positions, faces)]
    view = render_top_view(positions, faces, table)
    return (view.image if placement is None else paint_head(view, placement)), view
