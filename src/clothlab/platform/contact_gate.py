"""When does a cloth need self-contact? Two parts of it near each other in space.

VBD's self-contact costs most of a frame on the CPU even where nothing touches: it queries every
vertex–triangle and edge–edge pair within its radius and truncates every move against them
(docs/performance.md: 10–12 ms a frame of the coarse towel with it, 5.5 ms without). A single
layer lying or hanging needs none of it. :class:`ContactGate` says, frame by frame, whether any
two vertices that are far apart *along the mesh* (more than ``hops`` edges) have come within
``distance_m`` of each other *in space*: a fold closing, layers touching, a hanging cloth
swinging onto itself. Neighbours on the mesh are always near in space, so they do not count.

The distance must cover what self-contact itself would see before the next check: a vertex can
touch a triangle whose corners are a whole edge away, and the cloth moves during a frame. So
``distance_m`` defaults to the longest rest edge plus twice the contact query radius plus 1 cm,
and ``hops`` to 1.5 × that distance in mean edge lengths. A gate that opened stays open for
``hold_frames`` after the last near pair (no flicker while layers slide).
"""

from __future__ import annotations

import math

import numpy as np

from clothlab.errors import ConfigError


def _edge_lengths(mesh) -> tuple[np.ndarray, np.ndarray]:
    """A ``ClothMesh``'s unique edges ``(E, 2)`` and their rest lengths ``(E,)`` [m]."""
    e = mesh.edges()
    return e, np.linalg.norm(mesh.rest_uv[e[:, 0]] - mesh.rest_uv[e[:, 1]], axis=1)


def gate_distance_m(mesh, query_radius_m: float) -> float:
    """The default gate distance: longest rest edge + 2 × the query radius + 1 cm [m]."""
    return float(_edge_lengths(mesh)[1].max()) + 2.0 * query_radius_m + 0.01


class ContactGate:
    """Frame-by-frame test for cloth parts near each other (see the module docstring).

    Args:
        edges: ``(E, 2)`` mesh edges (``ClothMesh.edges()``).
        n: Vertex count.
        distance_m: Two vertices closer than this in space are near [m].
        hops: ... unless they are at most this many mesh edges apart.
        hold_frames: The gate stays open this many frames after the last near pair.
    """

    def __init__(self, edges: np.ndarray, n: int, distance_m: float, hops: int, hold_frames: int):
        from scipy import sparse

        if distance_m <= 0.0 or hops < 1 or hold_frames < 0:
            raise ConfigError(
                f"contact gate: distance {distance_m} m must be > 0, hops {hops} >= 1 and hold "
                f"{hold_frames} frames >= 0"
            )
        self.distance_m, self.hops, self.hold_frames = float(distance_m), int(hops), hold_frames
        e = np.asarray(edges, dtype=np.int64)
        adj = sparse.coo_matrix((np.ones(len(e), bool), (e[:, 0], e[:, 1])), shape=(n, n))
        adj = (adj + adj.T + sparse.identity(n, dtype=bool, format="coo")).tocsr().astype(bool)
        reach = adj
        for _ in range(self.hops - 1):
            reach = (reach @ adj).astype(bool)
        coo = reach.tocoo()
        upper = coo.row < coo.col  # query_pairs gives i < j
        self._n = n
        self._reach_keys = np.sort(coo.row[upper].astype(np.int64) * n + coo.col[upper])
        """Sorted ``i * n + j`` (``i < j``) of the vertex pairs at most ``hops`` edges apart."""
        self._open_for = 0
        self.near_pairs = 0
        """Near pairs found by the last :meth:`update`."""

    @classmethod
    def for_mesh(cls, mesh, query_radius_m: float, hold_frames: int) -> ContactGate:
        """The gate with the default distance and hops for ``mesh`` (a ``ClothMesh``)."""
        edges, lengths = _edge_lengths(mesh)
        d = gate_distance_m(mesh, query_radius_m)
        hops = max(2, math.ceil(1.5 * d / float(lengths.mean())))
        return cls(edges, mesh.vertex_count, d, hops, hold_frames)

    def near(self, positions: np.ndarray) -> int:
        """Number of vertex pairs within the distance in space but more than ``hops`` apart."""
        from scipy.spatial import cKDTree

        pairs = cKDTree(positions).query_pairs(self.distance_m, output_type="ndarray")
        if not len(pairs):
            return 0
        keys = pairs[:, 0].astype(np.int64) * self._n + pairs[:, 1]
        at = np.searchsorted(self._reach_keys, keys)
        at[at == len(self._reach_keys)] = 0
        return int((self._reach_keys[at] != keys).sum())

    on_device = False
    """:meth:`update` takes a host copy of the positions."""

    @property
    def vertex_count(self) -> int:
        """Vertices of the cloth the gate is for."""
        return self._n

    def reach_table(self) -> tuple[np.ndarray, np.ndarray]:
        """The reach set as rows ``(offsets, cols)``.

        ``cols[offsets[i]:offsets[i + 1]]`` are the ``j > i`` (sorted) at most ``hops`` edges
        from ``i``; ``offsets`` has ``N + 1`` entries.
        """
        rows, cols = self._reach_keys // self._n, self._reach_keys % self._n
        return np.searchsorted(rows, np.arange(self._n + 1)), cols

    def update(self, positions: np.ndarray) -> bool:
        """Is self-contact needed for the next frame, the cloth being at ``positions``?"""
        return self.hold(self.near(positions))

    def hold(self, near_pairs: int) -> bool:
        """The gate after a frame with ``near_pairs`` near pairs: open, held open or closed."""
        self.near_pairs = near_pairs
        if near_pairs:
            self._open_for = self.hold_frames
            return True
        held = self._open_for > 0
        self._open_for = max(self._open_for - 1, 0)
        return held


class WorldsGate:
    """The gate of a batch: one :class:`ContactGate` per world, open while any world's is.

    A batch has one solver for all its worlds, so it steps with self-contact whenever one world
    needs it; a world whose own gate is closed then gets self-contact it could do without (the
    always-on stepping, no worse). Each world's gate sees only that world's vertices: the
    worlds' cloths overlap in space, and one gate over all of them would see them near.

    Args:
        gate: The gate of one world's cloth (its reach set is shared by all the copies).
        worlds: Number of worlds; the positions :meth:`update` gets are ``worlds`` blocks of
            ``gate``'s vertex count.
    """

    on_device = False
    """:meth:`update` takes a host copy of the positions."""

    def __init__(self, gate: ContactGate, worlds: int):
        import copy

        if worlds < 1:
            raise ConfigError(f"a batch gate needs at least one world, got {worlds}")
        self.gates = [copy.copy(gate) for _ in range(worlds)]
        self.near_pairs = 0
        """Near pairs found by the last :meth:`update`, over all worlds."""
        self.open = [False] * worlds
        """Each world's own gate after the last :meth:`update`."""

    def counts(self, positions) -> list[int]:
        """Per world, the near pairs of ``positions`` (``(W·N, 3)``), a k-d tree each."""
        per_world = np.asarray(positions).reshape(len(self.gates), -1, 3)
        return [gate.near(p) for gate, p in zip(self.gates, per_world, strict=True)]

    def update(self, positions) -> bool:
        """Is self-contact needed in any world for the next frame?"""
        counts = [int(c) for c in self.counts(positions)]
        self.open = [gate.hold(c) for gate, c in zip(self.gates, counts, strict=True)]
        self.near_pairs = sum(counts)
        return any(self.open)
