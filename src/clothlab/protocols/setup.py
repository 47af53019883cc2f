"""A trial's world in its start configuration, with the task's robot team in it.

Cloth on the table (``ft``, ``fd``, ``cr``): the start procedure of :mod:`clothlab.cloth.settle`
runs on the cloth alone (seeded), and the trial world — cloth, table and robots — starts from its
settled state. Pre-grasped (``pg2``, ``pg1``): the robots hold the cloth from the start. The
protocol does not say where the cloth is held, so the strategy may say (``Strategy.setup``); by
default the grasped points — the two corners of a long edge (pg2), or one corner of it (pg1) —
are above the table's centre, high enough for the cloth to hang clear of it; the team's IK
puts the hands there, the grippers close on the corners, and the cloth settles in the robots'
hands before the trial's clock starts (``TrialSetup.settle_s``). Nothing of this setup counts as
execution time.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from clothlab.errors import ClothlabError
from clothlab.validate import require_positive


@dataclass(frozen=True)
class TrialSetupCfg:
    """How a trial's start configuration is set up with robots."""

    hold_clearance_m: float = 0.08
    """pg1/pg2: the hanging cloth's lowest point starts this far above the table top (or
    ``hold_base_z_m``) [m] ..."""
    hold_height_max_m: float = 0.60
    """... unless that puts the hold higher than this above it; then the cloth's lower part
    lies on the table (the arms' reach bounds the hold) [m]."""
    hold_centre_xy_m: tuple[float, float] = (0.0, 0.0)
    """pg1/pg2: world x, y of the held edge's centre (pg2) or the point the lone held corner is
    offset from (pg1) [m]; the table's centre by default. Held outside the table's footprint,
    cloth reaching the floor lies on it away from the table."""
    pg1_offset_m: float = 0.30
    """pg1: the held corner is this far from ``hold_centre_xy_m`` towards -x (its robot) [m]."""
    hold_jitter_m: float = 0.02
    """pg1/pg2: seeded random offset of the hold in x and y, within ± this [m] ..."""
    hold_yaw_jitter_rad: float = 0.05
    """... and of the held edge's heading about z, within ± this [rad] (trials differ as real
    hand-overs do)."""
    settle_s: float = 0.5
    """pg1/pg2: the robots hold still this long before the trial's clock starts [s]."""
    pregrasp_points: tuple[str, ...] = ()
    """Garments: the named points (``collar_front``…) a pre-grasped start holds, first the
    left member's; empty for :data:`clothlab.cloth.garment_start.PREGRASP_POINTS`."""
    opening_m: float = 0.0
    """Garments held at two points: the panels hang this far apart at the collar, held open
    (:func:`~clothlab.cloth.garment_start.garment_held_open`); 0 hangs them together [m]."""
    hold_base_z_m: float | None = None
    """pg1/pg2: the world height the hold's height is measured from, in place of the table top
    (``hold_clearance_m`` then keeps the lowest point that far above it, ``hold_height_max_m``
    bounds the hold above it): a hold where the arms reach it in every layout [m]; None: the
    table top."""
    lean_rad: float | None = None
    """Pandas: hold with the tools leaning this far towards the other hand (or, holding one
    point, the other robot) (:func:`~clothlab.robots.motion.leaning_down_pose`) [rad]; None for
    :func:`~clothlab.robots.motion.grasp_pose`."""
    patch_pinch: bool = False
    """Every hand in the trial (the pre-grasp and every later grasp) pinches a patch
    (``GraspCfg.patch`` on the robot's pads). The protocol runner sets it per task
    (:func:`clothlab.protocols.runner.patch_pinch`), whatever a strategy's setup says."""

    def __post_init__(self) -> None:
        require_positive("hold clearance", self.hold_clearance_m, "m")
        require_positive("hold height", self.hold_height_max_m, "m")
        require_positive("settle time", self.settle_s, "s")
        if self.hold_base_z_m is not None:
            require_positive("hold base height", self.hold_base_z_m, "m")


def hold_base_z(cfg: TrialSetupCfg, table_height_m: float) -> float:
    """The height a setup's hold is measured from [m]: its ``hold_base_z_m``, or the table top."""
    return table_height_m if cfg.hold_base_z_m is None else cfg.hold_base_z_m


def pregrasp_corners(start: str, mesh, cfg: TrialSetupCfg | None = None) -> tuple[str, ...]:
    """The points a pre-grasped start holds: a long edge's two corners (pg2), one (pg1).

    A garment holds its collar: the setup's ``pregrasp_points`` (as many as the start holds),
    else :data:`clothlab.cloth.garment_start.PREGRASP_POINTS`.
    """
    count = {"pg2": 2, "pg1": 1}.get(start, 0)
    if hasattr(mesh, "points"):
        from clothlab.cloth.garment_start import PREGRASP_POINTS

        chosen = cfg.pregrasp_points if cfg is not None and cfg.pregrasp_points else ()
        return tuple(chosen or PREGRASP_POINTS.get(start, ()))[:count]
    long_edge = ("-u-v", "+u-v")  # the rectangle's u side is its length
    return long_edge[:count]


def _garment_hold(mesh, points, table, cfg: TrialSetupCfg, thickness: float, rng) -> np.ndarray:
    """A garment hanging from its held collar points, at the setup's hold (with jitter)."""
    from clothlab.cloth.garment_start import garment_hanging, garment_held_open

    reach = float(np.ptp(mesh.rest_uv[:, 1]))
    x, y = cfg.hold_centre_xy_m
    dx, dy = rng.uniform(-cfg.hold_jitter_m, cfg.hold_jitter_m, size=2)
    top = np.array([x + dx, y + dy, hold_base_z(cfg, table.height_m)
                    + min(reach + cfg.hold_clearance_m, cfg.hold_height_max_m)])  # fmt: skip
    if len(points) == 2 and cfg.opening_m > 0.0:
        return garment_held_open(mesh, top, cfg.opening_m, thickness)
    held = tuple(mesh.vertex(n) for n in points)
    return garment_hanging(mesh, held, top, np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0]),
                           0.0, thickness, thickness)  # fmt: skip


def _settled_cloth(scene, start: str, seed: int) -> np.ndarray:
    from clothlab.cloth.settle import settle

    result = settle(dataclasses.replace(scene, team=None), start, seed=seed)
    if not result.ok:
        raise ClothlabError(f"the {start} start did not settle: {result.end_reason}")
    return result.world.positions()


def _hanging_from(mesh, corners, table, cfg: TrialSetupCfg, thickness: float, rng) -> np.ndarray:
    from clothlab.cloth.start import hanging

    held = tuple(mesh.corners[c] for c in corners)
    reach = float(np.ptp(mesh.rest_uv[:, 1]))  # the width hangs below a long edge
    if len(held) == 1:
        reach = float(np.linalg.norm(mesh.rest_uv - mesh.rest_uv[held[0]], axis=1).max())
    height = min(reach + cfg.hold_clearance_m, cfg.hold_height_max_m)
    x, y = cfg.hold_centre_xy_m
    x -= cfg.pg1_offset_m if len(held) == 1 else 0.0  # the "left" member holds a lone corner
    dx, dy = rng.uniform(-cfg.hold_jitter_m, cfg.hold_jitter_m, size=2)
    yaw = rng.uniform(-cfg.hold_yaw_jitter_rad, cfg.hold_yaw_jitter_rad)
    top = np.array([x + dx, y + dy, hold_base_z(cfg, table.height_m) + height])
    across = np.array([np.cos(yaw), np.sin(yaw), 0.0])
    if len(held) == 1:  # hung from -u-v, the long edge runs towards +x: to the other robot
        across = -across
    over_table = abs(y) <= 0.5 * table.width_m and abs(x) <= 0.5 * table.length_m
    side = 1.0 if over_table else (np.sign(y) or 1.0)  # beside the table: lie outwards
    away = side * np.array([-np.sin(yaw), np.cos(yaw), 0.0])
    floor = table.height_m if over_table else 0.0
    return hanging(mesh, held, top, across, away, floor, thickness)


def build_trial(scene, start: str, seed: int, rng: np.random.Generator, cfg=None):
    """The trial's :class:`~clothlab.robots.episode.Episode`, in its start configuration.

    Args:
        scene: The scene (cloth, resolution, table, ``team``).
        start: Start configuration code.
        seed: The trial's seed (the cloth's start procedure).
        rng: The trial's generator (sensor noise).
        cfg: Setup parameters.

    Returns:
        ``(episode, grasped)``: the episode, and member → corner name it holds (pre-grasped).
    """
    from clothlab.platform.world import ClothWorld

    mesh, pos, corners = trial_start(scene, start, seed, cfg)
    return trial_episode(ClothWorld(scene, mesh, pos), pos, corners, start, rng, cfg)


def trial_start(scene, start: str, seed: int, cfg=None):
    """The cloth of a trial before any robot holds it: ``(mesh, positions, corners to hold)``.

    The part of :func:`build_trial` that needs no world of the trial's own (a settle runs in a
    world of its own), so batched trials can prepare every start before building their batch.
    """
    from clothlab.cloth.settle import cloth_mesh

    cfg = cfg or TrialSetupCfg()
    mesh = cloth_mesh(scene)
    corners = pregrasp_corners(start, mesh, cfg)
    thickness = scene.resolved_material.thickness_m
    if corners and hasattr(mesh, "points"):
        pos = _garment_hold(mesh, corners, scene.table, cfg, thickness, np.random.default_rng(seed))
    elif corners:
        pos = _hanging_from(mesh, corners, scene.table, cfg, thickness, np.random.default_rng(seed))
    else:
        pos = _settled_cloth(scene, start, seed)
    return mesh, pos, corners


def trial_episode(world, pos: np.ndarray, corners, start: str, rng: np.random.Generator,
                  cfg=None, force_precision: str = "float32"):  # fmt: skip
    """The episode on ``world`` (a ``ClothWorld`` or a batch's view) holding ``corners``.

    Its force solves take the ``force_precision`` path (``float32`` or ``float64``).

    Returns:
        ``(episode, grasped)`` as :func:`build_trial`.
    """
    from clothlab.robots.episode import Episode
    from clothlab.robots.ik import IKSolver
    from clothlab.robots.mjcf import build_team_model
    from clothlab.robots.motion import TeamMotion, grasp_pose, leaning_down_pose

    cfg = cfg or TrialSetupCfg()
    mesh = world.mesh
    model = build_team_model(team_cfg(world.cfg))
    motion = TeamMotion(model, IKSolver(model))
    if hasattr(mesh, "points"):  # the setup names the garment's points, left member first
        left_first = sorted(world.robots, key=lambda k: world.robots[k].base_xyz_m[0])
        grasped = dict(zip(left_first, corners, strict=False))
    else:
        grasped = _assign(world, [(c, pos[mesh.vertex(c)]) for c in corners])
    if grasped:
        anchor = {m: pos[mesh.vertex(c)] for m, c in grasped.items()}
        if cfg.lean_rad is None:
            poses = {m: grasp_pose(model, m, p) for m, p in anchor.items()}
        else:
            poses = {m: leaning_down_pose(p, _inward(world, m, anchor), cfg.lean_rad)
                     for m, p in anchor.items()}  # fmt: skip
        result = motion.ik.solve(poses, q0=motion.qpos, frozen=motion.held_bases)
        if not result.converged:
            raise ClothlabError(f"the team cannot reach the {start} hold: {result.unreachable}")
        motion.qpos = result.q.copy()
    ep = Episode(world, motion, rng, patch=cfg.patch_pinch, force_precision=force_precision)
    if grasped:
        for m in grasped:
            if not ep.close(m):
                raise ClothlabError(f"{m}: the gripper caught nothing at the {start} hold")
        ep.wait(cfg.settle_s)
        lost = [m for m in grasped if not ep.hands[m].vertices.size]
        if lost:
            raise ClothlabError(f"{', '.join(lost)}: lost the {start} hold while it settled")
        ep.rec = type(ep.rec)()  # the trial's record starts now
    return ep, grasped


def _inward(world, member: str, anchor: dict) -> np.ndarray:
    """Horizontal direction from a member's hold to the other hold, or to the other robot."""
    here = np.asarray(anchor[member], dtype=float)
    others = [np.asarray(p, dtype=float) for m, p in anchor.items() if m != member]
    if not others:
        others = [np.asarray(r.base_xyz_m, dtype=float) for k, r in world.robots.items()
                  if k != member]  # fmt: skip
    d = others[0] - here
    d[2] = 0.0
    return d / max(float(np.linalg.norm(d)), 1e-9)


def team_cfg(scene):
    """The scene's robot team as its IK model sees it: with the head's obstacles, if any."""
    from clothlab.robots.mjcf import get_team

    team = _on_scene_table(get_team(scene.team), scene.table.height_m)
    if scene.head is None:
        return team
    from clothlab.platform.head_scene import head_obstacles

    return team.with_obstacles(*head_obstacles(scene.head, scene.table.height_m))


PEDESTAL_SIDE_M = 0.20
"""Side of the square pedestal under a robot whose base stands above the table top [m] (a
Panda's base is about 0.2 m across)."""


def _on_scene_table(team, table_height_m: float):
    """The team with its ``table`` obstacle at the scene's table height, and pedestals.

    A team's registered ``table`` box is the table its bases stand on. Where the scene's table
    top is lower (Task 3's ``pedestals`` layout), the box goes down to it and every fixed base
    above it gets a pedestal box from the table top up to the base, so the IK keeps the arms
    off both.
    """
    import dataclasses

    from clothlab.robots.mjcf import BoxCfg

    table = next((o for o in team.obstacles if o.name == "table"), None)
    if table is None or abs(table.center_m[2] + 0.5 * table.size_m[2] - table_height_m) < 1e-9:
        return team
    lowered = BoxCfg("table", (table.center_m[0], table.center_m[1], 0.5 * table_height_m),
                     (table.size_m[0], table.size_m[1], table_height_m))  # fmt: skip
    pedestals = [
        BoxCfg(
            f"{m.prefix}_pedestal",
            (x, y, 0.5 * (z + table_height_m)),
            (PEDESTAL_SIDE_M, PEDESTAL_SIDE_M, z - table_height_m),
        )
        for m in team.members
        for x, y, z in [m.base_xyz_m]
        if z > table_height_m + 1e-9
    ]
    others = tuple(o for o in team.obstacles if o.name != "table")
    return dataclasses.replace(team, obstacles=(*others, lowered)).with_obstacles(*pedestals)


def _assign(world, points: list[tuple[str, np.ndarray]]) -> dict[str, str]:
    """Member → the point nearest its base (each point to a different member)."""
    out: dict[str, str] = {}
    for name, p in points:
        free = [(np.linalg.norm(p[:2] - np.asarray(m.base_xyz_m[:2])), k)
                for k, m in world.robots.items() if k not in out]  # fmt: skip
        out[min(free)[1]] = name
    return out
