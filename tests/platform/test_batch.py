"""Batched worlds: each world of a ClothBatch behaves as its own ClothWorld, and lockstep."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from clothlab.cloth.objects import get_object
from clothlab.cloth.resolution import get_resolution
from clothlab.cloth.settle import cloth_mesh
from clothlab.cloth.start import StartCfg, flat_on_table
from clothlab.errors import ConfigError
from clothlab.platform.batch import ClothBatch, run_lockstep
from clothlab.platform.scene import SceneCfg, SolverCfg
from clothlab.platform.world import ClothWorld

#: Batched and single-world positions may differ by float32 rounding and VBD's colour order
#: (the batch's graph colouring covers every world) [m].
SAME_PHYSICS_TOL_M = 2e-4


def _scene(team=None):
    return SceneCfg(cloth=get_object("towel-small"), resolution=get_resolution("coarse"),
                    solver=SolverCfg(self_contact=True), team=team)  # fmt: skip


def _starts(mesh, scene):
    return [flat_on_table(mesh, scene.table, np.random.default_rng(s), StartCfg()) for s in (0, 1)]


def _rest(w):
    w.step_frames(6)
    return w.positions()


def _lift_corner(w):
    corner = [w.mesh.vertex("-u-v")]
    w.anchor("corner", corner)
    target = w.positions()[corner]
    for _ in range(10):
        target = target + np.array([0.0, 0.0, 0.01])
        w.move_anchor("corner", target)
        w.step_frame()
    return w.positions()


def _fail(w):
    w.step_frames(2)
    raise ConfigError("this driver fails")


def test_each_world_matches_its_own_world_in_lockstep():
    # the two cloths overlap in space: only world isolation keeps them from colliding
    scene = _scene()
    mesh = cloth_mesh(scene)
    starts = _starts(mesh, scene)
    drivers = [_rest, _lift_corner]
    singles = [d(ClothWorld(scene, mesh, p)) for d, p in zip(drivers, starts, strict=True)]
    batch = ClothBatch(scene, mesh, np.stack(starts))
    results = run_lockstep(batch, drivers)
    assert batch.frame == 10  # the longer driver's frames; the first world left after 6
    for single, batched in zip(singles, results, strict=True):
        assert np.abs(single - batched).max() < SAME_PHYSICS_TOL_M
    lifted = results[1][mesh.vertex("-u-v"), 2] - starts[1][mesh.vertex("-u-v"), 2]
    assert lifted == pytest.approx(0.10, abs=1e-5)


def test_a_failing_driver_does_not_stall_the_others():
    scene = _scene()
    mesh = cloth_mesh(scene)
    batch = ClothBatch(scene, mesh, np.stack(_starts(mesh, scene)))
    results = run_lockstep(batch, [_fail, _rest])
    assert isinstance(results[0], ConfigError)
    assert isinstance(results[1], np.ndarray) and batch.frame == 6


@pytest.mark.parametrize("gated", [False, True])
def test_the_frame_graph_is_captured_in_the_calling_thread_before_the_workers_start(
    monkeypatch, gated
):
    """CUDA stream capture belongs to the capturing thread: on an H200 a capture made in a
    lockstep worker failed ("unknown stream"). run_lockstep captures before it starts them,
    both frames (with and without self-contact) of a gated batch."""
    import threading

    scene = _gated_scene() if gated else _scene()
    mesh = cloth_mesh(scene)
    batch = ClothBatch(scene, mesh, np.stack(_starts(mesh, scene)))
    captured_in, free, real = [], [], ClothBatch._capture

    def spy(self):
        captured_in.append(threading.current_thread())
        free.append(self._active is self._solver_free)
        return real(self)

    monkeypatch.setattr(ClothBatch, "_capture", spy)
    run_lockstep(batch, [_rest, _rest])
    assert captured_in == [threading.current_thread()] * (2 if gated else 1)
    assert free == ([False, True] if gated else [False])  # each graph steps its own solver
    assert batch.device == batch.cfg.device == "cpu"  # resolved where built ("cuda" → "cuda:0")


def test_view_indices_are_local_and_checked():
    scene = _scene()
    mesh = cloth_mesh(scene)
    starts = _starts(mesh, scene)
    batch = ClothBatch(scene, mesh, np.stack(starts))
    v = batch.view(1)
    assert batch.anchors.capacity == 2 * 64  # every world has its own anchor slots
    assert np.allclose(v.positions(), starts[1], atol=1e-6)
    assert v.particle_count == mesh.vertex_count
    with pytest.raises(ConfigError, match="must lie in"):
        v.anchor("a", [mesh.vertex_count])
    with pytest.raises(ConfigError, match="out of range"):
        batch.view(2)
    with pytest.raises(ConfigError, match="expected"):
        ClothBatch(scene, mesh, starts[0])


def test_the_batch_reads_the_device_once_a_frame_for_all_its_views(monkeypatch):
    scene = _scene()
    mesh = cloth_mesh(scene)
    batch = ClothBatch(scene, mesh, np.stack(_starts(mesh, scene)))
    reads = []
    for name in ("positions", "velocities"):
        real = getattr(ClothWorld, name)
        monkeypatch.setattr(ClothWorld, name, lambda w, real=real, name=name: (
            reads.append(name), real(w))[1])  # fmt: skip
    views = batch.views()
    for _ in range(3):  # every view reads twice a frame: one device read of each a frame
        for v in views + views:
            v.positions(), v.velocities()
    assert reads == ["positions", "velocities"]
    before = views[1].positions()
    views[1].positions()[:] = 0.0  # a view's copy is its own
    assert np.array_equal(views[1].positions(), before)
    batch.step_frame()  # the cloths fall onto the table: a new read
    moved = views[1].positions()
    assert reads.count("positions") == 2
    assert np.abs(moved - before).max() > 1e-6
    assert np.array_equal(moved, ClothWorld.positions(batch)[mesh.vertex_count :])
    speeds = views[1].velocities()
    assert reads.count("velocities") == 2  # the velocities are read again too
    assert np.abs(speeds).max() > 1e-6  # falling, not the start's rest
    assert np.array_equal(speeds, ClothWorld.velocities(batch)[mesh.vertex_count :])
    assert not batch.frame_read("positions").flags.writeable  # shared: the views copy
    with pytest.raises(ConfigError, match="not one of"):
        batch.frame_read("forces")


def test_robot_commands_reach_only_their_world():
    scene = _scene(team="panda-pair-wide")
    mesh = cloth_mesh(scene)
    start = _starts(mesh, scene)[0]
    single = ClothWorld(scene, mesh, start)
    prefix = sorted(single.robots)[0]
    link = "panda_link7"
    rest = single.body_pose(prefix, link)[0]
    single.set_joint_positions(prefix, {"panda_joint1": 0.5})
    single.step_frame()
    moved = single.body_pose(prefix, link)[0]
    assert np.linalg.norm(moved - rest) > 0.02
    batch = ClothBatch(scene, mesh, np.stack([start] * 3))
    views = batch.views()
    views[1].set_joint_positions(prefix, {"panda_joint1": 0.5})
    batch.step_frame()
    poses = [v.body_pose(prefix, link)[0] for v in views]
    assert np.allclose(poses[1], moved, atol=1e-5)
    assert np.allclose(poses[0], rest, atol=1e-5) and np.allclose(poses[2], rest, atol=1e-5)


def _stretch(w, stretch_m=0.01):
    u = w.mesh.rest_uv[:, 0]
    ends = {"passive": np.flatnonzero(u <= u.min() + 1e-9),
            "active": np.flatnonzero(u >= u.max() - 1e-9)}  # fmt: skip
    for name, v in ends.items():
        w.anchor(name, v)
    start = w.anchors.targets("active")
    for k in range(1, 41):
        w.move_anchor("active", start + np.array([stretch_m * k / 40, 0.0, 0.0]))
        w.step_frame()
    w.step_frames(40)
    from clothlab.platform.equilibrium import EquilibriumSolver

    return EquilibriumSolver(w).solve(ends, support=False)


def _hang(w):
    w.step_frames(80)
    return None


def test_force_solve_on_a_view_reads_what_a_single_world_reads():
    from clothlab.cloth.objects import custom_object

    scene = SceneCfg(cloth=custom_object(0.40, 0.17))
    mesh = cloth_mesh(scene)
    air = np.c_[mesh.rest_uv, np.full(mesh.vertex_count, 1.4)]  # clear of the table
    single = _stretch(ClothWorld(scene, mesh, air))
    batch = ClothBatch(scene, mesh, np.stack([air, air]))
    _, batched = run_lockstep(batch, [_hang, _stretch])
    assert single.converged and batched.converged
    for group in ("active", "passive"):
        assert np.allclose(batched.forces_N[group], single.forces_N[group], rtol=0.01, atol=0.01)
    assert batched.forces_N["active"][0] > 0.1  # it is under tension
    assert sorted(batch.view(1).anchors.groups) == ["active", "passive"]
    assert not batch.view(0).anchors.groups


def _gated_scene():
    scene = _scene()
    return dataclasses.replace(
        scene, solver=dataclasses.replace(scene.solver, self_contact_gated=True)
    )


def _folded_start(mesh, scene):
    from clothlab.cloth.folding import fold_over_line

    flat = np.c_[mesh.rest_uv, np.zeros(mesh.vertex_count)]
    gap = 2.0 * scene.resolved_material.thickness_m
    folded = fold_over_line(flat, np.zeros(2), np.array([1.0, 0.0]), gap)
    folded[:, 2] += scene.table.height_m + 0.005
    return folded


def test_a_cpu_batch_gates_self_contact_by_its_worlds():
    """Flat copies step without self-contact, as their own gated worlds do; one folded world
    turns it on for the whole batch, which then steps as an ungated batch."""
    scene = _gated_scene()
    mesh = cloth_mesh(scene)
    flat, folded = _starts(mesh, scene)[0], _folded_start(mesh, scene)
    both_flat = ClothBatch(scene, mesh, np.stack([flat, flat]))
    single = ClothWorld(scene, mesh, flat)
    for w in (both_flat, single):
        w.step_frames(10)
    assert not both_flat.self_contact_active and both_flat._gate.open == [False, False]
    assert not single.self_contact_active
    n = mesh.vertex_count
    for k in (0, 1):
        got = both_flat.positions()[k * n : (k + 1) * n]
        assert np.abs(got - single.positions()).max() < SAME_PHYSICS_TOL_M
    gated = ClothBatch(scene, mesh, np.stack([flat, folded]))
    ungated = ClothBatch(_scene(), mesh, np.stack([flat, folded]))
    for w in (gated, ungated):
        w.step_frames(10)
    assert gated.self_contact_active and gated._gate.open == [False, True]
    np.testing.assert_array_equal(gated.positions(), ungated.positions())


def test_a_gpu_batch_counts_its_gates_on_the_card():
    from clothlab.platform.batch import batch_gate_class
    from clothlab.platform.contact_gate import WorldsGate
    from clothlab.platform.grid_gate import GridWorldsGate

    assert batch_gate_class("cuda:0") is GridWorldsGate
    assert batch_gate_class("cpu") is WorldsGate


def test_a_batch_with_the_device_gate_gates_as_with_the_k_d_trees(monkeypatch):
    """The GPU's gate, run here on the CPU device, through the batch's own frame step."""
    from clothlab.platform import batch as batch_module
    from clothlab.platform.grid_gate import GridWorldsGate

    monkeypatch.setattr(batch_module, "batch_gate_class", lambda device: GridWorldsGate)
    scene = _gated_scene()
    mesh = cloth_mesh(scene)
    flat, folded = _starts(mesh, scene)[0], _folded_start(mesh, scene)
    for starts, want in (([flat, flat], [False, False]), ([flat, folded], [False, True])):
        batch = ClothBatch(scene, mesh, np.stack(starts))
        assert isinstance(batch._gate, GridWorldsGate)
        batch.step_frames(3)
        assert batch._gate.open == want and batch.self_contact_active == any(want)
