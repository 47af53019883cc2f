"""The cloth world: masses, resting on the table, anchors that hold and release."""

import numpy as np
import pytest

from clothlab.cloth.objects import get_object
from clothlab.cloth.settle import cloth_mesh
from clothlab.errors import ConfigError
from clothlab.platform.scene import SceneCfg
from clothlab.platform.world import ClothWorld


@pytest.fixture(scope="module")
def towel():
    scene = SceneCfg(cloth=get_object("towel-small"))
    mesh = cloth_mesh(scene)
    pos = np.c_[mesh.rest_uv, np.full(mesh.vertex_count, scene.table.height_m + 0.05)]
    return ClothWorld(scene, mesh, pos)


def test_mass_is_areal_density_times_area(towel):
    assert towel.cloth_mass_kg == pytest.approx(0.5 * 0.5 * 0.3, rel=1e-6)


def test_falls_onto_the_table_and_rests_there(towel):
    towel.step_frames(250)  # 0.5 s
    q = towel.positions()
    table = towel.cfg.table
    thickness = towel.cfg.resolved_material.thickness_m
    np.testing.assert_allclose(q[:, 2], table.height_m + thickness, atol=2e-3)
    assert towel.kinetic_energy() < 1e-6
    assert towel.check() is None


def test_anchor_carries_a_corner_and_release_lets_it_fall(towel):
    corner = towel.mesh.corners["-u-v"]
    towel.anchor("hand", [corner])
    start = towel.positions()[corner]
    goal = start + np.array([0.0, 0.0, 0.2])
    for k in range(1, 101):
        towel.move_anchor("hand", start + (goal - start) * k / 100)
        towel.step_frame()
    np.testing.assert_allclose(towel.positions()[corner], goal, atol=1e-6)
    towel.step_frames(50)  # held still
    np.testing.assert_allclose(towel.positions()[corner], goal, atol=1e-6)
    towel.release("hand")
    towel.step_frames(100)
    assert towel.positions()[corner][2] < goal[2] - 0.1


def test_anchor_misuse_is_refused(towel):
    with pytest.raises(ConfigError, match="vertex indices"):
        towel.anchor("bad", [towel.particle_count])
    with pytest.raises(ConfigError, match="no anchor named"):
        towel.release("nobody")


def test_initial_positions_must_match_the_mesh():
    scene = SceneCfg(cloth=get_object("towel-small"))
    mesh = cloth_mesh(scene)
    with pytest.raises(ConfigError, match="initial positions"):
        ClothWorld(scene, mesh, np.zeros((3, 3)))


@pytest.mark.parametrize("gated", [False, True])
def test_a_captured_frame_advances_the_cloth_one_frame_as_an_uncaptured_one(gated):
    """The graph capture runs one warm-up frame first; its physics must be undone (it used to
    advance a world's first frame twice, and a gated world's again when its second solver was
    first captured: here the far half is laid back over the near one after three frames)."""
    from clothlab.platform.scene import SolverCfg

    def run(capture: bool) -> np.ndarray:
        solver = SolverCfg(self_contact=gated, self_contact_gated=gated, graph_capture=capture)
        scene = SceneCfg(cloth=get_object("towel-small"), solver=solver)
        mesh = cloth_mesh(scene)
        flat = np.c_[mesh.rest_uv, np.full(mesh.vertex_count, 1.2)]
        w = ClothWorld(scene, mesh, flat)
        w.anchor("corner", [0])
        for k in range(3):
            w.move_anchor("corner", flat[[0]] + [0.0, 0.0, 0.01 * (k + 1)])
            w.step_frame()
        if gated:
            x = w.positions()
            top = mesh.rest_uv[:, 1] > 0
            x[top, 1], x[top, 2] = -x[top, 1], x[top, 2] + 0.01
            w.state_0.particle_q.assign(x.astype(np.float32))
            w.step_frames(2)
            assert w.self_contact_active
        return w.positions()

    assert np.abs(run(True) - run(False)).max() < 1e-6


def _hanging_shirt(collar_stretch_n_m):
    """hm-s hung by its two neck points in a vertical plane for 0.5 s: (world, ring stretch)."""
    import dataclasses

    from clothlab.cloth.tshirt import get_tshirt

    shirt = dataclasses.replace(get_tshirt("hm-s"), collar_stretch_n_m=collar_stretch_n_m)
    scene = SceneCfg(cloth=shirt)
    mesh = cloth_mesh(scene)
    flat = mesh.flat_positions(0.01)
    pos = np.c_[flat[:, 0], flat[:, 2], flat[:, 1] + 1.0]  # u across, w to y, v up; 1 m high
    w = ClothWorld(scene, mesh, pos)
    w.anchor("left", [mesh.vertex("neck_left")])
    w.anchor("right", [mesh.vertex("neck_right")])
    w.step_frames(500)
    return w, mesh.ring_length(w.positions()) / mesh.ring_length(pos) - 1.0


def test_a_rib_collar_is_the_only_softer_part_and_stretches_more():
    stiff, stiff_stretch = _hanging_shirt(None)
    soft, soft_stretch = _hanging_shirt(100.0)
    ke = soft.model.tri_materials.numpy()[:, 0]
    band = soft.mesh.collar_faces
    np.testing.assert_array_equal(ke[band], 100.0)
    np.testing.assert_array_equal(ke[~band], stiff.cfg.resolved_material.stretch_stiffness_n_m)
    assert (stiff.model.tri_materials.numpy()[:, 0] == ke[~band][0]).all()
    # The ring carries the panels below it: the jersey collar stretches ~1 %, a rib band 15×
    # softer stretches several times as much.
    assert 0.0 < stiff_stretch < 0.03
    assert soft_stretch > 5.0 * stiff_stretch
