"""Scores of a Latent Space Roadmap against ground truth (Paper B Sec. 9.1, Paper E Sec. 6).

The caller supplies the task knowledge as two callables: ``is_valid_transition(a, b)``, whether
one action can take state ``a`` to state ``b`` (for box stacking: the stacking rules), and
``state_of(x)``, the state shown by an observation ``x`` — a decoded image when a ``decode``
callable ((n, d) encodings -> n observations) is given, else the encoding itself. States are any
hashable labels (ints, tuples, strings).

Definitions (V nodes, E edges, ``states`` the true state of every roadmap point):

- *majority state* of a node: the most frequent true state among its members (ties: the state
  of the tied member with the lowest point index). Paper E calls it the node's true state.
- *edge correctness* c_e: legal edges / |E|; a directed edge (a, b) is legal when
  ``is_valid_transition(maj(a), maj(b))``; an undirected one when that holds both ways (plans
  may traverse it either way). NaN without edges.
- *homogeneity* h_c and *completeness* c_c (scikit-learn, entropy based, in [0, 1]) of the node
  labels against the true states; *silhouette* s_c: mean silhouette coefficient of the points
  under the roadmap metric, in [-1, 1], NaN unless 2 ≤ V ≤ points − 1. Points of pruned clusters
  are left out of all three.
- *path scores* over start/goal pairs from a hold-out set (default 1000 random pairs of distinct
  hold-out indices, seeded): a path ``v_0 … v_L`` of :func:`~clothlab.analysis.lsr.planner.plan`
  is *correct* when σ(v_0) is the start's true state, σ(v_L) the goal's, and every step
  (σ(v_t), σ(v_t+1)) is a valid transition, with σ(v) = ``state_of`` of node v's representative.
  % all: pairs whose plan has paths and all of them correct; % any: at least one correct (no
  path: neither); % trans: valid steps / all steps, over every path of every pair (a step shared
  by two paths counts twice); NaN when no path has a step. Percentages are 0–100.
- *covered-region recognition*: the share (0–1) of given encodings that lie in some node's
  covered region; for hold-out encodings of true states higher is better, for
  out-of-distribution encodings lower is better.
"""

from __future__ import annotations

import itertools
from collections import Counter
from collections.abc import Callable, Hashable, Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from clothlab.analysis.lsr.planner import plan
from clothlab.analysis.lsr.roadmap import LatentRoadmap
from clothlab.errors import ConfigError

__all__ = [
    "ClusterScores",
    "LsrReport",
    "PathScores",
    "cluster_scores",
    "covered_fraction",
    "edge_correctness",
    "evaluate_roadmap",
    "legal_edges",
    "majority_states",
    "path_scores",
]

ValidFn = Callable[[Any, Any], bool]


def _check_states(roadmap: LatentRoadmap, states: Sequence[Hashable]) -> list[Hashable]:
    states = list(states)
    if len(states) != len(roadmap.labels):
        raise ConfigError(
            f"need one true state per roadmap point ({len(roadmap.labels)}: z1 rows then z2 "
            f"rows), got {len(states)}"
        )
    return states


def majority_states(roadmap: LatentRoadmap, states: Sequence[Hashable]) -> list[Hashable]:
    """Majority true state of every node (see the module docstring)."""
    states = _check_states(roadmap, states)
    out = []
    for node in range(roadmap.n_nodes):
        counts = Counter(states[i] for i in roadmap.members(node))
        out.append(counts.most_common(1)[0][0])  # ties: first inserted = lowest index
    return out


def legal_edges(
    roadmap: LatentRoadmap, states: Sequence[Hashable], is_valid_transition: ValidFn
) -> list[bool]:
    """Legality of every edge of ``roadmap.edges`` (in order)."""
    maj = majority_states(roadmap, states)
    out = []
    for e in roadmap.edges:
        a, b = maj[e.source], maj[e.target]
        ok = bool(is_valid_transition(a, b))
        if not roadmap.directed:
            ok = ok and bool(is_valid_transition(b, a))
        out.append(ok)
    return out


def edge_correctness(
    roadmap: LatentRoadmap, states: Sequence[Hashable], is_valid_transition: ValidFn
) -> float:
    """c_e: the fraction of legal edges (NaN without edges)."""
    legal = legal_edges(roadmap, states, is_valid_transition)
    return float(np.mean(legal)) if legal else float("nan")


@dataclass(frozen=True)
class ClusterScores:
    """Clustering scores of the roadmap's nodes."""

    homogeneity: float
    """h_c in [0, 1]: every node holds one state."""
    completeness: float
    """c_c in [0, 1]: every state lies in one node."""
    silhouette: float
    """s_c in [-1, 1] under the roadmap metric (NaN if undefined)."""


def cluster_scores(
    roadmap: LatentRoadmap,
    states: Sequence[Hashable],
    *,
    silhouette_sample: int | None = None,
    seed: int = 0,
) -> ClusterScores:
    """h_c, c_c and s_c (``silhouette_sample`` points at most for s_c, drawn with ``seed``)."""
    from sklearn.metrics import completeness_score, homogeneity_score, silhouette_score

    states = _check_states(roadmap, states)
    live = np.flatnonzero(roadmap.labels >= 0)
    ids: dict[Hashable, int] = {}
    truth = np.array([ids.setdefault(states[i], len(ids)) for i in live])
    pred = roadmap.labels[live]
    sil = float("nan")
    if 2 <= len(np.unique(pred)) <= len(live) - 1:
        sil = float(
            silhouette_score(
                roadmap.z[live],
                pred,
                metric=roadmap.cfg.scipy_metric,
                sample_size=silhouette_sample,
                random_state=seed,
            )
        )
    return ClusterScores(
        float(homogeneity_score(truth, pred)), float(completeness_score(truth, pred)), sil
    )


def covered_fraction(roadmap: LatentRoadmap, z: np.ndarray) -> float:
    """Share (0–1) of encodings ``z`` (n, d) inside some node's covered region."""
    return float(np.mean(roadmap.is_covered(z)))


@dataclass(frozen=True)
class PathScores:
    """Planning scores over start/goal pairs (percentages 0–100)."""

    pct_all: float
    """% all: pairs whose every shortest path is correct."""
    pct_any: float
    """% any: pairs with at least one correct shortest path."""
    pct_trans: float
    """% trans: valid steps among all steps of all paths (NaN if there were none)."""
    n_pairs: int
    """Start/goal pairs evaluated."""
    n_no_path: int
    """Pairs for which no path was found."""

    def as_dict(self) -> dict[str, float]:
        """The scores as a plain dict."""
        return asdict(self)


def path_scores(
    roadmap: LatentRoadmap,
    z_holdout: np.ndarray,
    states_holdout: Sequence[Hashable],
    is_valid_transition: ValidFn,
    state_of: Callable[[Any], Hashable],
    *,
    decode: Callable[[np.ndarray], Sequence[Any]] | None = None,
    n_pairs: int = 1000,
    seed: int = 0,
    pairs: Sequence[tuple[int, int]] | None = None,
    fallback: int = 3,
) -> PathScores:
    """% all, % any and % trans of plans between hold-out encodings.

    Args:
        roadmap: The roadmap.
        z_holdout: (n, d) hold-out encodings.
        states_holdout: Their n true states.
        is_valid_transition: Task checker.
        state_of: State of an observation (decoded image, or encoding without ``decode``).
        decode: (m, d) encodings -> m observations, or None.
        n_pairs: Random start/goal pairs (distinct indices) when ``pairs`` is None.
        seed: Seed of the random pairs.
        pairs: Explicit (start index, goal index) pairs instead of random ones.
        fallback: See :func:`~clothlab.analysis.lsr.planner.plan`.
    """
    z_holdout = np.asarray(z_holdout, dtype=float)
    truth = list(states_holdout)
    n = len(truth)
    if z_holdout.ndim != 2 or z_holdout.shape[0] != n:
        raise ConfigError(
            f"need (n, d) hold-out encodings and n states, got {z_holdout.shape}, {n}"
        )
    if pairs is None:
        if n < 2 or n_pairs < 1:
            raise ConfigError("random pairs need at least 2 hold-out encodings and n_pairs >= 1")
        rng = np.random.default_rng(seed)
        start = rng.integers(n, size=n_pairs)
        goal = (start + rng.integers(1, n, size=n_pairs)) % n
        pairs = list(zip(start.tolist(), goal.tolist(), strict=True))
    sigma: dict[int, Hashable] = {}

    def state(node: int) -> Hashable:
        if node not in sigma:
            z = roadmap.node_z[node : node + 1]
            sigma[node] = state_of(decode(z)[0] if decode else z[0])
        return sigma[node]

    n_all = n_any = n_none = steps = valid_steps = 0
    for i, j in pairs:
        p = plan(roadmap, z_holdout[i], z_holdout[j], fallback=fallback)
        if not p.found:
            n_none += 1
            continue
        correct = []
        for path in p.paths:
            ok = [
                bool(is_valid_transition(state(a), state(b))) for a, b in itertools.pairwise(path)
            ]
            steps += len(ok)
            valid_steps += sum(ok)
            ends = state(path[0]) == truth[i] and state(path[-1]) == truth[j]
            correct.append(ends and all(ok))
        n_all += all(correct)
        n_any += any(correct)
    total = len(pairs)
    trans = 100.0 * valid_steps / steps if steps else float("nan")
    return PathScores(100.0 * n_all / total, 100.0 * n_any / total, trans, total, n_none)


@dataclass(frozen=True)
class LsrReport:
    """Every score of one roadmap (see the module docstring for the definitions)."""

    n_nodes: int
    """|V|."""
    n_edges: int
    """|E|."""
    edge_correctness: float
    """c_e in [0, 1]."""
    clusters: ClusterScores
    """h_c, c_c, s_c."""
    paths: PathScores
    """% all, % any, % trans."""
    covered_in: float
    """Share of hold-out encodings recognised as covered (higher is better)."""
    covered_out: float | None
    """Share of out-of-distribution encodings taken as covered (lower is better), if given."""

    def as_dict(self) -> dict[str, Any]:
        """Nested plain dict (JSON-ready)."""
        return asdict(self)


def evaluate_roadmap(
    roadmap: LatentRoadmap,
    states: Sequence[Hashable],
    z_holdout: np.ndarray,
    states_holdout: Sequence[Hashable],
    is_valid_transition: ValidFn,
    state_of: Callable[[Any], Hashable],
    *,
    z_out: np.ndarray | None = None,
    decode: Callable[[np.ndarray], Sequence[Any]] | None = None,
    n_pairs: int = 1000,
    seed: int = 0,
    silhouette_sample: int | None = None,
) -> LsrReport:
    """All scores at once; ``states`` are the true states of the roadmap's points."""
    return LsrReport(
        n_nodes=roadmap.n_nodes,
        n_edges=roadmap.n_edges,
        edge_correctness=edge_correctness(roadmap, states, is_valid_transition),
        clusters=cluster_scores(roadmap, states, silhouette_sample=silhouette_sample, seed=seed),
        paths=path_scores(
            roadmap,
            z_holdout,
            states_holdout,
            is_valid_transition,
            state_of,
            decode=decode,
            n_pairs=n_pairs,
            seed=seed,
        ),
        covered_in=covered_fraction(roadmap, z_holdout),
        covered_out=None if z_out is None else covered_fraction(roadmap, z_out),
    )
