"""The dressing baseline's pre-defined first grasp (ft, fd) and its blind second one (pg1)."""

import numpy as np
import pytest

from clothlab.cloth.catalog import resolve_cloth
from clothlab.cloth.garment_start import garment_flat, garment_folded
from clothlab.cloth.start import StartCfg
from clothlab.cloth.tshirt import tshirt_mesh_for
from clothlab.errors import ConfigError
from clothlab.platform.table import TableCfg
from clothlab.protocols.baselines.dressing_grasp import neck_points_offsets, predicted_neck_point

SHIRT = resolve_cloth("hm-s")
TABLE = TableCfg(1.40, 1.20, 0.73, enforce_protocol_ranges=False)


def _pose(mesh, p):
    """Centre and heading as the runner's camera reports them (runner._cloth_pose)."""
    axis = p[mesh.vertex("neck_right")] - p[mesh.vertex("neck_left")]
    return p.mean(axis=0), float(np.arctan2(axis[1], axis[0]))


@pytest.mark.parametrize("start, lay", [("ft", garment_flat), ("fd", garment_folded)])
@pytest.mark.parametrize("preset", ["coarse", "default"])
def test_the_predicted_neck_point_is_where_a_jittered_layout_puts_it(start, lay, preset):
    mesh = tshirt_mesh_for(SHIRT, preset)
    cfg = StartCfg(placement_jitter_m=0.05, yaw_jitter_rad=0.3)  # well beyond the defaults
    for seed in range(3):
        p = lay(mesh, TABLE, np.random.default_rng(seed), cfg, 0.0012)
        centre, yaw = _pose(mesh, p)
        for side in (-1.0, 1.0):
            truth = min((p[mesh.vertex(n), :2] for n in ("neck_left", "neck_right")),
                        key=lambda q: -side * q[0])  # fmt: skip
            guess = predicted_neck_point(SHIRT, start, centre, yaw, side)
            # the unsettled layout, on another preset than the prediction's too: within 1.5 cm
            assert np.linalg.norm(guess - truth) < 0.015


def test_the_offsets_span_the_neck_width_and_other_starts_are_refused():
    off = neck_points_offsets(SHIRT, "ft")
    gap = off["neck_right"] - off["neck_left"]
    assert gap[0] == pytest.approx(SHIRT.neck_width_m, abs=0.01) and abs(gap[1]) < 1e-9
    assert off["neck_left"][1] > 0.15  # the collar is half a body length from the middle
    with pytest.raises(ConfigError, match="ft and fd only"):
        neck_points_offsets(SHIRT, "cr")


def test_gr2s_blind_pose_is_reachable_beside_the_pg1_hold():
    """The right hand's pre-defined GR2 pose, from the pg1 hold, is in reach and clear of the
    left hand (a former offset put it into the left hand: unreachable in every trial)."""
    from clothlab.platform.head import HeadCfg
    from clothlab.platform.head_scene import HeadPlacementCfg, head_obstacles
    from clothlab.protocols.baselines.dressing import StrategyDressing
    from clothlab.robots.ik import IKSolver
    from clothlab.robots.mjcf import build_team_model, get_team
    from clothlab.robots.motion import TeamMotion
    from clothlab.robots.motion import leaning_down_pose as team_pose

    s = StrategyDressing()
    team = get_team(s.team)
    head = HeadPlacementCfg(HeadCfg("bh", 0.40))
    model = build_team_model(team.with_obstacles(*head_obstacles(head, TABLE.height_m)))
    motion = TeamMotion(model, IKSolver(model))
    hold = np.array([*s.setup.hold_centre_xy_m, TABLE.height_m + 0.56])
    left = motion.ik.solve({"left": team_pose(hold, [1.0, 0, 0], s.setup.lean_rad)},
                           q0=motion.qpos, frozen=motion.held_bases)  # fmt: skip
    assert left.converged
    for target in s.second_collar_targets(hold, SHIRT):
        r = motion.ik.solve({"right": team_pose(target, [-1.0, 0, 0], 0.0)}, q0=left.q,
                            frozen=motion.held_bases)  # fmt: skip
        assert r.converged, r.position_error_m
