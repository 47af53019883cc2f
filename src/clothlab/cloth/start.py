"""Start configurations of the benchmark (SPEC §2) for rectangular cloth.

Each configuration lays the cloth out (an initial state) and, where the benchmark describes a
procedure, drives it there with kinematic anchors before the settle:

- ``ft`` flat on the table, few wrinkles;
- ``fd`` folded in half twice (across the length, then across the width), on the table;
- ``cr`` crumpled: grasp a random point, lift it until the lowest point is more than
  0.10 m above the table, release, let it fall;
- ``pg1`` pre-grasped at one point (a corner by default), held in the air in front of the table;
- ``pg2`` pre-grasped at two points (the two corners of a short edge), held apart in front of it.

The pre-grasps hold vertices with kinematic anchors until the robots take over.

All randomness comes from the ``numpy.random.Generator`` passed in (seeded per trial).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from clothlab.cloth.folding import fold_over_line
from clothlab.cloth.mesh import ClothMesh
from clothlab.platform.table import TableCfg
from clothlab.registry import lookup
from clothlab.validate import require_non_negative, require_positive


@dataclass(frozen=True)
class StartCfg:
    """Parameters of the start-configuration procedures."""

    placement_jitter_m: float = 0.02
    """Random offset of the cloth's centre on the table for ``ft``/``fd``/``cr`` [m]."""
    yaw_jitter_rad: float = 0.05
    """Random rotation about z for ``ft``/``fd`` [rad]."""
    drop_clearance_m: float = 0.10
    """``cr``: the lowest point must be this far above the table when released [m]."""
    drop_margin_m: float = 0.03
    """``cr``: lift this much beyond the clearance before release, against swing [m]."""
    lift_speed_m_s: float = 1.0
    """Speed of anchored points while lifting or carrying [m/s]."""
    hold_height_m: float = 0.50
    """``pg1``/``pg2``: height of the held points above the table top [m]."""
    hold_front_offset_m: float = 0.15
    """``pg1``/``pg2``: distance of the held points in front of the table's front edge [m]."""
    hold_spread: float = 1.0
    """``pg2``: distance between the held points as a fraction of their rest distance [-]; below
    1 the held edge is pushed together, which the membrane resists (docs/forces.md)."""
    fold_gap_m: float = 0.008
    """``fd``: distance between folded layers [m] (a little more than the cloth thickness)."""
    lay_height_m: float = 0.01
    """Height above the table top at which a flat cloth is laid [m]."""

    def __post_init__(self) -> None:
        require_non_negative("placement jitter", self.placement_jitter_m, "m")
        require_non_negative("yaw jitter", self.yaw_jitter_rad, "rad")
        require_positive("drop clearance", self.drop_clearance_m, "m")
        require_non_negative("drop margin", self.drop_margin_m, "m")
        require_positive("lift speed", self.lift_speed_m_s, "m/s")
        require_positive("hold height", self.hold_height_m, "m")
        require_positive("hold spread", self.hold_spread)
        require_positive("fold gap", self.fold_gap_m, "m")
        require_positive("lay height", self.lay_height_m, "m")


@dataclass(frozen=True)
class StartConfiguration:
    """A registered start configuration."""

    code: str
    """The benchmark's code (``ft``, ``fd``, ``cr``, ``pg1``, ``pg2``)."""
    description: str
    """What it is, in words."""
    self_contact: bool
    """Whether it needs cloth–cloth contact (layers on layers)."""
    held_points: int
    """How many points are held when it is ready (0, 1 or 2)."""


START_CONFIGURATIONS: dict[str, StartConfiguration] = {
    s.code: s
    for s in (
        StartConfiguration("ft", "lying flat on the table, few wrinkles", False, 0),
        StartConfiguration("fd", "folded in half twice on the table", True, 0),
        StartConfiguration("cr", "crumpled: lifted by a random point and dropped", True, 0),
        StartConfiguration("pg1", "pre-grasped at one point (a corner)", False, 1),
        StartConfiguration("pg2", "pre-grasped at two corners of a short edge", False, 2),
    )
}


def get_start(code: str) -> StartConfiguration:
    """Look up a start configuration by its code."""
    return lookup(START_CONFIGURATIONS, code, "start configuration")


def _yaw(rng: np.random.Generator, cfg: StartCfg) -> np.ndarray:
    a = rng.uniform(-cfg.yaw_jitter_rad, cfg.yaw_jitter_rad)
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s], [s, c]])


def flat_on_table(
    mesh: ClothMesh, table: TableCfg, rng: np.random.Generator, cfg: StartCfg
) -> np.ndarray:
    """``(N, 3)`` positions of the cloth laid flat, centred on the table with seeded jitter."""
    offset = rng.uniform(-cfg.placement_jitter_m, cfg.placement_jitter_m, size=2)
    xy = mesh.rest_uv @ _yaw(rng, cfg).T + offset
    z = np.full(mesh.vertex_count, table.height_m + cfg.lay_height_m)
    return np.c_[xy, z]


def folded_on_table(
    mesh: ClothMesh, table: TableCfg, rng: np.random.Generator, cfg: StartCfg
) -> np.ndarray:
    """``(N, 3)`` positions of the cloth folded in half twice, centred on the table."""
    p = np.c_[mesh.rest_uv, np.zeros(mesh.vertex_count)]
    p = fold_over_line(p, np.zeros(2), np.array([1.0, 0.0]), cfg.fold_gap_m)
    p = fold_over_line(p, np.zeros(2), np.array([0.0, 1.0]), cfg.fold_gap_m)
    p[:, :2] -= 0.5 * (p[:, :2].min(axis=0) + p[:, :2].max(axis=0))
    offset = rng.uniform(-cfg.placement_jitter_m, cfg.placement_jitter_m, size=2)
    p[:, :2] = p[:, :2] @ _yaw(rng, cfg).T + offset
    p[:, 2] += table.height_m + cfg.lay_height_m
    return p


def held_vertices(code: str, mesh: ClothMesh) -> tuple[int, ...]:
    """The vertices a pre-grasped configuration holds (corners of the ``-u`` short edge).

    A garment is held at its collar (:data:`clothlab.cloth.garment_start.PREGRASP_POINTS`).
    """
    if hasattr(mesh, "points"):
        from clothlab.cloth.garment_start import PREGRASP_POINTS

        return tuple(mesh.vertex(n) for n in PREGRASP_POINTS.get(code, ()))
    corners = mesh.corners
    if code == "pg1":
        return (corners["-u-v"],)
    if code == "pg2":
        return (corners["-u-v"], corners["-u+v"])
    return ()


def hold_targets(code: str, mesh: ClothMesh, table: TableCfg, cfg: StartCfg) -> np.ndarray:
    """``(k, 3)`` where the held vertices of ``pg1``/``pg2`` are held, in front of the table."""
    y = -0.5 * table.width_m - cfg.hold_front_offset_m
    z = table.height_m + cfg.hold_height_m
    vertices = held_vertices(code, mesh)
    if len(vertices) == 1:
        return np.array([[0.0, y, z]])
    rest = np.linalg.norm(mesh.rest_uv[vertices[0]] - mesh.rest_uv[vertices[1]])
    half = 0.5 * cfg.hold_spread * rest
    return np.array([[-half, y, z], [half, y, z]])


def hanging(
    mesh: ClothMesh,
    held: tuple[int, ...],
    top: np.ndarray,
    across: np.ndarray,
    away: np.ndarray,
    floor_z: float,
    lay: float,
) -> np.ndarray:
    """``(N, 3)`` positions of the cloth hanging in a vertical plane below its held vertices.

    The material direction that points down is the one from the held vertices' centre towards the
    cloth's centre of area (a body hung from a point has its centre of mass below it). Material
    that would reach below ``floor_z + lay`` lies on the floor instead, continuing horizontally
    along ``away``: an isometric layout, so the cloth starts unstretched.

    Args:
        mesh: The cloth mesh.
        held: Vertices at the top (one, or two that define the top edge).
        top: World position of the held vertices' centre [m].
        across: Horizontal unit vector along which the material's across direction is laid.
        away: Horizontal unit vector along which cloth reaching the floor is laid on it.
        floor_z: Height of the floor [m].
        lay: Height above the floor at which cloth lying on it is placed [m].
    """
    uv = mesh.rest_uv
    anchor = uv[list(held)].mean(axis=0)
    down = uv.mean(axis=0) - anchor
    if len(held) == 2:  # perpendicular to the held edge, towards the cloth
        edge = uv[held[1]] - uv[held[0]]
        normal = np.array([-edge[1], edge[0]])
        down = normal if normal @ down >= 0 else -normal
    norm = np.linalg.norm(down)
    down = down / norm if norm > 1e-9 else np.array([1.0, 0.0])
    side = np.array([-down[1], down[0]])
    a = (uv - anchor) @ down
    b = (uv - anchor) @ side
    across = np.asarray(across, dtype=float) / np.linalg.norm(across)
    away = np.asarray(away, dtype=float) / np.linalg.norm(away)
    drop = top[2] - (floor_z + lay)
    z = top[2] - np.minimum(a, drop)
    run = np.maximum(a - drop, 0.0)
    return top + np.outer(b, across) + np.outer(run, away) + np.outer(z - top[2], [0.0, 0.0, 1.0])
