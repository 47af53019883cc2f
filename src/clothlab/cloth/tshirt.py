"""The T-shirt of Task 3 (partial dressing): a parametric flat shirt and its graded mesh.

The benchmark describes its T-shirts by four measures [m]: ``A`` the neck width (between the
two points where the neckline meets the shoulder seams), ``B`` the length from those neck points
down to the hem (fixed at 0.50), ``C`` the back neck drop and ``D`` the front neck drop. Each
neckline is a half-ellipse with semi-axes ``A/2`` across and ``D`` (front) or ``C`` (back) deep;
together they form the inner neck ring, of length ``L_n``, that scales the dressing heads
(:mod:`clothlab.platform.head`). Body width, sleeves and shoulder slope are not part of the
protocol; :class:`TShirtCfg` gives them defaults of a small adult shirt.

In material coordinates ``u`` runs across the shirt and ``v`` up, hem at ``v = 0`` and neck points
at ``v = B``; the ``*_left`` named points are on the ``-u`` side (the viewer's left looking at the
front panel from +w). The front and back panels share one outline apart from their necklines
and are joined along the shoulder/sleeve-top and side/sleeve-under seams; hem, cuffs and
neckline stay open. See ``docs/tshirt.md``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from clothlab.cloth.garment_mesh import SizeFn, mesh_panel, polygon_area, sample_curve
from clothlab.cloth.materials import get_material
from clothlab.cloth.mesh import ClothMesh
from clothlab.cloth.resolution import ResolutionCfg, get_resolution
from clothlab.errors import ConfigError
from clothlab.registry import lookup
from clothlab.validate import require_finite, require_range

__all__ = [
    "TSHIRTS",
    "GarmentMesh",
    "TShirtCfg",
    "custom_tshirt",
    "get_tshirt",
    "tshirt_mesh",
    "tshirt_mesh_for",
]

#: Protocol ranges of the measures [m]: A (neck width), C (back drop), D (front drop).
NECK_WIDTH_RANGE_M = (0.13, 0.25)
BACK_DROP_RANGE_M = (0.015, 0.05)
FRONT_DROP_RANGE_M = (0.07, 0.13)
#: The protocol fixes the length B [m]; accepted within this tolerance [m].
LENGTH_M = 0.50
LENGTH_TOLERANCE_M = 0.005

#: clothlab's choices for what the protocol leaves open (see ``docs/tshirt.md``).
SLEEVE_ANGLE_DEG = 35.0
"""Angle of the sleeve's top seam below the horizontal [deg]."""
SHOULDER_EXTENSION_M = 0.02
"""How far the shoulder point lies outside the side seam's line [m]."""
MIN_UNDER_SEAM_M = 0.03
"""Shortest accepted sleeve under seam, from the armpit to the cuff [m]."""
MIN_ARMPIT_HEIGHT_M = 0.15
"""Lowest accepted armpit, above the hem [m]."""
_SLEEVE_RAD = math.radians(SLEEVE_ANGLE_DEG)
_SLEEVE_COS_SIN = (math.cos(_SLEEVE_RAD), math.sin(_SLEEVE_RAD))

#: Growth of the target edge length with distance from the neckline [m per m].
GRADATION = 0.3
#: Segments on the neck ring per resolution preset (others: :data:`DEFAULT_NECK_CELLS`).
NECK_CELLS = {"coarse": 24, "default": 40, "fine": 80}
DEFAULT_NECK_CELLS = 40
#: Accepted body cell sizes [m]: coarser leaves the sleeves under ~3 cells across.
BODY_CELL_RANGE_M = (0.004, 0.05)
#: Smallest accepted neck cell [m].
MIN_NECK_CELL_M = 0.002


def _half_ellipse(half_width: float, drop: float, top: float, n: int, quarter: bool = False):
    """Dense neckline from the right neck point (``t = 0``) through its deepest point."""
    t = np.linspace(0.0, 0.5 * math.pi if quarter else math.pi, n + 1)
    return np.stack([half_width * np.cos(t), top - drop * np.sin(t)], axis=1)


def _line(a, b, n: int = 256) -> np.ndarray:
    return np.asarray(a) + np.linspace(0.0, 1.0, n + 1)[:, None] * (np.asarray(b) - np.asarray(a))


@dataclass(frozen=True)
class TShirtCfg:
    """A T-shirt laid flat: the protocol's measures A–D and clothlab's choices for the rest.

    Raises:
        ConfigError: A measure is outside the protocol's range, a free size is implausible, or
            the parts do not fit together; the message names the measure and what is accepted.
    """

    name: str
    """Registry name."""
    neck_width_m: float
    """A: distance between the neck points, where the neckline meets the shoulder seams [m]."""
    length_m: float
    """B: height of the neck points above the hem [m]; the protocol fixes it at 0.50."""
    back_drop_m: float
    """C: depth of the back neckline below the neck points [m]."""
    front_drop_m: float
    """D: depth of the front neckline below the neck points [m]."""
    body_width_m: float = 0.48
    """Flat width from side seam to side seam [m]."""
    sleeve_length_m: float = 0.17
    """Length of the sleeve's top seam, from the shoulder point to the cuff [m]."""
    sleeve_opening_m: float = 0.15
    """Flat width of the cuff [m]."""
    shoulder_drop_m: float = 0.04
    """How much lower the shoulder points are than the neck points [m]."""
    material: str = "cotton-jersey"
    """Name of a material in :data:`clothlab.cloth.materials.MATERIALS`."""
    collar_stretch_n_m: float | None = None
    """Membrane stretch and area stiffness of a neckband [N/m]: the triangles within
    ``collar_band_m`` of the neckline take it instead of the material's (real T-shirt collars are
    a rib-knit band, stretchier than the body's jersey). ``None``: the collar is body fabric."""
    collar_band_m: float = 0.02
    """Width of that neckband, measured from the neckline into each panel [m]."""
    measured_neck_length_m: float | None = None
    """``L_n`` measured on the real shirt [m], where known."""
    description: str = ""
    """Which real shirt this is."""

    def __post_init__(self) -> None:
        n = self.name
        for letter, what, value, (lo, hi) in (
            ("A", "neck width", self.neck_width_m, NECK_WIDTH_RANGE_M),
            ("C", "back neck drop", self.back_drop_m, BACK_DROP_RANGE_M),
            ("D", "front neck drop", self.front_drop_m, FRONT_DROP_RANGE_M),
        ):
            require_finite(f"T-shirt {n!r} {what} {letter}", value)
            if not lo <= value <= hi:
                raise ConfigError(
                    f"T-shirt {n!r}: {what} {letter} must lie in [{lo:g}, {hi:g}] m "
                    f"(the Task 3 protocol's range), got {value!r} m"
                )
        require_finite(f"T-shirt {n!r} length B", self.length_m)
        if abs(self.length_m - LENGTH_M) > LENGTH_TOLERANCE_M:
            raise ConfigError(
                f"T-shirt {n!r}: length B must be {LENGTH_M:g} m (±{LENGTH_TOLERANCE_M:g}); the "
                f"Task 3 protocol fixes it, got {self.length_m!r} m"
            )
        require_range(f"T-shirt {n!r} body width", self.body_width_m, 0.30, 0.80, "m")
        require_range(f"T-shirt {n!r} sleeve length", self.sleeve_length_m, 0.05, 0.40, "m")
        require_range(f"T-shirt {n!r} sleeve opening", self.sleeve_opening_m, 0.08, 0.30, "m")
        require_range(f"T-shirt {n!r} shoulder drop", self.shoulder_drop_m, 0.0, 0.10, "m")
        if self.measured_neck_length_m is not None:
            require_range(
                f"T-shirt {n!r} measured neck length L_n",
                self.measured_neck_length_m,
                0.2,
                0.8,
                "m",
            )
        get_material(self.material)
        if self.collar_stretch_n_m is not None:
            require_range(
                f"T-shirt {n!r} collar stretch stiffness", self.collar_stretch_n_m, 10.0, 1e5, "N/m"
            )
        require_range(f"T-shirt {n!r} collar band width", self.collar_band_m, 0.005, 0.05, "m")
        if self.neck_width_m > self.body_width_m - 0.10:
            raise ConfigError(
                f"T-shirt {n!r}: neck width A ({self.neck_width_m:g} m) must be at least 0.1 m "
                f"less than the body width ({self.body_width_m:g} m), so that the neck fits "
                "between the shoulders; widen body_width_m"
            )
        o = self.outline_uv()
        under = (o["cuff_bottom"][0] - o["armpit"][0]) / _SLEEVE_COS_SIN[0]  # < 0: none
        if under < MIN_UNDER_SEAM_M:
            raise ConfigError(
                f"T-shirt {n!r}: the sleeve is too short for its opening: its under seam would "
                f"be {max(under, 0.0):.3f} m long, less than {MIN_UNDER_SEAM_M:g} m; lengthen "
                "sleeve_length_m or narrow sleeve_opening_m"
            )
        if o["armpit"][1] < MIN_ARMPIT_HEIGHT_M:
            raise ConfigError(
                f"T-shirt {n!r}: the armpit would lie {o['armpit'][1]:.3f} m above the hem, "
                f"less than {MIN_ARMPIT_HEIGHT_M:g} m (the sleeve is too wide): narrow "
                "sleeve_opening_m or reduce shoulder_drop_m"
            )

    def outline_uv(self) -> dict[str, tuple[float, float]]:
        """Corners of the right half (``u > 0``) of a panel's outline, ``(u, v)`` [m].

        Keys: ``hem_corner``, ``armpit``, ``cuff_bottom``, ``cuff_top``, ``shoulder``, ``neck``;
        the left half is the mirror image ``u → -u``.
        """
        w, b, c, s = 0.5 * self.body_width_m, self.length_m, *_SLEEVE_COS_SIN
        shoulder = (w + SHOULDER_EXTENSION_M, b - self.shoulder_drop_m)
        cuff_top = (shoulder[0] + self.sleeve_length_m * c, shoulder[1] - self.sleeve_length_m * s)
        cuff_bottom = (
            cuff_top[0] - self.sleeve_opening_m * s,
            cuff_top[1] - self.sleeve_opening_m * c,
        )
        # The under seam runs parallel to the top seam, back from the cuff to the side seam.
        armpit = (w, cuff_bottom[1] + (cuff_bottom[0] - w) * s / c)
        return {
            "hem_corner": (w, 0.0),
            "armpit": armpit,
            "cuff_bottom": cuff_bottom,
            "cuff_top": cuff_top,
            "shoulder": shoulder,
            "neck": (0.5 * self.neck_width_m, b),
        }

    @property
    def neck_length_m(self) -> float:
        """Length of the design's inner neck ring, both half-ellipses [m] (numerically)."""
        a = 0.5 * self.neck_width_m
        return sum(
            float(np.linalg.norm(np.diff(_half_ellipse(a, d, 0.0, 4096), axis=0), axis=1).sum())
            for d in (self.front_drop_m, self.back_drop_m)
        )

    @property
    def area_m2(self) -> float:
        """Area of the flat shirt, both panels, one side each [m²]."""
        o = self.outline_uv()
        keys = ("hem_corner", "armpit", "cuff_bottom", "cuff_top", "shoulder", "neck")
        half = np.array([(0.0, 0.0), *(o[k] for k in keys), (0.0, self.length_m)])
        necks = 0.25 * math.pi * self.neck_width_m * (self.front_drop_m + self.back_drop_m)
        return 4.0 * polygon_area(half) - necks


_PRESETS = (  # name, A, B, C, D [m], measured L_n [m], the real shirt
    ("zara-l", 0.19, 0.50, 0.029, 0.10, 0.509, "Zara woman L, 100 % cotton"),
    ("hm-s", 0.154, 0.50, 0.025, 0.08, 0.40, "H&M man S, 100 % cotton"),
    ("hm-female-s", 0.19, 0.50, 0.045, 0.083, None, "H&M woman S, 95 % cotton 5 % elastane"),
)

#: The benchmark's T-shirts: the paper's two, and the protocol's third example.
TSHIRTS: dict[str, TShirtCfg] = {
    r[0]: TShirtCfg(*r[:5], measured_neck_length_m=r[5], description=r[6]) for r in _PRESETS
}


def get_tshirt(name: str) -> TShirtCfg:
    """Look up a registered T-shirt by name."""
    return lookup(TSHIRTS, name, "T-shirt")


def custom_tshirt(
    neck_width_m: float,
    length_m: float,
    back_drop_m: float,
    front_drop_m: float,
    **kwargs,
) -> TShirtCfg:
    """A T-shirt of measures A, B, C, D of the user's choosing (validated like the presets).

    Args:
        neck_width_m: A [m].
        length_m: B [m] (0.50).
        back_drop_m: C [m].
        front_drop_m: D [m].
        **kwargs: Further :class:`TShirtCfg` fields (``name``, ``body_width_m``, ...).
    """
    abcd = (neck_width_m, length_m, back_drop_m, front_drop_m)
    kwargs.setdefault("name", "tshirt-" + "-".join(f"{x:g}" for x in abcd))
    return TShirtCfg(
        neck_width_m=neck_width_m,
        length_m=length_m,
        back_drop_m=back_drop_m,
        front_drop_m=front_drop_m,
        **kwargs,
    )


@dataclass(frozen=True, kw_only=True)
class GarmentMesh(ClothMesh):
    """A garment of two panels sewn together, in its flat rest state.

    ``rest_uv`` holds both panels in the same material frame: they overlap, and a seam vertex is
    one vertex used by triangles of both. Front triangles are counter-clockwise seen from +w and
    back triangles clockwise, so the surface is consistently oriented with its outside facing +w
    on the front and -w on the back.

    Attributes:
        layer: ``(N,)`` int8: +1 front panel, -1 back panel, 0 seam vertex shared by both.
        neck_ring: The neckline boundary loop, each vertex once, closed implicitly: the front
            curve from ``neck_left`` to ``neck_right``, then the back curve back to ``neck_left``.
        points: Named vertices: ``neck_left``, ``neck_right``, ``collar_front``,
            ``collar_back``, ``shoulder_left``, ``shoulder_right``, ``hem_front``, ``hem_back``,
            ``cuff_left``, ``cuff_right`` (top corner of the cuff) and ``cr_grasp``.
        collar_faces: ``(F,)`` bool: the triangles of the neckband: those with a vertex on the
            neckline, and those whose centroid lies within :attr:`TShirtCfg.collar_band_m` of
            their own panel's neckline.
    """

    layer: np.ndarray
    neck_ring: tuple[int, ...]
    points: dict[str, int]
    collar_faces: np.ndarray

    def ring_length(self, positions: np.ndarray) -> float:
        """Length of the closed neck ring [m] for ``(N, 3)`` or ``(N, 2)`` vertex positions."""
        p = np.asarray(positions)[list(self.neck_ring)]
        return float(np.linalg.norm(p - np.roll(p, -1, axis=0), axis=1).sum())

    def flat_positions(self, gap_m: float = 0.0) -> np.ndarray:
        """``(N, 3)`` rest positions ``(u, v, w)`` with the front at ``w = +gap/2``, back below."""
        return np.column_stack([self.rest_uv, 0.5 * gap_m * self.layer.astype(float)])


def _neckline(cfg: TShirtCfg, drop: float) -> np.ndarray:
    """The whole neckline of depth ``drop`` (front or back) in material coordinates, densely."""
    return _half_ellipse(0.5 * cfg.neck_width_m, drop, cfg.length_m, 2048)


def _sizing(cfg: TShirtCfg, drop: float, body: float, neck: float) -> SizeFn:
    """Target edge length growing from ``neck`` on a neckline of depth ``drop`` to ``body``."""
    from scipy.spatial import cKDTree

    tree = cKDTree(_neckline(cfg, drop))
    reach = (body - neck) / GRADATION  # farther away the size is ``body`` (query gives inf)
    return lambda x: np.minimum(
        body, neck + GRADATION * tree.query(x, distance_upper_bound=reach * 1.001)[0]
    )


def tshirt_mesh(cfg: TShirtCfg, body_cell_m: float, neck_cell_m: float) -> GarmentMesh:
    """Mesh the flat T-shirt with edges of ``neck_cell_m`` at the neckline, ``body_cell_m`` away.

    The target edge length grows linearly with the distance from the neckline, by
    :data:`GRADATION` metres per metre, up to ``body_cell_m``. Each panel is meshed by
    :func:`clothlab.cloth.garment_mesh.mesh_panel` from one common sampling of the seams.

    Args:
        cfg: The T-shirt.
        body_cell_m: Target edge length far from the neck [m].
        neck_cell_m: Target edge length on the neckline [m], at most ``body_cell_m``.
    """
    require_range("T-shirt body cell", body_cell_m, *BODY_CELL_RANGE_M, "m")
    require_range("T-shirt neck cell", neck_cell_m, MIN_NECK_CELL_M, body_cell_m, "m")
    o = cfg.outline_uv()
    size_f = _sizing(cfg, cfg.front_drop_m, body_cell_m, neck_cell_m)
    size_b = _sizing(cfg, cfg.back_drop_m, body_cell_m, neck_cell_m)

    def size_seam(x):
        return np.minimum(size_f(x), size_b(x))

    # The right half from the hem's centre to the right neck point, common to both panels.
    pieces = (  # (from, to, is a seam, fewest segments)
        ((0.0, 0.0), o["hem_corner"], False, 1),
        (o["hem_corner"], o["armpit"], True, 1),
        (o["armpit"], o["cuff_bottom"], True, 1),
        (o["cuff_bottom"], o["cuff_top"], False, 2),
        (o["cuff_top"], o["shoulder"], True, 1),
        (o["shoulder"], o["neck"], True, 1),
    )
    pre, seam, starts = [], [], {}
    for a, b, is_seam, n_min in pieces:
        s = sample_curve(_line(a, b), size_seam, n_min)[:-1]
        starts[a] = len(pre)
        seam += [is_seam or bool(seam and seam[-1])] + [is_seam] * (len(s) - 1)
        pre += list(s)
    starts[o["neck"]] = len(pre)
    pre.append(np.asarray(o["neck"]))
    seam.append(True)
    q = len(pre) - 1

    panels = []
    for drop, size in ((cfg.front_drop_m, size_f), (cfg.back_drop_m, size_b)):
        curve = _half_ellipse(0.5 * cfg.neck_width_m, drop, cfg.length_m, 2048, quarter=True)
        chain = np.concatenate([np.asarray(pre), sample_curve(curve, size)[1:]])
        m = len(chain)
        loop = np.concatenate([chain, chain[-2:0:-1] * (-1.0, 1.0)])
        p, faces = mesh_panel(loop, size)
        panels.append((p, faces, m))
    (p_f, faces_f, m_f), (p_b, faces_b, m_b) = panels

    def pos(side: int, j: int, m: int) -> int:  # loop position of chain[j] on that side
        return j if side > 0 else 2 * m - 2 - j

    back_to_all = np.arange(len(p_b)) + len(p_f)
    for j in np.flatnonzero(seam):
        for side in (1, -1):
            back_to_all[pos(side, j, m_b)] = pos(side, j, m_f)
    new = np.ones(len(p_b), dtype=bool)
    new[back_to_all < len(p_f)] = False
    back_to_all[new] = len(p_f) + np.arange(new.sum())

    layer = np.concatenate([np.ones(len(p_f)), -np.ones(new.sum())]).astype(np.int8)
    for j in np.flatnonzero(seam):
        layer[[pos(1, j, m_f), pos(-1, j, m_f)]] = 0
    faces = np.concatenate([faces_f, back_to_all[faces_b[:, [0, 2, 1]]]]).astype(np.int32)
    front_ring = np.arange(q, 2 * m_f - 1 - q)[::-1]
    back_ring = back_to_all[np.arange(q + 1, 2 * m_b - 2 - q)]
    j_sh, j_cuff = starts[o["shoulder"]], starts[o["cuff_top"]]
    points = {
        "neck_left": pos(-1, q, m_f),
        "neck_right": q,
        "collar_front": m_f - 1,
        "collar_back": int(back_to_all[m_b - 1]),
        "shoulder_left": pos(-1, j_sh, m_f),
        "shoulder_right": j_sh,
        "hem_front": 0,
        "hem_back": int(back_to_all[0]),
        "cuff_left": pos(-1, j_cuff, m_f),
        "cuff_right": j_cuff,
    }
    # The protocol marks the crumpled start's grasp point in a figure only; clothlab's choice.
    points["cr_grasp"] = points["shoulder_left"]
    uv = np.concatenate([p_f, p_b[new]])
    front = np.arange(len(faces)) < len(faces_f)
    collar = np.zeros(len(faces), dtype=bool)
    for panel, drop in ((front, cfg.front_drop_m), (~front, cfg.back_drop_m)):
        centroids = uv[faces[panel]].mean(axis=1)
        collar[panel] = _near_curve(centroids, _neckline(cfg, drop), cfg.collar_band_m)
    collar |= np.isin(faces, np.concatenate([front_ring, back_ring])).any(axis=1)
    return GarmentMesh(
        rest_uv=uv,
        faces=faces,
        layer=layer,
        neck_ring=tuple(int(i) for i in np.concatenate([front_ring, back_ring])),
        points={k: int(v) for k, v in points.items()},
        collar_faces=collar,
    )


def _near_curve(points: np.ndarray, curve: np.ndarray, distance_m: float) -> np.ndarray:
    """Whether each of ``(M, 2)`` points lies within ``distance_m`` of a densely sampled curve."""
    from scipy.spatial import cKDTree

    d, _ = cKDTree(curve).query(points, distance_upper_bound=distance_m)
    return np.isfinite(d)


def tshirt_mesh_for(cfg: TShirtCfg, resolution: ResolutionCfg | str = "default") -> GarmentMesh:
    """Mesh a T-shirt at a resolution preset.

    The body cell is the preset's ``cell_size_m`` (at most 5 cm); the neck cell is
    ``min(body cell, cfg.neck_length_m / n)`` with ``n`` from :data:`NECK_CELLS` (24 on
    ``coarse``, 40 on ``default``, 80 on ``fine``, 40 for other presets).
    """
    res = get_resolution(resolution) if isinstance(resolution, str) else resolution
    body = min(res.cell_size_m, BODY_CELL_RANGE_M[1])
    n = NECK_CELLS.get(res.name, DEFAULT_NECK_CELLS)
    return tshirt_mesh(cfg, body, min(body, cfg.neck_length_m / n))
