"""The self-contact gate: open where two parts of a cloth are near, and the physics unchanged."""

import dataclasses

import numpy as np
import pytest

from clothlab.cloth.mesh import rectangle_mesh
from clothlab.cloth.objects import get_object
from clothlab.cloth.settle import cloth_mesh
from clothlab.errors import ConfigError
from clothlab.platform.contact_gate import ContactGate, gate_distance_m
from clothlab.platform.scene import SceneCfg, SolverCfg
from clothlab.platform.world import ClothWorld


def _folded(mesh, table_z: float, gap_m: float) -> np.ndarray:
    """The rectangle folded in half across its width: the far half laid back over the near."""
    uv = mesh.rest_uv
    mid = 0.5 * (uv[:, 1].min() + uv[:, 1].max())
    top = uv[:, 1] > mid
    y = np.where(top, 2.0 * mid - uv[:, 1], uv[:, 1])
    z = table_z + 0.002 + np.where(top, gap_m, 0.0)
    return np.c_[uv[:, 0], y, z]


def test_flat_and_hanging_cloth_is_not_near_itself_a_folded_one_is():
    mesh = rectangle_mesh(0.5, 0.3, 12)
    gate = ContactGate.for_mesh(mesh, query_radius_m=0.006, hold_frames=0)
    flat = np.c_[mesh.rest_uv, np.full(mesh.vertex_count, 0.75)]
    hanging = np.c_[mesh.rest_uv[:, 0], np.zeros(mesh.vertex_count), 1.0 - mesh.rest_uv[:, 1]]
    assert gate.near(flat) == 0 and gate.near(hanging) == 0
    assert gate.near(_folded(mesh, 0.75, 0.004)) > 0
    assert gate.near(_folded(mesh, 0.75, 0.9 * gate.distance_m)) > 0
    assert gate.near(_folded(mesh, 0.75, 1.1 * gate.distance_m)) == 0  # the flap held above


def test_near_counts_exactly_the_pairs_close_in_space_and_far_on_the_mesh():
    from scipy.sparse.csgraph import shortest_path

    mesh = rectangle_mesh(0.5, 0.3, 12)
    gate = ContactGate.for_mesh(mesh, query_radius_m=0.006, hold_frames=0)
    x = _folded(mesh, 0.75, 0.004)
    e = mesh.edges()
    n = mesh.vertex_count
    adj = np.zeros((n, n))
    adj[e[:, 0], e[:, 1]] = adj[e[:, 1], e[:, 0]] = 1.0
    hops = shortest_path(adj, unweighted=True)  # edges between every two vertices
    i, j = np.triu_indices(n, 1)
    close = np.linalg.norm(x[i] - x[j], axis=1) < gate.distance_m
    expected = int((close & (hops[i, j] > gate.hops)).sum())
    assert expected > 0 and gate.near(x) == expected


def test_the_gate_distance_covers_an_edge_and_the_query_radius():
    mesh = rectangle_mesh(0.5, 0.3, 12)
    cell = 0.5 / 12
    d = gate_distance_m(mesh, 0.006)
    assert d >= np.hypot(cell, 0.3 / round(0.3 / cell)) + 0.012


def test_an_open_gate_holds_open_then_closes():
    mesh = rectangle_mesh(0.5, 0.3, 12)
    gate = ContactGate.for_mesh(mesh, 0.006, hold_frames=3)
    flat, folded = np.c_[mesh.rest_uv, np.zeros(mesh.vertex_count)], _folded(mesh, 0.0, 0.004)
    assert not gate.update(flat)
    assert gate.update(folded)
    assert [gate.update(flat) for _ in range(4)] == [True, True, True, False]
    with pytest.raises(ConfigError):
        ContactGate(mesh.edges(), mesh.vertex_count, 0.0, 3, 0)


@pytest.fixture(scope="module")
def towel_scene():
    return SceneCfg(cloth=get_object("towel-small"), solver=SolverCfg(self_contact=True))


def _run(scene, pos, frames: int):
    w = ClothWorld(scene, cloth_mesh(scene), pos)
    active = []
    for _ in range(frames):
        w.step_frame()
        active.append(w.self_contact_active)
    return w.positions(), active


def test_a_gated_world_steps_a_folded_towel_as_an_ungated_one(towel_scene):
    """The physics check of the speed-up: with the gate, a towel folded in half settles as with
    self-contact always on (the flap stays on the layer below), and a flat towel steps without
    self-contact."""
    mesh = cloth_mesh(towel_scene)
    z = towel_scene.table.height_m
    gated = dataclasses.replace(
        towel_scene, solver=dataclasses.replace(towel_scene.solver, self_contact_gated=True)
    )
    folded = _folded(mesh, z, 0.006)
    want, _ = _run(towel_scene, folded, 150)
    got, active = _run(gated, folded, 150)
    assert all(active)
    assert np.abs(got - want).max() < 1e-4
    top = mesh.rest_uv[:, 1] > 0.5 * (mesh.rest_uv[:, 1].min() + mesh.rest_uv[:, 1].max())
    assert got[top, 2].min() > got[~top, 2].max() - 0.001  # the flap did not fall through
    flat = np.c_[mesh.rest_uv, np.full(mesh.vertex_count, z + 0.005)]
    want, _ = _run(towel_scene, flat, 60)
    got, active = _run(gated, flat, 60)
    assert not any(active)
    assert np.abs(got - want).max() < 1e-3


def test_the_gate_lifts_vbd_self_contacts_speed_cap_off_a_falling_towel():
    """Newton's VBD truncates each step's move to half the conservative bound of the contact
    query radius, with self-contact on, even with nothing near: a towel falling freely stops
    accelerating at 0.5 × 0.85 × 6 mm / 2 ms = 1.28 m/s (coarse, 4 mm cloth). Gated, it falls
    as without self-contact (air drag alone: 2.7 m/s after 0.4 s)."""

    def fall(solver):
        scene = SceneCfg(cloth=get_object("towel-small"), solver=solver)
        mesh = cloth_mesh(scene)
        pos = np.c_[mesh.rest_uv[:, 0] + 3.0, mesh.rest_uv[:, 1], np.full(mesh.vertex_count, 3.0)]
        w = ClothWorld(scene, mesh, pos)
        w.step_frames(round(0.4 / w.clock.frame_dt_s))
        query = 1.5 * scene.resolved_material.thickness_m  # margin + gap
        return -float(w.velocities()[:, 2].mean()), 0.5 * 0.85 * query / w.clock.physics_dt_s

    speed, cap = fall(SolverCfg(self_contact=True))
    assert speed == pytest.approx(cap, rel=0.01)
    free, _ = fall(SolverCfg(self_contact=False))
    assert free > 2.0 * cap
    gated, _ = fall(SolverCfg(self_contact=True, self_contact_gated=True))
    assert gated == pytest.approx(free, rel=1e-3)


def test_a_batch_gate_opens_for_the_world_that_needs_it():
    from clothlab.platform.contact_gate import WorldsGate

    mesh = rectangle_mesh(0.5, 0.3, 12)
    gate = WorldsGate(ContactGate.for_mesh(mesh, 0.006, hold_frames=2), worlds=2)
    flat, folded = np.c_[mesh.rest_uv, np.zeros(mesh.vertex_count)], _folded(mesh, 0.0, 0.004)
    assert not gate.update(np.concatenate([flat, flat]))  # the copies overlap: not near
    assert gate.update(np.concatenate([flat, folded]))
    assert gate.open == [False, True] and gate.near_pairs > 0
    held = [gate.update(np.concatenate([flat, flat])) for _ in range(3)]
    assert held == [True, True, False]  # world 1's own hold, not world 0's
    with pytest.raises(ConfigError):
        WorldsGate(ContactGate.for_mesh(mesh, 0.006, hold_frames=2), worlds=0)
