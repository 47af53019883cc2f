"""Phases 1 and 2 of Algorithm 2 as cheap array operations: pairs, dendrogram, partition.

:func:`partition` gives the roadmap's graph structure at one clustering threshold τ — node of
every point, edges with their support, number of weakly connected components — without the
per-cluster ε and representatives, so that the τ search (:mod:`~clothlab.analysis.lsr.tau`) can
evaluate many τ on one dendrogram. :func:`~clothlab.analysis.lsr.roadmap.build_roadmap` adds
Phase 3 on top. The conventions (point numbering, pruning, undirected edge order) are described
in :mod:`~clothlab.analysis.lsr.roadmap`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from clothlab.errors import ConfigError

if TYPE_CHECKING:
    import networkx as nx

__all__ = [
    "METRICS",
    "LatentPairs",
    "Partition",
    "check_metric",
    "cluster_tree",
    "partition",
    "reference_graph",
]

METRICS: dict[str, str] = {
    "cityblock": "cityblock",
    "l1": "cityblock",
    "euclidean": "euclidean",
    "l2": "euclidean",
    "chebyshev": "chebyshev",
    "linf": "chebyshev",
}
"""Accepted metric names and the scipy metric each means (L1, L2, L∞)."""


def check_metric(metric: str) -> str:
    """Return the scipy name of ``metric`` or raise :class:`ConfigError` listing the choices."""
    if metric not in METRICS:
        raise ConfigError(f"unknown metric {metric!r}; choose one of: {sorted(METRICS)}")
    return METRICS[metric]


@dataclass(frozen=True, eq=False)
class LatentPairs:
    """Encoded training pairs, validated, as the roadmap sees them.

    Build with :meth:`from_arrays`. ``z`` holds all ``2N`` points; action pair ``j`` runs from
    point ``source[j]`` to point ``target[j]`` with action ``u[j]``.
    """

    z: np.ndarray
    """(2N, d) points: ``z1`` then ``z2``."""
    source: np.ndarray
    """(A,) point index of the first state of each action pair."""
    target: np.ndarray
    """(A,) point index of the second state of each action pair."""
    u: np.ndarray
    """(A, k) action of each action pair; k = 0 when no actions were given."""

    @classmethod
    def from_arrays(
        cls,
        z1: np.ndarray,
        z2: np.ndarray,
        action: np.ndarray,
        u: np.ndarray | None = None,
    ) -> LatentPairs:
        """Validate ``z1, z2`` (N, d), ``action`` (N,) in {0, 1} and ``u`` (N, k) or None."""
        z1 = np.asarray(z1, dtype=float)
        z2 = np.asarray(z2, dtype=float)
        if z1.ndim != 2 or z1.shape != z2.shape or z1.shape[0] == 0:
            raise ConfigError(
                f"z1 and z2 must be non-empty (N, d) arrays of one shape, got {z1.shape} and "
                f"{z2.shape}"
            )
        n = z1.shape[0]
        a = np.asarray(action)
        if a.shape != (n,) or not np.isin(a, (0, 1)).all():
            raise ConfigError(f"action must be ({n},) flags in {{0, 1}}, got shape {a.shape}")
        if u is None:
            u_all = np.zeros((n, 0))
        else:
            u_all = np.asarray(u, dtype=float)
            u_all = u_all[:, None] if u_all.ndim == 1 else u_all
            if u_all.ndim != 2 or u_all.shape[0] != n:
                raise ConfigError(f"u must be ({n}, k) actions, got shape {np.shape(u)}")
        z = np.concatenate([z1, z2])
        if not np.isfinite(z).all() or not np.isfinite(u_all[a == 1]).all():
            raise ConfigError("z1, z2 and the actions of action pairs must be finite")
        rows = np.flatnonzero(a == 1)
        return cls(z=z, source=rows, target=rows + n, u=u_all[rows])

    @property
    def n_points(self) -> int:
        """Number of encoded points (2N)."""
        return int(self.z.shape[0])


def reference_graph(pairs: LatentPairs) -> nx.DiGraph:
    """Phase 1: the reference graph.

    Nodes are point indices (attribute ``z``), edges the action pairs (attribute ``u``).
    """
    import networkx as nx

    graph = nx.DiGraph()
    graph.add_nodes_from((i, {"z": pairs.z[i]}) for i in range(pairs.n_points))
    for s, t, u in zip(pairs.source, pairs.target, pairs.u, strict=True):
        graph.add_edge(int(s), int(t), u=u)
    return graph


def cluster_tree(pairs: LatentPairs, metric: str = "cityblock") -> np.ndarray:
    """Phase 2's UPGMA dendrogram of all points (scipy linkage matrix, heights in latent units)."""
    from scipy.cluster.hierarchy import linkage

    name = check_metric(metric)
    if pairs.n_points < 2:
        return np.zeros((0, 4))
    return linkage(pairs.z, method="average", metric=name)


@dataclass(frozen=True, eq=False)
class Partition:
    """The roadmap's graph structure at one τ, without ε or representatives (cheap)."""

    labels: np.ndarray
    """(2N,) node of each point, -1 where its cluster was pruned."""
    n_nodes: int
    """Nodes left after pruning."""
    edges: np.ndarray
    """(E, 2) node pairs; undirected edges with source < target."""
    edge_of_pair: np.ndarray
    """(A,) edge row each action pair supports, -1 if none (same node, pruned)."""
    counts: np.ndarray
    """(E,) supporting action pairs per edge."""
    n_components: int
    """Weakly connected components (isolated nodes count)."""


def partition(
    pairs: LatentPairs,
    tree: np.ndarray,
    tau: float,
    *,
    directed: bool = True,
    min_members: int = 1,
    min_edge_count: int = 1,
) -> Partition:
    """Cut ``tree`` at height ``tau``, prune, and find the edges and components.

    Args:
        pairs: The encoded pairs.
        tree: Their :func:`cluster_tree`.
        tau: Cut height (latent distance).
        directed: Keep edge direction (else edges are node pairs with source < target).
        min_members: Clusters with fewer points are dropped.
        min_edge_count: Edges with fewer supporting action pairs are dropped.
    """
    from scipy.cluster.hierarchy import fcluster
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    if pairs.n_points == 1:
        raw = np.zeros(1, dtype=int)
    else:
        raw = fcluster(tree, t=float(tau), criterion="distance") - 1
    sizes = np.bincount(raw)
    first = np.full(sizes.size, pairs.n_points)
    np.minimum.at(first, raw, np.arange(pairs.n_points))
    kept = np.flatnonzero(sizes >= min_members)
    kept = kept[np.argsort(first[kept])]
    renumber = np.full(sizes.size, -1)
    renumber[kept] = np.arange(kept.size)
    labels = renumber[raw]
    a, b = labels[pairs.source], labels[pairs.target]
    live = (a >= 0) & (b >= 0) & (a != b)
    ends = np.stack([a, b], axis=1)
    if not directed:
        ends = np.sort(ends, axis=1)
    edge_of_pair = np.full(a.size, -1)
    edges = np.zeros((0, 2), dtype=int)
    counts = np.zeros(0, dtype=int)
    if live.any():
        edges, inverse, counts = np.unique(
            ends[live], axis=0, return_inverse=True, return_counts=True
        )
        strong = counts >= min_edge_count
        new_row = np.where(strong, np.cumsum(strong) - 1, -1)
        edge_of_pair[live] = new_row[inverse.ravel()]
        edges, counts = edges[strong], counts[strong]
    n_components = 0
    if kept.size:
        adj = coo_matrix(
            (np.ones(len(edges)), (edges[:, 0], edges[:, 1])), shape=(kept.size, kept.size)
        )
        n_components = int(connected_components(adj, directed=True, connection="weak")[0])
    return Partition(labels, int(kept.size), edges, edge_of_pair, counts, n_components)
