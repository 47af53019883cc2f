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
    assert gap[0] == pytest.approx(SHIRT.neck_width_m, abs=0.01)
    assert off["neck_left"][1] > 0.15  # the collar is half a body length from the middle
    with pytest.raises(ConfigError, match="ft and fd only"):
        neck_points_offsets(SHIRT, "cr")


@pytest.fixture(scope="module", params=["pedestals", "table"])
def motion(request):
    """The dressing team's IK in a layout, with the big head's obstacles (the larger of the two)
    and the layout's table and pedestals; ``motion.table_z`` is the layout's table top."""
    from clothlab.platform.head import HeadCfg
    from clothlab.platform.head_scene import HeadPlacementCfg, head_obstacles
    from clothlab.protocols.dressing_layout import get_dressing_layout
    from clothlab.protocols.setup import _on_scene_table
    from clothlab.robots.ik import IKSolver
    from clothlab.robots.mjcf import build_team_model, get_team
    from clothlab.robots.motion import TeamMotion

    layout = get_dressing_layout(request.param)
    z = layout.table_height_m
    head = HeadPlacementCfg(HeadCfg("bh", 0.40), crown_height_m=layout.crown_height_m)
    team = _on_scene_table(get_team("panda-pair-dressing"), z)
    model = build_team_model(team.with_obstacles(*head_obstacles(head, z)))
    motion = TeamMotion(model, IKSolver(model))
    motion.table_z = z
    return motion


def _chain(motion, targets, q):
    for t in targets:
        r = motion.ik.solve(t, q0=q, frozen=motion.held_bases)
        assert r.converged, (t, r.position_error_m)
        q = r.q.copy()
    return q


@pytest.mark.parametrize("start", ["ft", "fd", "cr"])
def test_gr1_pinch_and_carry_are_in_reach_and_gr2s_blind_pose_beside_the_hold(motion, start):
    """From a lying start's pinch (the nominal layout's neck point; cr: its drop point) the
    carry to the pg1 hold is in the left Panda's reach past the head, and from the hold the right
    hand's pre-defined GR2 pose is in reach and clear of the left hand. (Measured before: the
    layout at (0, 0.30) put the ft pinch 2 cm inside the head's keep-out, the drop point out of
    reach, and GR2's former offset put the right hand into the left one.)"""
    from clothlab.cloth.garment_start import DROP_XY_M, LAYOUT_CENTRE_XY_M
    from clothlab.protocols.baselines.dressing import StrategyDressing
    from clothlab.robots.motion import grasp_pose

    s, team, z = StrategyDressing(), motion.team, motion.table_z
    table = TableCfg(1.40, 1.20, z, enforce_protocol_ranges=False)
    if start == "cr":
        xy = np.asarray(DROP_XY_M)
    else:  # the unjittered layout: centre offset from the bounding box's as laid out
        mesh = tshirt_mesh_for(SHIRT, "coarse")
        p = (garment_flat if start == "ft" else garment_folded)(
            mesh, table, np.random.default_rng(0), StartCfg(0.0, 0.0), 0.0012
        )
        centre, yaw = _pose(mesh, p)
        assert np.hypot(*(p[:, :2].max(0) + p[:, :2].min(0)) / 2 - LAYOUT_CENTRE_XY_M) < 1e-9
        xy = predicted_neck_point(SHIRT, start, centre, yaw, -1.0)
    pinch = np.array([xy[0], xy[1], z + 0.004])
    path, hold = s.carry_waypoints(pinch, z, SHIRT)
    above = pinch + np.array([0.0, 0.0, s.approach_m])
    targets = [{"left": grasp_pose(team, "left", p)} for p in (above, pinch, *path)]
    q = _chain(motion, targets, motion.qpos)
    q = _chain(motion, [{"left": hold}], q)
    held = np.asarray(hold.position_m)
    _chain(motion, [{"right": pose} for pose in s.second_collar_poses(held, SHIRT, start)], q)
