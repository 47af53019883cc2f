"""The batch gate counted on the device against the k-d tree gate it replaces on a GPU."""

from __future__ import annotations

import numpy as np
import pytest

from clothlab.cloth.mesh import rectangle_mesh
from clothlab.errors import ConfigError
from clothlab.platform.contact_gate import ContactGate


def _folded(mesh, gap_m: float) -> np.ndarray:
    uv = mesh.rest_uv
    mid = 0.5 * (uv[:, 1].min() + uv[:, 1].max())
    top = uv[:, 1] > mid
    return np.c_[uv[:, 0], np.where(top, 2.0 * mid - uv[:, 1], uv[:, 1]), np.where(top, gap_m, 0.0)]


def _crumpled(mesh, seed: int) -> np.ndarray:
    """The sheet squashed into a ball of a third of its size, with noise: many near pairs."""
    rng = np.random.default_rng(seed)
    p = np.c_[mesh.rest_uv / 3.0, np.zeros(mesh.vertex_count)]
    return p + rng.normal(0.0, 0.02, p.shape)


@pytest.fixture(scope="module")
def gate():
    mesh = rectangle_mesh(0.5, 0.3, 12)
    return mesh, ContactGate.for_mesh(mesh, 0.006, hold_frames=2)


def _grid(gate, worlds: int):
    from clothlab.platform.grid_gate import GridWorldsGate

    return GridWorldsGate(gate, worlds, "cpu")


def _device(positions: np.ndarray):
    import warp as wp

    return wp.array(positions.astype(np.float32), dtype=wp.vec3, device="cpu")


def test_the_device_count_is_the_k_d_tree_count_of_each_world(gate):
    mesh, g = gate
    worlds = [
        np.c_[mesh.rest_uv, np.zeros(mesh.vertex_count)],
        _folded(mesh, 0.004),
        _crumpled(mesh, 0),
        _crumpled(mesh, 1),
    ]
    got = _grid(g, len(worlds)).counts(_device(np.concatenate(worlds)))
    want = [g.near(w) for w in worlds]
    assert want[0] == 0 and min(want[1:]) > 50  # the cases differ
    np.testing.assert_array_equal(got, want)  # the copies overlap in space: each its own


def test_each_world_holds_its_own_gate(gate):
    mesh, g = gate
    flat, folded = np.c_[mesh.rest_uv, np.zeros(mesh.vertex_count)], _folded(mesh, 0.004)
    grid = _grid(g, 2)
    assert not grid.update(_device(np.concatenate([flat, flat])))
    assert grid.update(_device(np.concatenate([flat, folded])))
    assert grid.open == [False, True] and grid.near_pairs == g.near(folded)
    held = [grid.update(_device(np.concatenate([flat, flat]))) for _ in range(3)]
    assert held == [True, True, False]
    with pytest.raises(ConfigError):
        _grid(g, 0)


def test_a_pair_at_exactly_the_distance_counts_as_in_the_k_d_tree():
    g = ContactGate(np.array([[0, 1], [2, 3]]), 4, distance_m=0.25, hops=1, hold_frames=0)
    p = np.array([[0.0, 0, 0], [10.0, 0, 0], [0.25, 0, 0], [20.0, 0, 0]])  # 0–2: 0.25 m apart
    assert g.near(p) == 1
    assert list(_grid(g, 1).counts(_device(p))) == [1]
