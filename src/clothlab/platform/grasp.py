"""The grasp model: a pinch that holds the cloth between the pads, bounded by friction.

Closing a gripper captures the cloth vertices inside the pads' closing volume (a box in the tool
frame: the pads' width and length, and the closing gap); if there is none, the pads close on the
cloth surface between vertices and the nearest triangle inside the volume is held by its three
vertices (:func:`captured_surface`); with ``GraspCfg.patch`` a pinch that caught one or two
vertices holds a caught vertex's one-ring with them, so that the hold carries torque
(:func:`pinch_patch`). Captured vertices are held rigidly in
the tool frame (kinematic anchors that follow the hand every frame) — a pinch that does not
creep, unlike a frictional pinch in VBD (Newton issue #3943: its friction vanishes at zero slip).

The hold is bounded the way a real pinch is: the pads press with the grip force ``F_g`` from both
sides, so friction can carry at most ``2 μ F_g`` in the pad plane. The hold force is the converged
reaction of the captured vertices (:mod:`clothlab.platform.equilibrium`); when its in-plane part
exceeds the bound the grasp slips: in ``release`` mode the cloth is let go (a lost grasp), in
``slide`` mode it is let go and whatever lies between the pads is captured again on the next
frame, so an edge slides through a loosely closed gripper.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from clothlab.errors import ConfigError
from clothlab.robots.spec import GripperSpec
from clothlab.validate import require_positive, require_range

SLIP_MODES = ("release", "slide")


@dataclass(frozen=True)
class GraspCfg:
    """Geometry and friction of a pinch grasp."""

    pad_half_width_m: float = 0.011
    """Half width of a pad across the fingers (tool x) [m] (stock Panda pad ≈ 2.2 cm)."""
    pad_half_length_m: float = 0.012
    """Half length of a pad along the fingers (tool z) [m]."""
    capture_half_gap_m: float = 0.012
    """Cloth within this distance of the closing plane (tool y = 0) is between the pads [m]."""
    slip: str = "release"
    """What a slip does: ``release`` (the grasp is lost) or ``slide`` (recapture next frame)."""
    surface: bool = True
    """When no vertex lies between the pads, pinch the cloth surface there: hold the three
    vertices of the triangle the pads close on (a mesh coarser than the pads has no vertex in
    most pinches; the whole triangle is then held rigidly — stiffer than a real pinch)."""
    patch: bool = False
    """A pinch holds an area: where the closing volume holds one or two vertices, the mesh
    neighbours of the one nearest the tool centre point (its one-ring, about one cell round it)
    are held with them (:func:`pinch_patch`). One held vertex is a ball joint that carries no
    torque: a T-shirt hung from one such pinch spun about the vertical at a steady 13°/s for
    the 16 s measured, where a real pinch's pads stop the turn; held by its one-ring it came to
    rest within 3 s (docs/robots.md, grasping). Off by default: the score sheets of Tasks 1 and
    2 and the textile datasets were made without it."""
    patch_turns: bool = False
    """Whether a patch (``patch``) turns with the hand. False: it follows the tool centre
    point's position and keeps the orientation it was caught in: a one-ring of a coarse mesh is
    wider than the pads, and turning it rigidly would impose the wrist's rotation on more cloth
    than real pads hold (a judgement; docs/robots.md, grasping)."""

    def __post_init__(self) -> None:
        require_positive("pad half width", self.pad_half_width_m, "m")
        require_positive("pad half length", self.pad_half_length_m, "m")
        require_positive("capture half gap", self.capture_half_gap_m, "m")
        if self.slip not in SLIP_MODES:
            raise ConfigError(
                f"unknown slip mode {self.slip!r}; choose one of: {', '.join(SLIP_MODES)}"
            )

    @classmethod
    def flat(cls) -> GraspCfg:
        """Wide flat pads for textile strips (Paper D): 8.5 cm across, 2 cm along the strip."""
        return cls(pad_half_width_m=0.0425, pad_half_length_m=0.01, capture_half_gap_m=0.012)


def captured(
    positions: np.ndarray, tool_p: np.ndarray, tool_r: np.ndarray, cfg: GraspCfg
) -> np.ndarray:
    """Indices of vertices inside the closing volume of a tool pose (position, rotation)."""
    local = (positions - tool_p) @ tool_r  # world → tool coordinates
    inside = (
        (np.abs(local[:, 0]) <= cfg.pad_half_width_m)
        & (np.abs(local[:, 1]) <= cfg.capture_half_gap_m)
        & (np.abs(local[:, 2]) <= cfg.pad_half_length_m)
    )
    return np.flatnonzero(inside)


def _closest_on_segments(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ab = b - a
    t = np.clip(((p - a) * ab).sum(axis=1) / np.maximum((ab * ab).sum(axis=1), 1e-18), 0.0, 1.0)
    return a + t[:, None] * ab


def closest_points_on_triangles(p: np.ndarray, tri: np.ndarray) -> np.ndarray:
    """``(F, 3)`` closest point of each triangle ``tri`` ``(F, 3, 3)`` to the point ``p``."""
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    n = np.cross(b - a, c - a)
    nn = np.maximum((n * n).sum(axis=1), 1e-24)
    proj = p - (((p - a) * n).sum(axis=1) / nn)[:, None] * n
    inside = np.ones(len(tri), dtype=bool)
    for u, v in ((a, b), (b, c), (c, a)):  # the projection is on the inner side of every edge
        inside &= (np.cross(v - u, proj - u) * n).sum(axis=1) >= 0.0
    cands = np.stack([_closest_on_segments(np.broadcast_to(p, a.shape), u, v)
                      for u, v in ((a, b), (b, c), (c, a))], axis=1)  # fmt: skip
    d = np.linalg.norm(cands - p, axis=2)
    edge = cands[np.arange(len(tri)), d.argmin(axis=1)]
    return np.where(inside[:, None], proj, edge)


def captured_surface(
    positions: np.ndarray, faces: np.ndarray, tool_p: np.ndarray, tool_r: np.ndarray,
    cfg: GraspCfg, half_opening_m: float | None = None,
) -> np.ndarray:  # fmt: skip
    """The vertices of the triangle the pads close on, or none (no surface between the pads).

    A triangle is between the pads when its point closest to the tool centre point lies in the
    closing volume — the pads' width and length, and across them the open fingers' half
    opening ``half_opening_m`` (default the capture gap): closing fingers sweep a sheet that
    hangs anywhere between them into the pinch. Of those, the nearest triangle is pinched.
    """
    gap = cfg.capture_half_gap_m if half_opening_m is None else half_opening_m
    tri = positions[faces]
    near = np.linalg.norm(tri - tool_p, axis=2).min(axis=1) <= np.linalg.norm(
        tri - tri[:, :1], axis=2
    ).max(axis=1) + np.linalg.norm([cfg.pad_half_width_m, cfg.pad_half_length_m])  # cheap cull
    idx = np.flatnonzero(near)
    if not idx.size:
        return np.zeros(0, dtype=np.int64)
    closest = closest_points_on_triangles(np.asarray(tool_p, dtype=float), tri[idx])
    local = (closest - tool_p) @ tool_r
    inside = (
        (np.abs(local[:, 0]) <= cfg.pad_half_width_m)
        & (np.abs(local[:, 1]) <= gap)
        & (np.abs(local[:, 2]) <= cfg.pad_half_length_m)
    )
    if not inside.any():
        return np.zeros(0, dtype=np.int64)
    dist = np.linalg.norm(closest - tool_p, axis=1)
    best = idx[np.flatnonzero(inside)[np.argmin(dist[inside])]]
    return np.asarray(faces[best], dtype=np.int64)


def pinch_patch(inside: np.ndarray, positions: np.ndarray, faces: np.ndarray,
                tool_p: np.ndarray) -> np.ndarray:  # fmt: skip
    """``GraspCfg.patch``'s pinch: the vertex indices it holds.

    A pinch of one or two vertices gets the one-ring of the one nearest ``tool_p`` (sorted);
    any other pinch (none, or three and more, as a surface triangle) is returned as it is. The
    rule counts vertices, not their spread: three caught vertices of stacked layers, as in a
    crumpled pile, get no ring.
    """
    inside = np.asarray(inside, dtype=np.int64)
    if not 1 <= inside.size < 3:
        return inside
    centre = inside[np.argmin(np.linalg.norm(positions[inside] - tool_p, axis=1))]
    ring = np.asarray(faces)[(np.asarray(faces) == centre).any(axis=1)].ravel()
    return np.union1d(inside, ring).astype(np.int64)


def slip_bound_n(gripper: GripperSpec, grip_force_n: float) -> float:
    """Largest in-plane hold force of a two-pad pinch, ``2 μ F_g`` [N]."""
    require_range("grip force", grip_force_n, 0.0, gripper.grip_force_max_n, "N")
    return 2.0 * gripper.pad_friction * grip_force_n


def slips(hold_force_n: np.ndarray, tool_r: np.ndarray, bound_n: float) -> bool:
    """Whether a pinch with in-plane capacity ``bound_n`` lets go under ``hold_force_n``."""
    return in_plane(hold_force_n, tool_r) > bound_n


def in_plane(force: np.ndarray, tool_r: np.ndarray) -> float:
    """Magnitude of a force's part in the pad plane (tool x–z) [N]; tool y is the pad normal."""
    local = tool_r.T @ force
    return float(np.hypot(local[0], local[2]))
