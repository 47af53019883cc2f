"""The self-contact gate of a batch, evaluated where the cloth is: a Warp hash grid per frame.

:class:`~clothlab.platform.contact_gate.WorldsGate` builds a k-d tree of each world's cloth on
the host every frame: fine for a CPU batch of a few worlds, more than a whole GPU step for
hundreds. :class:`GridWorldsGate` answers the same question with one Warp kernel over all
worlds' vertices on the cloth's own device: a hash grid grouped by world (the worlds overlap in
space; a grouped query visits only its own world's points), and for each vertex the others of
its world within the gate distance that are more than the gate's ``hops`` apart on the mesh
(looked up, per vertex, in the gate's sorted reach set). Only the per-world pair counts come
back to the host, where each world's hold is kept by its own :class:`ContactGate`.

Counted pairs are those of :meth:`ContactGate.near` (within the distance, ``<=``, and not
within ``hops``), in float32 instead of float64: a pair within rounding of the distance may be
counted by one and not the other. ``tests/platform/test_grid_gate.py`` compares the two.
"""

from __future__ import annotations

import numpy as np
import warp as wp

from clothlab.platform.contact_gate import ContactGate, WorldsGate


@wp.func
def _reached(cols: wp.array[wp.int32], lo: int, hi: int, j: int):
    """Whether the sorted ``cols[lo:hi]`` holds ``j`` (binary search)."""
    while lo < hi:
        mid = (lo + hi) // 2
        c = cols[mid]
        if c == j:
            return True
        if c < j:
            lo = mid + 1
        else:
            hi = mid
    return False


@wp.kernel
def count_near_far_pairs(
    points: wp.array[wp.vec3],
    grid: wp.uint64,
    n: int,
    distance: float,
    reach_offsets: wp.array[wp.int32],
    reach_cols: wp.array[wp.int32],
    near: wp.array[wp.int32],
):
    """Per world, the vertex pairs ``i < j`` within ``distance`` and more than the hops apart."""
    i = wp.tid()
    world = i // n
    li = i - world * n
    p = points[i]
    query = wp.hash_grid_query(grid, p, distance, world)
    j = int(0)  # noqa: UP018, RUF046 (Warp: a mutable loop variable)
    count = int(0)  # noqa: UP018, RUF046
    while wp.hash_grid_query_next(query, j):
        if j > i and wp.length(points[j] - p) <= distance:  # noqa: SIM102 (the search after)
            if not _reached(reach_cols, reach_offsets[li], reach_offsets[li + 1], j - world * n):
                count += 1
    if count > 0:
        wp.atomic_add(near, world, count)


class GridWorldsGate(WorldsGate):
    """:class:`WorldsGate` with the near pairs counted on the device (see the module docstring).

    Args:
        gate: The gate of one world's cloth (distance, hops, hold and reach set are taken
            from it).
        worlds: Number of worlds; :meth:`update` gets ``worlds`` blocks of ``gate``'s vertices.
        device: The Warp device of the positions.
    """

    on_device = True
    """:meth:`update` takes the device array of positions, not a host copy."""

    def __init__(self, gate: ContactGate, worlds: int, device):
        super().__init__(gate, worlds)
        offsets, cols = gate.reach_table()
        self.worlds, self.n, self.distance_m = worlds, gate.vertex_count, gate.distance_m
        self._device = device
        self._offsets = wp.array(offsets.astype(np.int32), dtype=wp.int32, device=device)
        self._cols = wp.array(cols.astype(np.int32), dtype=wp.int32, device=device)
        self._groups = wp.array(
            np.repeat(np.arange(worlds, dtype=np.int32), self.n), dtype=wp.int32, device=device
        )
        self._near = wp.zeros(worlds, dtype=wp.int32, device=device)
        self._grid = wp.HashGrid(64, 64, 64, device=device)  # cells wrap every 64: ~5 m here

    def counts(self, positions) -> np.ndarray:
        """Per world, the near pairs of ``positions`` (a ``(W·N,)`` vec3 device array)."""
        self._grid.build(positions, self.distance_m, groups=self._groups)
        self._near.zero_()
        wp.launch(
            count_near_far_pairs,
            dim=self.worlds * self.n,
            inputs=[
                positions,
                self._grid.id,
                self.n,
                self.distance_m,
                self._offsets,
                self._cols,
            ],
            outputs=[self._near],
            device=self._device,
        )
        return self._near.numpy()
