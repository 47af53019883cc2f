"""The element-wise stiffness assembly against differences of whole force evaluations."""

import numpy as np
import pytest

from clothlab.cloth.objects import custom_object, get_object
from clothlab.cloth.resolution import get_resolution
from clothlab.cloth.settle import cloth_mesh
from clothlab.platform.elastic64 import Elastic64
from clothlab.platform.equilibrium import EquilibriumSolver
from clothlab.platform.scene import SceneCfg
from clothlab.platform.stiffness import (
    StiffnessFD,
    _project_blocks,
    coupling_graph,
    distance2_colouring,
)
from clothlab.platform.world import ClothWorld


def test_distance2_colouring_separates_neighbourhoods():
    mesh = cloth_mesh(SceneCfg(cloth=get_object("towel-small")))
    graph = coupling_graph(mesh.vertex_count, mesh.faces, np.zeros((0, 4), dtype=int))
    colour = distance2_colouring(graph)
    for c in range(colour.max() + 1):
        counts = np.asarray(graph[np.flatnonzero(colour == c)].sum(axis=0)).ravel()
        assert counts.max() <= 1  # no vertex is a neighbour of two vertices of one colour


@pytest.fixture(scope="module")
def crumpled():
    """A small strip bent and stretched out of its rest shape (membrane and bending loaded)."""
    scene = SceneCfg(cloth=custom_object(0.12, 0.08), resolution=get_resolution("coarse"))
    mesh = cloth_mesh(scene)
    rng = np.random.default_rng(3)
    u, v = mesh.rest_uv.T
    pos = np.c_[1.1 * u, v, 1.2 + 0.05 * np.sin(12 * u)] + rng.normal(0, 2e-3, (len(u), 3))
    world = ClothWorld(scene, mesh, pos)
    return EquilibriumSolver(world), pos


def test_stiffness_equals_the_difference_of_whole_force_evaluations(crumpled):
    solver, pos = crumpled
    k = solver.stiffness(pos).toarray()
    n, h = pos.shape[0], 1e-5
    dense = np.zeros((3 * n, 3 * n))
    for j in range(3 * n):
        plus, minus = pos.copy(), pos.copy()
        plus.flat[j] += h
        minus.flat[j] -= h
        dense[:, j] = (solver.elastic_forces(plus) - solver.elastic_forces(minus)).ravel() / (2 * h)
    scale = np.abs(dense).max()
    assert scale > 1.0  # the state is loaded: the comparison is not of zeros
    assert np.abs(k - dense).max() < 5e-3 * scale  # float32 round-off of both differences


def test_stiffness_is_symmetric_and_kept_for_the_same_positions(crumpled):
    solver, pos = crumpled
    k = solver.stiffness(pos)
    assert solver.stiffness(pos.copy()) is k  # same state: no new assembly
    dense = k.toarray()
    assert np.abs(dense - dense.T).max() < 2e-3 * np.abs(dense).max()  # a conservative force


def test_bending_blocks_match_the_float64_bending_hessian(crumpled):
    """The bending part alone (the membrane dominates the whole matrix's comparison above)."""
    solver, pos = crumpled
    model = solver.world.model
    stiffness = StiffnessFD(model, solver.world.device, 1e-5, 2e-3)
    stiffness(pos)
    cols = stiffness._edge_out.numpy()  # [edge, a, b, d] = column d of vertex b: ∂f_a/∂x_b[d]
    mine = -cols.transpose(0, 1, 4, 2, 3).reshape(len(cols), 12, 12).astype(np.float64)
    e, props = model.edge_indices.numpy(), model.edge_bending_properties.numpy()
    used = (e[:, 0] >= 0) & (e[:, 1] >= 0) & (props[:, 0] > 0.0)
    reference = Elastic64(model, model.particle_count).element_hessians(pos)[1]
    scale = np.abs(reference).max()
    assert scale > 0.0 and used.sum() == len(reference) > 10  # bent: the blocks are loaded
    assert np.abs(mine[used] - reference).max() < 1e-2 * scale  # float32 differences
    assert not np.abs(mine[~used]).any()  # boundary edges bend nothing


def _energy_hessians(cols: np.ndarray) -> np.ndarray:
    """``(E, 3k, 3k)`` element energy Hessians from columns ``[e, a, b, d, c]``."""
    n, k = cols.shape[0], cols.shape[1]
    return -cols.transpose(0, 1, 4, 2, 3).reshape(n, 3 * k, 3 * k).astype(np.float64)


def test_projection_is_the_nearest_semidefinite_hessian_of_each_element(crumpled):
    """Each element's projected Hessian is semi-definite, adds only what the negative
    eigenvalues took away, and by exactly their size (the nearest semi-definite matrix)."""
    solver, pos = crumpled
    stiffness = StiffnessFD(solver.world.model, solver.world.device, 1e-5, 2e-3)
    stiffness(pos)
    for out in (stiffness._tri_out, stiffness._edge_out):
        cols = out.numpy()
        raw = _energy_hessians(cols)
        raw = 0.5 * (raw + raw.transpose(0, 2, 1))
        projected = _energy_hessians(_project_blocks(cols))
        scale = np.abs(raw).max()
        lam = np.linalg.eigvalsh(raw)
        assert (lam[:, 0] < -1e-3 * scale).any()  # some elements are indefinite: a real test
        assert np.linalg.eigvalsh(projected)[:, 0].min() > -1e-9 * scale
        added = projected - raw
        assert np.linalg.eigvalsh(added)[:, 0].min() > -1e-9 * scale  # it only adds stiffness
        taken = np.sqrt((np.minimum(lam, 0.0) ** 2).sum(axis=1))
        assert np.allclose(np.linalg.norm(added, axis=(1, 2)), taken, atol=1e-9 * scale)


def test_projected_stiffness_is_negative_semidefinite(crumpled):
    solver, pos = crumpled
    k = solver.stiffness(pos, projected=True).toarray()
    assert np.linalg.eigvalsh(0.5 * (k + k.T)).max() < 1e-9 * np.abs(k).max()
