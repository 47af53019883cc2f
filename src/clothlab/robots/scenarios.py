"""Robot demo scenarios in the cloth world (``clothlab robots demo``).

``lift-towel``: the team grasps the small towel lying flat on the table by two corners (each robot
the corner nearest its base), lifts it clear of the table and holds it still for 2 s. The summary
gives the cloth's mass and, per arm, the mean wrist force in the world frame over the last second:
their vertical parts must add up to the towel's weight.

``stretch-strip``: the two arms pinch the short ends of a 0.40 × 0.17 m strip lying on the table
with flat pads spanning its width (as the textile experiment's flat grippers), lift it level,
then the active (right) arm moves 0.02 m away along the strip and holds. The summary gives, per
arm, the mean wrist force over the last second of the hold and the pull axis: the forces along
it must be equal and opposite.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from clothlab.errors import ClothlabError
from clothlab.registry import lookup


@dataclass(frozen=True)
class LiftTowelCfg:
    """The lift-towel scenario."""

    object_name: str = "towel-small"
    """Cloth object (registry name)."""
    approach_height_m: float = 0.08
    """Pre-grasp height of the tool above a corner [m]."""
    clearance_m: float = 0.12
    """The corners are lifted by the towel's hanging length plus this clearance [m]. The hanging
    length is the largest distance of any point of the towel from the line through the two grasped
    corners (0.30 m for corners sharing a long edge of the small towel, 0.50 m for a short edge)."""
    hold_s: float = 2.0
    """How long the towel is held still [s]."""
    average_last_s: float = 1.0
    """The summary averages the wrist forces over the last this-many seconds of the hold [s]."""


@dataclass(frozen=True)
class StretchStripCfg:
    """The stretch-strip scenario."""

    length_m: float = 0.40
    """Strip length, along the pull axis [m]."""
    width_m: float = 0.17
    """Strip width [m]."""
    grasp_inset_m: float = 0.01
    """The pads close this far in from each short end [m]."""
    lift_height_m: float = 0.10
    """How far the held strip is lifted off the table [m]."""
    stretch_m: float = 0.02
    """How far the active arm moves away [m]."""
    hold_s: float = 1.5
    """How long the stretch is held [s]."""
    average_last_s: float = 1.0
    """The summary averages over the last this-many seconds [s]."""


def _build(team: str, preset: str, cfg, rng, cloth=None):
    from clothlab.cloth.objects import get_object
    from clothlab.cloth.resolution import get_resolution
    from clothlab.cloth.settle import cloth_mesh
    from clothlab.cloth.start import StartCfg, flat_on_table
    from clothlab.platform.scene import SceneCfg
    from clothlab.platform.world import ClothWorld
    from clothlab.robots.episode import Episode
    from clothlab.robots.ik import IKSolver
    from clothlab.robots.mjcf import build_team_model
    from clothlab.robots.motion import TeamMotion

    cloth = cloth or get_object(cfg.object_name)
    scene = SceneCfg(cloth=cloth, resolution=get_resolution(preset), team=team)
    mesh = cloth_mesh(scene)
    lay = StartCfg(placement_jitter_m=0.0, yaw_jitter_rad=0.0, lay_height_m=0.004)
    world = ClothWorld(scene, mesh, flat_on_table(mesh, scene.table, rng, lay))
    world.step_frames(50)
    model = build_team_model(team)
    return Episode(world, TeamMotion(model, IKSolver(model)), rng), model


def _corner_names(ep) -> dict[str, str]:
    """Each member's corner: the towel corner nearest its base, distinct between members."""
    q, corners = ep.world.positions(), ep.world.mesh.corners
    taken, out = set(), {}
    for prefix, member in ep.world.robots.items():
        base = np.array(member.base_xyz_m[:2])
        free = [
            (np.linalg.norm(q[i, :2] - base), name)
            for name, i in corners.items()
            if name not in taken
        ]
        _, name = min(free)
        taken.add(name)
        out[prefix] = name
    return out


def _hanging_length(mesh, a: int, b: int) -> float:
    """How far the cloth hangs below the line through its vertices ``a`` and ``b`` [m].

    Measured on the rest (material) shape: the largest distance of any vertex from that line.
    """
    uv = np.asarray(mesh.rest_uv, dtype=float)
    axis = (uv[b] - uv[a]) / np.linalg.norm(uv[b] - uv[a])
    rel = uv - uv[a]
    return float(np.abs(rel[:, 0] * axis[1] - rel[:, 1] * axis[0]).max())


def lift_towel(team: str, preset: str = "coarse", seed: int = 0, cfg=None, progress=None):
    """Run lift-towel; returns ``(summary, episode)``."""
    from clothlab.robots.motion import grasp_pose

    cfg = cfg or LiftTowelCfg()
    rng = np.random.default_rng(seed)
    wall0 = time.perf_counter()
    ep, model = _build(team, preset, cfg, rng)
    corner_names = _corner_names(ep)
    q = ep.world.positions()
    corners = {p: q[ep.world.mesh.corners[n]] for p, n in corner_names.items()}
    up = np.array([0.0, 0.0, 1.0])
    stages = [
        ("approach", {p: c + cfg.approach_height_m * up for p, c in corners.items()}),
        ("reach", corners),
    ]
    frozen = [f"{p}/base" for p, m in model.members.items() if m.spec.base == "planar"]
    for name, goal in stages:
        ep.move({p: grasp_pose(model, p, g) for p, g in goal.items()}, frozen)
        _report(progress, name)
    captured = {p: ep.close(p) for p in corners}
    if not all(captured.values()):
        raise ClothlabError(f"a gripper caught no cloth: {captured}")
    a, b = (ep.world.mesh.corners[n] for n in corner_names.values())
    lift = _hanging_length(ep.world.mesh, a, b) + cfg.clearance_m
    ep.move({p: grasp_pose(model, p, c + lift * up) for p, c in corners.items()}, frozen)
    _report(progress, "lift")
    ep.wait(cfg.hold_s)
    _report(progress, "hold")
    return _summary(ep, cfg, team, preset, seed, time.perf_counter() - wall0), ep


def _report(progress, stage: str) -> None:
    if progress is not None:
        progress(stage)


def _summary(ep, cfg: LiftTowelCfg, team, preset, seed, wall) -> dict[str, Any]:
    rec = ep.rec.finish()
    t = rec.series["time_s"]
    last = t > t[-1] - cfg.average_last_s
    w = ep.world
    arms = {}
    for p in w.robots:
        arms[p] = {
            "ft_force_world_mean_N": rec.series[f"ft_force_world_{p}"][last].mean(axis=0).tolist(),
            "ee_force_estimate_world_mean_N": (
                rec.series[f"ee_force_estimate_world_{p}"][last].mean(axis=0).tolist()
                if f"ee_force_estimate_world_{p}" in rec.series
                else None
            ),
            "true_force_world_mean_N": rec.series[f"true_force_world_{p}"][last]
            .mean(axis=0)
            .tolist(),
            "slips": ep.hands[p].slips,
            "held_vertices": int(ep.hands[p].vertices.size),
        }
    vertical = sum(a["ft_force_world_mean_N"][2] for a in arms.values())
    weight = w.cloth_mass_kg * w.cfg.gravity_m_s2
    return {
        "scenario": "lift-towel",
        "team": team,
        "preset": preset,
        "seed": seed,
        "cloth_mass_kg": w.cloth_mass_kg,
        "cloth_weight_N": weight,
        "arms": arms,
        "vertical_force_sum_over_weight": -vertical / weight,
        "lowest_point_above_table_m": float(w.positions()[:, 2].min() - w.cfg.table.height_m),
        "force_solves_converged_fraction": float(rec.series["force_converged"][last].mean()),
        "sim_time_s": w.time_s,
        "wall_time_s": wall,
        "real_time_factor": w.time_s / wall,
    }


def _strip_pose(model, prefix: str, position: np.ndarray):
    """Tool down, pads spanning the strip's width (tool x along world y)."""
    from clothlab.robots.ik import Pose

    facing = 1.0 if model.member(prefix).cfg.base_yaw_rad == 0.0 else -1.0
    rot = np.array([[0.0, facing, 0.0], [facing, 0.0, 0.0], [0.0, 0.0, -1.0]])
    return Pose.from_matrix(tuple(float(v) for v in position), rot)


def stretch_strip(team: str, preset: str = "coarse", seed: int = 0, cfg=None, progress=None):
    """Run stretch-strip; returns ``(summary, episode)``."""
    from clothlab.cloth.objects import custom_object
    from clothlab.platform.grasp import GraspCfg

    cfg = cfg or StretchStripCfg()
    rng = np.random.default_rng(seed)
    wall0 = time.perf_counter()
    ep, model = _build(team, preset, cfg, rng, cloth=custom_object(cfg.length_m, cfg.width_m))
    if sorted(ep.world.robots) != ["left", "right"]:
        raise ClothlabError("stretch-strip needs a team with members 'left' and 'right'")
    flat = GraspCfg(pad_half_width_m=0.5 * cfg.width_m + 0.01, pad_half_length_m=0.012,
                    capture_half_gap_m=0.012)  # fmt: skip
    for hand in ep.hands.values():
        hand.cfg = flat
    z = float(ep.world.positions()[:, 2].mean())
    ends = {"left": np.array([-0.5 * cfg.length_m + cfg.grasp_inset_m, 0.0, z]),
            "right": np.array([0.5 * cfg.length_m - cfg.grasp_inset_m, 0.0, z])}  # fmt: skip
    up, axis = np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0])
    ep.move({p: _strip_pose(model, p, e + 0.08 * up) for p, e in ends.items()})
    ep.move({p: _strip_pose(model, p, e) for p, e in ends.items()})
    _report(progress, "reach")
    captured = {p: ep.close(p) for p in ends}
    if not all(captured.values()):
        raise ClothlabError(f"a gripper caught no cloth: {captured}")
    lifted = {p: e + cfg.lift_height_m * up for p, e in ends.items()}
    ep.move({p: _strip_pose(model, p, e) for p, e in lifted.items()})
    ep.wait(0.5)
    _report(progress, "lift")
    ep.move({"right": _strip_pose(model, "right", lifted["right"] + cfg.stretch_m * axis)})
    ep.wait(cfg.hold_s)
    _report(progress, "stretch")
    summary = _summary(ep, cfg, team, preset, seed, time.perf_counter() - wall0)
    summary.update(scenario="stretch-strip", pull_axis=axis.tolist(), stretch_m=cfg.stretch_m,
                   active_arm="right", captured_vertices=captured)  # fmt: skip
    summary.pop("vertical_force_sum_over_weight")
    return summary, ep


#: Scenario name → runner ``(team, preset, seed, cfg=None, progress=None) -> (summary, episode)``.
SCENARIOS = {"lift-towel": lift_towel, "stretch-strip": stretch_strip}


def get_scenario(name: str):
    """The runner of a scenario (registry lookup with the valid names in the error)."""
    return lookup(SCENARIOS, name, "scenario")
