"""Pre-grasped starts: where the cloth hangs, and that the team holds it there."""

import numpy as np
import pytest

from clothlab.cloth.objects import get_object
from clothlab.cloth.resolution import get_resolution
from clothlab.cloth.settle import cloth_mesh
from clothlab.platform.scene import SceneCfg
from clothlab.platform.table import TableCfg
from clothlab.protocols.setup import TrialSetupCfg, _hanging_from, pregrasp_corners


def _hang(obj: str, start: str, cfg: TrialSetupCfg):
    scene = SceneCfg(cloth=get_object(obj), resolution=get_resolution("coarse"))
    mesh = cloth_mesh(scene)
    corners = pregrasp_corners(start, mesh)
    pos = _hanging_from(mesh, corners, TableCfg(), cfg, 0.003, np.random.default_rng(3))
    return mesh, pos


def _edges_keep_their_length(mesh, pos):
    f = mesh.faces
    e = np.r_[f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]
    rest = np.linalg.norm(mesh.rest_uv[e[:, 0]] - mesh.rest_uv[e[:, 1]], axis=1)
    now = np.linalg.norm(pos[e[:, 0]] - pos[e[:, 1]], axis=1)
    assert (now <= rest + 1e-6).all()  # nothing starts stretched; the chords across the bend
    np.testing.assert_allclose(np.median(now / rest), 1.0, atol=1e-9)  # onto the floor are short


def test_held_over_the_table_the_rest_lies_on_the_table():
    mesh, pos = _hang("towel-big", "pg2", TrialSetupCfg())
    table = TableCfg()
    assert pos[:, 2].min() >= table.height_m  # nothing below the table top
    _edges_keep_their_length(mesh, pos)


def test_held_beside_the_table_the_cloth_reaches_the_floor_away_from_it():
    cfg = TrialSetupCfg(hold_centre_xy_m=(0.0, -0.55), hold_height_max_m=0.45)
    mesh, pos = _hang("tablecloth", "pg2", cfg)
    top = TableCfg().height_m + 0.45
    held = [mesh.corners[c] for c in ("-u-v", "+u-v")]
    np.testing.assert_allclose(pos[held, 2], top)
    assert abs(pos[held, 1].mean() + 0.55) < 0.03  # the seeded jitter is ±2 cm
    assert pos[:, 2].min() < 0.01  # on the floor ...
    assert pos[:, 1].max() < -0.35 - 1e-9  # ... and nowhere over or under the table
    _edges_keep_their_length(mesh, pos)


def test_hung_from_one_corner_the_long_edge_runs_towards_plus_x():
    mesh, pos = _hang("towel-small", "pg1", TrialSetupCfg())
    corner, other = pos[mesh.corners["-u-v"]], pos[mesh.corners["+u-v"]]
    assert other[0] > corner[0] + 0.1  # towards the right robot
    assert abs(corner[0] + 0.30) < 0.03  # the default pg1 offset
    _edges_keep_their_length(mesh, pos)


def test_a_team_above_a_lower_table_stands_on_pedestals_in_its_ik_model():
    """Task 3's ``pedestals`` layout: the IK model's table box goes down to the scene's table
    top and each Panda base gets a pedestal from there up to it; on its own table, no change."""
    import dataclasses

    from clothlab.protocols.runner import RunCfg, trial_scene
    from clothlab.protocols.setup import PEDESTAL_SIDE_M, team_cfg
    from clothlab.robots.mjcf import get_team

    cfg = RunCfg(task="dressing", start="pg2", object_name="hm-s", strategy="dressing", head="sh")
    team = "panda-pair-dressing"
    low = team_cfg(trial_scene(cfg, team))
    boxes = {o.name: o for o in low.obstacles if hasattr(o, "size_m")}
    table = boxes["table"]
    assert table.center_m[2] + 0.5 * table.size_m[2] == pytest.approx(0.60)
    for m in get_team(team).members:
        ped = boxes[f"{m.prefix}_pedestal"]
        assert ped.center_m[:2] == pytest.approx(m.base_xyz_m[:2])
        assert ped.center_m[2] - 0.5 * ped.size_m[2] == pytest.approx(0.60)  # on the table
        assert ped.center_m[2] + 0.5 * ped.size_m[2] == pytest.approx(m.base_xyz_m[2])
        assert ped.size_m[:2] == (PEDESTAL_SIDE_M, PEDESTAL_SIDE_M)
    flat = team_cfg(trial_scene(dataclasses.replace(cfg, layout="table"), team))
    names = [o.name for o in flat.obstacles]
    assert "left_pedestal" not in names
    assert next(o for o in flat.obstacles if o.name == "table") == get_team(team).obstacles[0]


def test_a_hold_measured_from_the_robots_bases_stays_put_when_the_table_goes_down():
    """``hold_base_z_m``: the held cloth hangs from the same world height over a 0.60 m or a
    0.73 m table (the dressing baseline's holds stay where its arms reach them); without it the
    hold follows the table."""
    import dataclasses

    scene = SceneCfg(cloth=get_object("towel-small"), resolution=get_resolution("coarse"))
    mesh = cloth_mesh(scene)
    corners = pregrasp_corners("pg2", mesh)
    held = [mesh.corners[c] for c in corners]

    def top(cfg, table_z):
        table = TableCfg(1.40, 1.20, table_z, enforce_protocol_ranges=False)
        pos = _hanging_from(mesh, corners, table, cfg, 0.003, np.random.default_rng(3))
        return pos[held, 2].max(), pos[:, 2].min()

    based = TrialSetupCfg(hold_base_z_m=0.73)
    (z_low, lowest), (z_flat, _) = top(based, 0.60), top(based, 0.73)
    assert z_low == pytest.approx(z_flat)
    assert lowest > 0.60 + 0.13  # the hem 13 cm higher above the lower table
    plain = TrialSetupCfg()
    assert top(plain, 0.60)[0] == pytest.approx(top(plain, 0.73)[0] - 0.13)
    assert dataclasses.replace(based, hold_base_z_m=None) == plain
