"""Pre-grasped starts: where the cloth hangs, and that the team holds it there."""

import numpy as np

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
