"""The self-contact truncation that builds each edge-edge plane once, against Newton's kernel."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from clothlab.cloth.folding import fold_over_line
from clothlab.cloth.objects import get_object
from clothlab.cloth.resolution import get_resolution
from clothlab.cloth.settle import cloth_mesh
from clothlab.errors import ConfigError
from clothlab.platform.scene import SELF_CONTACT_TRUNCATIONS, SceneCfg, SolverCfg


def _folded_world(truncation: str, frames: int):
    """The small towel folded in half on the table, ungated self-contact, stepped ``frames``."""
    from clothlab.platform.world import ClothWorld

    scene = SceneCfg(
        cloth=get_object("towel-small"),
        resolution=get_resolution("coarse"),
        solver=SolverCfg(
            self_contact=True,
            self_contact_gated=False,
            self_contact_truncation=truncation,
            graph_capture=False,
        ),
    )
    mesh = cloth_mesh(scene)
    flat = np.c_[mesh.rest_uv, np.zeros(mesh.vertex_count)]
    gap = 2.0 * scene.resolved_material.thickness_m
    start = fold_over_line(flat, np.zeros(2), np.array([1.0, 0.0]), gap)
    start[:, 2] += scene.table.height_m + 0.005
    world = ClothWorld(scene, mesh, start)
    world.step_frames(frames)
    return world


@pytest.fixture(scope="module")
def folded():
    """A folded towel whose layers have met (edge-edge and vertex-triangle records stored)."""
    return _folded_world("once-per-pair", 30)


def _factors(world, which: str, displacement: np.ndarray, info=None) -> np.ndarray:
    """Per-vertex truncation factors for ``displacement`` from the last detection's records.

    ``which`` is ``"newton"`` (Newton's kernel) or ``"once"`` (clothlab's, its mirror flags
    marked for ``info`` first).
    """
    import warp as wp
    from newton._src.solvers.vbd.particle_vbd_kernels import (
        apply_planar_truncation_parallel_by_collision,
    )

    from clothlab.platform.truncation import mark_mirrored, truncate_once_per_pair

    s = world.solver
    info = info if info is not None else s.trimesh_collision_info
    inputs = [
        s.pos_prev_collision_detection,
        wp.array(displacement.astype(np.float32), dtype=wp.vec3, device=s.device),
        world.model.tri_indices,
        world.model.edge_indices,
        info,
        s.dat_conservative_bound_relaxation,
    ]
    kernel = apply_planar_truncation_parallel_by_collision
    if which == "once":
        flags = wp.zeros(info.edge_colliding_edges.shape[0] // 2, dtype=wp.int32, device=s.device)
        edges = info.edge_colliding_edges_offsets.shape[0] - 1
        wp.launch(mark_mirrored, dim=edges, inputs=[info], outputs=[flags], device=s.device)
        inputs.append(flags)
        kernel = truncate_once_per_pair
    t = wp.ones(world.model.particle_count, dtype=float, device=s.device)
    wp.launch(
        kernel,
        dim=s.particle_self_contact_evaluation_kernel_launch_size,
        inputs=inputs,
        outputs=[t],
        device=s.device,
    )
    return t.numpy()


def _pressing(world, scale: float) -> np.ndarray:
    """Displacements that drive the folded layers into each other (and some noise)."""
    x = world.solver.pos_prev_collision_detection.numpy()
    mid = np.median(x[:, 2])
    d = np.random.default_rng(1).normal(0.0, 0.2 * scale, x.shape)
    d[:, 2] += np.where(x[:, 2] > mid, -scale, scale)
    return d


def test_the_folded_towel_has_mirrored_edge_pairs(folded):
    """The premise: every stored edge-edge record (e1, e2) has its mirror (e2, e1)."""
    info = folded.solver.trimesh_collision_info
    off, cnt = info.edge_colliding_edges_offsets.numpy(), info.edge_colliding_edges_count.numpy()
    ee = info.edge_colliding_edges.numpy()
    pairs = {(e, int(ee[2 * (off[e] + k) + 1])) for e in range(len(cnt)) for k in range(cnt[e])}
    assert len(pairs) > 100
    assert all((b, a) in pairs for a, b in pairs)


@pytest.mark.parametrize("scale", [0.002, 0.01])
def test_same_truncation_as_newtons_kernel(folded, scale):
    """The same vertices are truncated, by factors equal up to float32 rounding."""
    d = _pressing(folded, scale)
    a, b = _factors(folded, "newton", d), _factors(folded, "once", d)
    assert (a < 1.0).sum() > 20  # the planes bind
    np.testing.assert_array_equal(a < 1.0, b < 1.0)
    np.testing.assert_allclose(b, a, atol=1e-3)  # measured: up to 6e-4


def _with_edge_counts(info, counts: np.ndarray):
    """A copy of the collision-info struct whose edges keep ``counts`` records each."""
    import warp as wp
    from newton._src.geometry.tri_mesh_collision import TriMeshCollisionInfo

    out = TriMeshCollisionInfo()
    for name in TriMeshCollisionInfo.vars:
        setattr(out, name, getattr(info, name))
    device = info.edge_colliding_edges_count.device
    out.edge_colliding_edges_count = wp.array(counts, dtype=wp.int32, device=device)
    return out


def test_a_record_without_its_mirror_is_still_truncated(folded):
    """Where one side of a pair was not stored, the other side's record is truncated."""
    info = folded.solver.trimesh_collision_info
    counts = info.edge_colliding_edges_count.numpy().copy()
    counts[1::2] = 0  # odd edges keep none: their partners' records have no mirror
    lopsided = _with_edge_counts(info, counts)
    d = _pressing(folded, 0.01)
    a, b = _factors(folded, "newton", d, lopsided), _factors(folded, "once", d, lopsided)
    assert (a < 1.0).sum() > 20
    np.testing.assert_array_equal(a < 1.0, b < 1.0)
    np.testing.assert_allclose(b, a, atol=1e-3)  # measured: up to 6e-4


def test_vertex_triangle_records_alone(folded):
    """With no edge-edge records, both kernels truncate by the vertex-triangle planes alike."""
    info = folded.solver.trimesh_collision_info
    vt_only = _with_edge_counts(info, np.zeros_like(info.edge_colliding_edges_count.numpy()))
    d = _pressing(folded, 0.01)
    a, b = _factors(folded, "newton", d, vt_only), _factors(folded, "once", d, vt_only)
    assert (a < 1.0).sum() > 20
    np.testing.assert_array_equal(b, a)  # the same records, the same arithmetic


@pytest.mark.parametrize("truncation", SELF_CONTACT_TRUNCATIONS)
def test_every_truncation_builds_a_solver_that_steps(truncation):
    from clothlab.platform.truncation import solver_class

    world = _folded_world(truncation, 2)
    assert isinstance(world.solver, solver_class(truncation))
    assert np.isfinite(world.positions()).all()


def test_the_default_truncation_is_once_per_pair():
    from clothlab.platform.truncation import deduplicated_vbd

    assert SolverCfg().self_contact_truncation == "once-per-pair"
    assert type(_folded_world("once-per-pair", 0).solver) is deduplicated_vbd()


def test_both_truncations_fold_the_towel_alike():
    """Stepped through the layers' meeting, the two end within 0.1 mm of each other."""
    ends = [_folded_world(t, 40).positions() for t in SELF_CONTACT_TRUNCATIONS]
    assert np.abs(ends[0] - ends[1]).max() < 1e-4


def test_an_unknown_truncation_is_refused():
    with pytest.raises(ConfigError, match="once-per-pair"):
        SolverCfg(self_contact_truncation="twice")
    from clothlab.platform.truncation import solver_class

    with pytest.raises(ConfigError, match="newton"):
        solver_class("twice")
    assert dataclasses.replace(SolverCfg(), self_contact_truncation="newton")


def test_the_solver_flags_the_mirrored_records_at_each_detection(folded):
    """The flags the solver's truncations read: one record of every mirrored pair."""
    info = folded.solver.trimesh_collision_info
    off, cnt = info.edge_colliding_edges_offsets.numpy(), info.edge_colliding_edges_count.numpy()
    stored = [off[e] + k for e in range(len(cnt)) for k in range(cnt[e])]
    flags = folded.solver._built_there.numpy()
    assert len(stored) > 100
    assert flags[stored].sum() == len(stored) // 2  # every record has its mirror (test above)
    # (slots past a list's count keep an older detection's flags; nothing reads them)
