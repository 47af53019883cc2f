"""Latent Space Roadmap building, Paper B's Algorithm 2, on latent encodings.

Input: encoded training pairs ``(z1[i], z2[i], action[i], u[i])``, ``action`` 1 for an *action
pair* (one action moved the system to another state), 0 for a *no-action pair* (same state,
other appearance). Point ``i`` is ``z1[i]``, point ``N + i`` is ``z2[i]``.

- Phase 1 (:func:`~clothlab.analysis.lsr.partition.reference_graph`): a node per point, an edge
  ``i → N + i`` per action pair, carrying ``u``.
- Phase 2: UPGMA (average-linkage) clustering of all points under the metric, cut at height τ
  (points of one cluster have cophenetic distance ≤ τ). Cluster ε = mean + population std of
  its pairwise member distances (0 for one point); its *covered region* is the union of the
  ε-balls around its members.
- Phase 3: a node per cluster, represented by the point of its covered region nearest the
  cluster mean (Algorithm 2, line 3.4): the mean itself when it lies in the region (within ε of
  a member), else the point at distance ε from the nearest member on the segment towards the
  mean; an edge between clusters when an action pair has one point in each, storing its
  support (number of pairs) and the pairs' actions per travel direction.
- Pruning (optional): clusters with < ``min_members`` points are dropped (label -1, they cover
  nothing), then edges with < ``min_edge_count`` supporting pairs. Nodes are numbered in order
  of their smallest point index.

Directed or undirected (:attr:`RoadmapCfg.directed`): Paper B defines the roadmap as a directed
graph (Definition 7): an edge means "this transition was seen". That is the default, and it is
needed where the data hold no inverse of an action (T-shirt folding has no unfold). Box-stacking
and rope-box moves are reversible (the moved box is on top, so it can be put back) and their
data hold each move in one random direction, so build those undirected (``directed=False``, the
same as adding every action pair reversed). Undirected edges are stored with source < target;
the actions seen the other way round are kept apart (:meth:`RoadmapEdge.actions_along`).
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np

from clothlab.analysis.lsr.partition import LatentPairs, check_metric, cluster_tree, partition
from clothlab.errors import ClothlabError, ConfigError

if TYPE_CHECKING:
    import networkx as nx

__all__ = [
    "JSON_FORMAT",
    "LatentRoadmap",
    "LsrError",
    "NodeMatch",
    "RoadmapCfg",
    "RoadmapEdge",
    "build_roadmap",
]

JSON_FORMAT = "clothlab.lsr.roadmap/1"
"""Format tag written by :meth:`LatentRoadmap.to_json` and required by ``from_json``."""


class LsrError(ClothlabError):
    """A roadmap cannot do what was asked (empty roadmap, unreadable file, no plan)."""


@dataclass(frozen=True)
class RoadmapCfg:
    """How the roadmap is built from the encodings."""

    tau: float = 1.0
    """Clustering threshold: the dendrogram height (a latent distance under ``metric``, same
    units as ``z``) at which the UPGMA tree is cut. Chosen by :mod:`~clothlab.analysis.lsr.tau`."""
    metric: str = "cityblock"
    """Latent distance: ``cityblock``/``l1`` (the paper's L1), ``euclidean``/``l2``,
    ``chebyshev``/``linf``."""
    directed: bool = True
    """Directed edges (Definition 7; needed for folding); ``False`` for reversible tasks."""
    min_members: int = 1
    """Clusters with fewer points are pruned (1: no pruning)."""
    min_edge_count: int = 1
    """Edges supported by fewer action pairs are pruned (1: no pruning)."""

    def __post_init__(self) -> None:
        if not (np.isfinite(self.tau) and self.tau >= 0):
            raise ConfigError(f"tau must be a finite distance >= 0, got {self.tau!r}")
        check_metric(self.metric)
        for name in ("min_members", "min_edge_count"):
            value = getattr(self, name)
            if not isinstance(value, int) or value < 1:
                raise ConfigError(f"{name} must be an integer >= 1 (1 = no pruning), got {value!r}")

    @property
    def scipy_metric(self) -> str:
        """The scipy name of :attr:`metric`."""
        return check_metric(self.metric)


def _frozen(a: Any, dtype: Any = float, ndim: int = 1) -> np.ndarray:
    out = np.array(a, dtype=dtype, ndmin=ndim)
    out.setflags(write=False)
    return out


@dataclass(frozen=True, eq=False)
class RoadmapEdge:
    """One roadmap edge and the action pairs behind it."""

    source: int
    """First node (for undirected edges the smaller id)."""
    target: int
    """Second node."""
    count: int
    """Number of action pairs that support the edge (both directions if undirected)."""
    actions: np.ndarray
    """(n, k) actions of the supporting pairs that ran source → target."""
    reverse_actions: np.ndarray
    """(m, k) actions of the pairs that ran target → source (undirected roadmaps only)."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "actions", _frozen(self.actions, ndim=2))
        object.__setattr__(self, "reverse_actions", _frozen(self.reverse_actions, ndim=2))

    def actions_along(self, a: int, b: int) -> np.ndarray:
        """The actions observed when moving from node ``a`` to node ``b`` over this edge."""
        if (a, b) == (self.source, self.target):
            return self.actions
        if (a, b) == (self.target, self.source):
            return self.reverse_actions
        raise LsrError(f"edge {self.source}-{self.target} does not join nodes {a} and {b}")


@dataclass(frozen=True)
class NodeMatch:
    """The node nearest to a latent point."""

    node: int
    """Node whose representative is nearest."""
    distance: float
    """Distance to that representative (latent units, roadmap metric)."""
    covered: bool
    """Whether the point lies in that node's covered region (within ε of one of its members)."""


@dataclass(frozen=True, eq=False)
class LatentRoadmap:
    """A built roadmap (read-only arrays). Build with :func:`build_roadmap`."""

    cfg: RoadmapCfg
    """The configuration it was built with (τ included)."""
    z: np.ndarray
    """(2N, d) all encoded points, ``z1`` then ``z2``."""
    labels: np.ndarray
    """(2N,) node of each point, -1 for points of pruned clusters."""
    representatives: np.ndarray
    """(V,) point index of the member nearest to each node's representative encoding."""
    epsilons: np.ndarray
    """(V,) ε of each node's covered region (latent units)."""
    edges: tuple[RoadmapEdge, ...]
    """Edges, sorted by (source, target)."""
    action_dim: int = 0
    """k, the length of an action (0 when built without actions)."""
    node_points: np.ndarray | None = None
    """(V, d) representative encoding of each node (Algorithm 2, line 3.4); None: the member
    points ``z[representatives]`` (roadmaps written before this field existed)."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "z", _frozen(self.z, ndim=2))
        object.__setattr__(self, "labels", _frozen(self.labels, dtype=int))
        object.__setattr__(self, "representatives", _frozen(self.representatives, dtype=int))
        object.__setattr__(self, "epsilons", _frozen(self.epsilons))
        if self.node_points is not None:
            pts = _frozen(self.node_points, ndim=2).reshape(-1, self.z.shape[1])
            if pts.shape[0] != self.representatives.size:
                raise ConfigError(
                    f"need one representative encoding per node ({self.representatives.size}), "
                    f"got {pts.shape[0]}"
                )
            object.__setattr__(self, "node_points", pts)

    @property
    def directed(self) -> bool:
        """Whether edges have a direction (see the module docstring for why)."""
        return self.cfg.directed

    @property
    def n_nodes(self) -> int:
        """|V|."""
        return int(self.representatives.size)

    @property
    def n_edges(self) -> int:
        """|E| (an undirected edge counts once)."""
        return len(self.edges)

    @property
    def node_z(self) -> np.ndarray:
        """(V, d) representative encodings of the nodes (:attr:`node_points`)."""
        if self.node_points is not None:
            return self.node_points
        return self.z[self.representatives]

    def members(self, node: int) -> np.ndarray:
        """Point indices of the cluster of ``node``."""
        return np.flatnonzero(self.labels == node)

    @cached_property
    def graph(self) -> nx.Graph:
        """The roadmap as a networkx ``DiGraph`` (directed) or ``Graph``.

        Nodes carry ``z`` and ``epsilon``; edges ``count`` and the :class:`RoadmapEdge` ``edge``.
        """
        import networkx as nx

        graph = nx.DiGraph() if self.directed else nx.Graph()
        for node in range(self.n_nodes):
            graph.add_node(node, z=self.node_z[node], epsilon=float(self.epsilons[node]))
        for e in self.edges:
            graph.add_edge(e.source, e.target, count=e.count, edge=e)
        return graph

    @property
    def n_components(self) -> int:
        """Number of weakly connected components."""
        import networkx as nx

        return nx.number_weakly_connected_components(nx.DiGraph(self.graph))

    def edge(self, a: int, b: int) -> RoadmapEdge:
        """The edge that lets a plan move from node ``a`` to node ``b``."""
        data = self.graph.get_edge_data(a, b)
        if data is None:
            raise LsrError(f"no roadmap edge from node {a} to node {b}")
        return data["edge"]

    def _points(self, z: np.ndarray) -> np.ndarray:
        z = np.asarray(z, dtype=float)
        z2 = z[None] if z.ndim == 1 else z
        if z2.ndim != 2 or z2.shape[1] != self.z.shape[1]:
            raise ConfigError(
                f"expected latent points of dimension {self.z.shape[1]}, got {z.shape}"
            )
        if self.n_nodes == 0:
            raise LsrError("the roadmap has no nodes (everything was pruned)")
        return z2

    def distances(self, z: np.ndarray) -> np.ndarray:
        """(n, V) distances of points ``z`` (n, d) or (d,) to every node representative."""
        from scipy.spatial.distance import cdist

        return cdist(self._points(z), self.node_z, self.cfg.scipy_metric)

    def nearest_nodes(self, z: np.ndarray, k: int | None = None) -> np.ndarray:
        """Node ids ordered by distance of their representative to one point ``z`` (d,)."""
        order = np.argsort(self.distances(z)[0], kind="stable")
        return order if k is None else order[:k]

    def covering(self, z: np.ndarray, chunk: int = 256) -> np.ndarray:
        """(n, V) boolean: point inside node's covered region (≤ ε from one of its members).

        Distances are computed ``chunk`` points at a time (memory ~ chunk × 2N floats).
        """
        from scipy.spatial.distance import cdist

        pts = self._points(z)
        order = np.argsort(self.labels, kind="stable")
        order = order[self.labels[order] >= 0]  # live points grouped by node
        members, lab = self.z[order], self.labels[order]
        starts = np.flatnonzero(np.r_[True, lab[1:] != lab[:-1]])
        eps = self.epsilons[lab][None, :]
        out = np.zeros((pts.shape[0], self.n_nodes), dtype=bool)
        for lo in range(0, pts.shape[0], chunk):
            inside = cdist(pts[lo : lo + chunk], members, self.cfg.scipy_metric) <= eps
            out[lo : lo + chunk] = np.logical_or.reduceat(inside, starts, axis=1)
        return out

    def is_covered(self, z: np.ndarray) -> np.ndarray:
        """(n,) whether each point lies in some node's covered region."""
        return self.covering(z).any(axis=1)

    def node_of(self, z: np.ndarray) -> NodeMatch:
        """The nearest node to one point ``z`` (d,) and whether ``z`` is in its region."""
        d = self.distances(z)[0]
        node = int(np.argmin(d))
        return NodeMatch(node, float(d[node]), bool(self.covering(z)[0, node]))

    def to_json(self) -> str:
        """The roadmap as JSON text (floats round-trip exactly)."""
        return json.dumps(
            {
                "format": JSON_FORMAT,
                "cfg": asdict(self.cfg),
                "action_dim": self.action_dim,
                "z": self.z.tolist(),
                "labels": self.labels.tolist(),
                "representatives": self.representatives.tolist(),
                "epsilons": self.epsilons.tolist(),
                "node_z": self.node_z.tolist(),
                "edges": [
                    [e.source, e.target, e.count, e.actions.tolist(), e.reverse_actions.tolist()]
                    for e in self.edges
                ],
            }
        )

    @classmethod
    def from_json(cls, text: str) -> LatentRoadmap:
        """Read what :meth:`to_json` wrote."""
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise LsrError(f"not a roadmap JSON document: {exc}") from None
        if not isinstance(data, dict) or data.get("format") != JSON_FORMAT:
            raise LsrError(f"not a roadmap document of format {JSON_FORMAT!r}")
        k = int(data["action_dim"])

        def acts(rows: list) -> np.ndarray:
            return np.array(rows, dtype=float).reshape(-1, k)

        edges = tuple(
            RoadmapEdge(int(s), int(t), int(c), acts(f), acts(r)) for s, t, c, f, r in data["edges"]
        )
        return cls(
            cfg=RoadmapCfg(**data["cfg"]),
            z=np.array(data["z"], dtype=float).reshape(len(data["labels"]), -1),
            labels=data["labels"],
            representatives=data["representatives"],
            epsilons=data["epsilons"],
            edges=edges,
            action_dim=k,
            node_points=data.get("node_z"),
        )


def build_roadmap(
    z1: np.ndarray | LatentPairs,
    z2: np.ndarray | None = None,
    action: np.ndarray | None = None,
    u: np.ndarray | None = None,
    cfg: RoadmapCfg | None = None,
    *,
    tree: np.ndarray | None = None,
) -> LatentRoadmap:
    """Algorithm 2: build the roadmap of encoded pairs.

    Args:
        z1: (N, d) first encodings, or already validated :class:`LatentPairs` (then leave
            ``z2``, ``action`` and ``u`` out).
        z2: (N, d) second encodings.
        action: (N,) 1 for action pairs, 0 for no-action pairs.
        u: (N, k) actions (ignored for no-action pairs), or None.
        cfg: τ, metric, direction and pruning; defaults to :class:`RoadmapCfg()`.
        tree: A precomputed :func:`cluster_tree` of these pairs under ``cfg.metric`` (saves the
            O(N²) clustering when building at several τ).

    Returns:
        The frozen :class:`LatentRoadmap`.
    """
    from scipy.spatial.distance import cdist, pdist

    cfg = cfg or RoadmapCfg()
    if isinstance(z1, LatentPairs):
        pairs = z1
    elif z2 is None or action is None:
        raise ConfigError("build_roadmap needs z1, z2 and action (or one LatentPairs)")
    else:
        pairs = LatentPairs.from_arrays(z1, z2, action, u)
    tree = cluster_tree(pairs, cfg.metric) if tree is None else tree
    part = partition(
        pairs,
        tree,
        cfg.tau,
        directed=cfg.directed,
        min_members=cfg.min_members,
        min_edge_count=cfg.min_edge_count,
    )
    reps = np.zeros(part.n_nodes, dtype=int)
    eps = np.zeros(part.n_nodes)
    node_points = np.zeros((part.n_nodes, pairs.z.shape[1]))
    for node in range(part.n_nodes):
        members = np.flatnonzero(part.labels == node)
        zc = pairs.z[members]
        if members.size > 1:
            dist = pdist(zc, cfg.scipy_metric)
            eps[node] = float(dist.mean() + dist.std())
        node_points[node] = _representative(zc, eps[node], cfg.scipy_metric)
        near = cdist(node_points[node : node + 1], zc, cfg.scipy_metric)[0]
        reps[node] = members[int(np.argmin(near))]
    edges = []
    ends_a = part.labels[pairs.source]
    for row, (s, t) in enumerate(part.edges):
        mine = part.edge_of_pair == row
        forward = mine & (ends_a == s)
        edges.append(
            RoadmapEdge(
                source=int(s),
                target=int(t),
                count=int(part.counts[row]),
                actions=pairs.u[forward],
                reverse_actions=pairs.u[mine & ~forward],
            )
        )
    return LatentRoadmap(
        cfg=cfg,
        z=pairs.z,
        labels=part.labels,
        representatives=reps,
        epsilons=eps,
        edges=tuple(edges),
        action_dim=int(pairs.u.shape[1]),
        node_points=node_points,
    )


def _representative(members: np.ndarray, eps: float, metric: str) -> np.ndarray:
    """Algorithm 2, line 3.4: the point of the covered region nearest the cluster mean.

    The covered region is the union of the ε-balls around ``members`` (m, d). If the mean lies
    in it, it is its own nearest point; otherwise the nearest point lies on the ball of the
    nearest member m*, on the segment from the mean towards m*, at distance ε from m* (for any
    norm the distance from a point c to a ball is ‖c − m*‖ − ε, reached along that segment).

    Args:
        members: The cluster's encodings.
        eps: Its ε (0: the region is the members themselves).
        metric: scipy metric name.

    Returns:
        The (d,) representative encoding.
    """
    from scipy.spatial.distance import cdist

    centre = members.mean(axis=0)
    dist = cdist(centre[None], members, metric)[0]
    k = int(np.argmin(dist))
    if dist[k] <= eps:
        return centre
    return centre + (1.0 - eps / dist[k]) * (members[k] - centre)
