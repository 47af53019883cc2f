"""Start layouts of the T-shirt: panels kept apart, on the table, held open."""

from __future__ import annotations

import numpy as np
import pytest

from clothlab.cloth.garment_start import (
    garment_flat,
    garment_folded,
    garment_hanging,
    garment_held_open,
    layer_gap_m,
)
from clothlab.cloth.start import StartCfg
from clothlab.cloth.tshirt import get_tshirt, tshirt_mesh_for
from clothlab.platform.table import TableCfg

TABLE = TableCfg(1.40, 1.20, 0.73, enforce_protocol_ranges=False)
T = 0.003


@pytest.fixture(scope="module")
def mesh():
    return tshirt_mesh_for(get_tshirt("hm-s"), "coarse")


def test_flat_shirt_lies_front_up_on_the_table(mesh):
    p = garment_flat(mesh, TABLE, np.random.default_rng(0), StartCfg(), T)
    front, back = p[mesh.layer == 1, 2], p[mesh.layer == -1, 2]
    assert front.min() - back.max() == pytest.approx(layer_gap_m(T), abs=1e-9)
    assert p[:, 2].min() == pytest.approx(TABLE.height_m + StartCfg().lay_height_m)
    assert np.all(np.abs(p[:, 0]) < 0.5 * TABLE.length_m) and np.all(np.abs(p[:, 1]) < 0.6)
    # neck towards the robots (-y): the collar is on the -y side of the hem
    assert p[mesh.vertex("collar_front"), 1] < p[mesh.vertex("hem_front"), 1]
    # isometric: every edge keeps its rest length in the plane
    e = mesh.edges()
    rest = np.linalg.norm(mesh.rest_uv[e[:, 0]] - mesh.rest_uv[e[:, 1]], axis=1)
    now = np.linalg.norm(p[e[:, 0], :2] - p[e[:, 1], :2], axis=1)
    assert np.allclose(now, rest, atol=1e-9)


def test_folded_shirt_is_smaller_and_stacked(mesh):
    flat = garment_flat(mesh, TABLE, np.random.default_rng(0), StartCfg(), T)
    fold = garment_folded(mesh, TABLE, np.random.default_rng(0), StartCfg(), T)
    area = lambda q: np.ptp(q[:, 0]) * np.ptp(q[:, 1])  # noqa: E731
    assert area(fold) < 0.4 * area(flat)
    assert fold[:, 2].min() >= TABLE.height_m
    assert fold[:, 2].max() < TABLE.height_m + 0.15  # the layers fall together as it settles


def test_hanging_and_held_open_layouts_keep_the_panels_apart(mesh):
    held = (mesh.vertex("neck_left"), mesh.vertex("neck_right"))
    top = np.array([0.0, -0.3, 1.3])
    p = garment_hanging(mesh, held, top, np.array([1.0, 0, 0]), np.array([0, 1.0, 0]), 0.0, T, T)
    assert np.allclose(p[list(held), 2], top[2])
    gap = p[mesh.layer == -1, 1].mean() - p[mesh.layer == 1, 1].mean()
    assert gap == pytest.approx(layer_gap_m(T), rel=1e-6)  # the front hangs towards -y
    q = garment_held_open(mesh, top, 0.14, T)
    apart = q[mesh.vertex("collar_back"), 1] - q[mesh.vertex("collar_front"), 1]
    assert apart == pytest.approx(0.14 + layer_gap_m(T), abs=0.01)
    assert q[:, 2].min() == pytest.approx(top[2] - np.ptp(mesh.rest_uv[:, 1]))


def test_a_garment_settles_with_self_contact_in_every_lying_start():
    from clothlab.cloth.settle import needs_self_contact
    from clothlab.cloth.start import get_start
    from clothlab.platform.scene import SceneCfg

    shirt, towel = SceneCfg(cloth=get_tshirt("hm-s")), SceneCfg()
    lying = {"ft": True, "fd": True, "cr": True, "pg1": False, "pg2": False}
    for code, needs in lying.items():
        assert needs_self_contact(get_start(code), shirt) is needs, code
        assert needs_self_contact(get_start(code), towel) is get_start(code).self_contact, code
    assert not get_start("ft").self_contact  # a single layer lies flat without it


@pytest.fixture(scope="module")
def settled_ft():
    """The dressing ft start as a trial settles it (coarse ``hm-s``, seed 5; a few seconds)."""
    import dataclasses

    from clothlab.protocols.runner import RunCfg, trial_scene
    from clothlab.protocols.setup import trial_start

    cfg = RunCfg(task="dressing", start="ft", object_name="hm-s", strategy="dressing", head="sh")
    scene = dataclasses.replace(trial_scene(cfg, "panda-pair-dressing"), team=None)
    mesh, pos, _ = trial_start(scene, "ft", 5, None)
    return scene, mesh, pos


def test_the_settled_flat_shirt_keeps_its_panels_apart(settled_ft):
    """Settled without self-contact the panels had passed through each other and lay
    coincident (front − back 0.0 mm at every vertex, 39 % of them below)."""
    from scipy.spatial import cKDTree

    scene, mesh, pos = settled_ft
    front, back = pos[mesh.layer == 1], pos[mesh.layer == -1]
    _, nearest = cKDTree(back[:, :2]).query(front[:, :2])
    gap = front[:, 2] - back[nearest, 2]
    thickness = scene.resolved_material.thickness_m
    assert np.all(gap > 0.5 * thickness), np.percentile(gap, [0, 10, 50])


def test_the_settled_flat_shirt_comes_off_the_table_by_its_neck_point(settled_ft):
    """The physical check behind the panels' gap: lifted 0.3 m in 1.5 s by three vertices at
    its right neck point, the whole shirt follows (measured 15.8 cm for the other neck point and
    5.1 cm for the median vertex; with the coincident panels 7.0 cm and 0)."""
    from clothlab.platform.world import ClothWorld

    scene, mesh, pos = settled_ft
    world = ClothWorld(scene, mesh, pos)
    v, other = mesh.vertex("neck_right"), mesh.vertex("neck_left")
    held = list(np.argsort(np.linalg.norm(pos - pos[v], axis=1))[:3])
    world.anchor("lift", held)
    start = world.positions()[held].copy()
    fps = round(1.0 / world.clock.frame_dt_s)
    for k in range(round(1.5 * fps)):
        world.move_anchor("lift", start + np.array([0.0, 0.0, 0.30 * min(1.0, k / (1.5 * fps))]))
        world.step_frame()
    p = world.positions()
    assert p[other, 2] - pos[other, 2] > 0.10
    assert np.median(p[:, 2]) - np.median(pos[:, 2]) > 0.02
