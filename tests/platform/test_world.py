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
