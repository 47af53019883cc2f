"""Choice of the clustering threshold τ, Paper B's Algorithm 3.

Objective (Paper B, Eq. B.8): ψ(τ) = |E_LSR(τ)| if the roadmap built at τ has at most ``c_max``
weakly connected components (isolated nodes count), −∞ otherwise; τ maximises ψ on
``[lower, upper]`` (Paper B: [0, 3] for the simulated tasks, [0, 3.5] for folding; c_max 1 for
normal stacking, 20 for hard stacking and rope-box, 5 for folding).

ψ is piecewise constant: the partition changes only at the dendrogram's merge heights, so ψ has
no slope, and Brent's method on the whole interval settles on whichever plateau its first golden
section points land on; narrow plateaus with more edges are missed. We make it useful in two
steps (strategy ``"scan+brent"``, the default):

1. A coarse scan of ``scan_points`` evenly spaced τ finds the best plateau region.
2. Bounded Brent (``scipy.optimize.minimize_scalar(method="bounded")``) then refines inside the
   bracket formed by the best scan point's two neighbours, where narrower, better plateaus may
   hide between scan points.

For Brent, −∞ is replaced by the finite, graded score −(c − c_max), so that infeasible plateaus
still point towards feasibility and every feasible τ (score |E| ≥ 0) beats every infeasible one.
Ties between evaluated τ with the most edges go to fewer components, then to the τ nearest the
middle of the tied τ range, which keeps τ away from a plateau's edge.

``"brent"`` runs Brent alone on the whole interval (the paper's literal procedure).
``"exhaustive"`` evaluates every distinct partition in the interval (τ = ``lower`` and every
merge height in it) and so finds the true optimum, at one cheap evaluation per merge (≈ 2N: for
2500 pairs 4700 evaluations in 20 s, against 27 in 2 s for ``scan+brent``). Use it when the best
plateau is narrow: on the 6-state toy of the tests with c_max = 10 the scan (0.25 apart) misses
the best plateau — 32 edges, 0.003 wide — and settles on 7 edges.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from clothlab.analysis.lsr.partition import LatentPairs, cluster_tree, partition
from clothlab.analysis.lsr.roadmap import LatentRoadmap, LsrError, RoadmapCfg, build_roadmap
from clothlab.errors import ConfigError

__all__ = ["STRATEGIES", "TauEvaluation", "TauResult", "TauSearchCfg", "optimise_tau"]

STRATEGIES = ("scan+brent", "brent", "exhaustive")
"""Search strategies, see the module docstring."""


@dataclass(frozen=True)
class TauSearchCfg:
    """How τ is searched."""

    lower: float = 0.0
    """Smallest τ tried (latent distance)."""
    upper: float = 3.0
    """Largest τ tried (latent distance; Paper B: 3, folding 3.5)."""
    c_max: int = 1
    """Most weakly connected components a roadmap may have to be feasible."""
    strategy: str = "scan+brent"
    """One of :data:`STRATEGIES`."""
    scan_points: int = 13
    """τ values of the coarse scan, both ends included (``scan+brent`` only)."""
    xatol: float = 1e-3
    """Brent's absolute tolerance on τ (latent distance)."""
    max_brent_evals: int = 60
    """Most objective evaluations Brent may make."""

    def __post_init__(self) -> None:
        if not (np.isfinite(self.lower) and np.isfinite(self.upper) and self.upper > self.lower):
            raise ConfigError(f"need finite lower < upper, got [{self.lower}, {self.upper}]")
        if self.lower < 0:
            raise ConfigError(f"lower must be >= 0 (τ is a distance), got {self.lower}")
        if not isinstance(self.c_max, int) or self.c_max < 1:
            raise ConfigError(f"c_max must be an integer >= 1, got {self.c_max!r}")
        if self.strategy not in STRATEGIES:
            raise ConfigError(f"unknown strategy {self.strategy!r}; choose one of: {STRATEGIES}")
        if self.scan_points < 3:
            raise ConfigError(f"scan_points must be >= 3, got {self.scan_points}")
        if self.xatol <= 0 or self.max_brent_evals < 1:
            raise ConfigError("xatol must be > 0 and max_brent_evals >= 1")


@dataclass(frozen=True)
class TauEvaluation:
    """One evaluation of the objective."""

    tau: float
    """Threshold evaluated."""
    n_edges: int
    """|E| of the roadmap at ``tau``."""
    n_nodes: int
    """|V| of the roadmap at ``tau``."""
    n_components: int
    """Weakly connected components at ``tau``."""
    psi: float
    """ψ: ``n_edges`` if feasible, −∞ otherwise."""
    stage: str
    """``scan``, ``brent`` or ``exhaustive``."""

    @property
    def feasible(self) -> bool:
        """At most c_max components."""
        return bool(np.isfinite(self.psi))


@dataclass(frozen=True)
class TauResult:
    """The chosen τ and what the search saw."""

    tau: float
    """Chosen threshold."""
    n_edges: int
    """|E| at ``tau`` (the maximised ψ)."""
    n_nodes: int
    """|V| at ``tau``."""
    n_components: int
    """Weakly connected components at ``tau`` (≤ c_max)."""
    evaluations: tuple[TauEvaluation, ...]
    """Every evaluation, in the order made."""
    roadmap: LatentRoadmap
    """The roadmap built at ``tau``."""


def _score(ev: TauEvaluation, c_max: int) -> float:
    return float(ev.n_edges) if ev.feasible else -float(ev.n_components - c_max)


def optimise_tau(
    z1: np.ndarray | LatentPairs,
    z2: np.ndarray | None = None,
    action: np.ndarray | None = None,
    u: np.ndarray | None = None,
    *,
    search: TauSearchCfg | None = None,
    roadmap: RoadmapCfg | None = None,
) -> TauResult:
    """Algorithm 3: choose τ for these encoded pairs and build the roadmap there.

    Args:
        z1: (N, d) first encodings, or :class:`LatentPairs` (then leave ``z2``, ``action``, ``u``).
        z2: (N, d) second encodings.
        action: (N,) 1 for action pairs, 0 for no-action pairs.
        u: (N, k) actions or None.
        search: Interval, c_max and strategy.
        roadmap: Metric, direction and pruning of the roadmap (its ``tau`` is replaced).

    Raises:
        LsrError: No τ in the interval gives at most c_max components.
    """
    from scipy.optimize import minimize_scalar

    search = search or TauSearchCfg()
    base = roadmap or RoadmapCfg()
    if isinstance(z1, LatentPairs):
        pairs = z1
    elif z2 is None or action is None:
        raise ConfigError("optimise_tau needs z1, z2 and action (or one LatentPairs)")
    else:
        pairs = LatentPairs.from_arrays(z1, z2, action, u)
    tree = cluster_tree(pairs, base.metric)
    evals: list[TauEvaluation] = []

    def evaluate(tau: float, stage: str) -> float:
        p = partition(
            pairs,
            tree,
            tau,
            directed=base.directed,
            min_members=base.min_members,
            min_edge_count=base.min_edge_count,
        )
        ok = p.n_components <= search.c_max
        ev = TauEvaluation(
            float(tau),
            len(p.edges),
            p.n_nodes,
            p.n_components,
            len(p.edges) if ok else -np.inf,
            stage,
        )
        evals.append(ev)
        return -_score(ev, search.c_max)

    lo, hi = search.lower, search.upper
    if search.strategy == "exhaustive":
        heights = np.unique(tree[:, 2]) if len(tree) else np.zeros(0)
        for tau in [lo, *heights[(heights > lo) & (heights <= hi)].tolist()]:
            evaluate(tau, "exhaustive")
    else:
        if search.strategy == "scan+brent":
            grid = np.linspace(lo, hi, search.scan_points)
            scores = [-evaluate(t, "scan") for t in grid]
            k = int(np.argmax(scores))
            lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
        minimize_scalar(
            lambda t: evaluate(t, "brent"),
            bounds=(lo, hi),
            method="bounded",
            options={"xatol": search.xatol, "maxiter": search.max_brent_evals},
        )
    feasible = [e for e in evals if e.feasible]
    if not feasible:
        fewest = min(evals, key=lambda e: e.n_components)
        raise LsrError(
            f"no τ in [{search.lower}, {search.upper}] gives at most c_max={search.c_max} "
            f"connected components (fewest: {fewest.n_components} at τ={fewest.tau:.4g}); "
            "widen the interval or raise c_max"
        )
    best = max((e.n_edges, -e.n_components) for e in feasible)
    tied = [e for e in feasible if (e.n_edges, -e.n_components) == best]
    middle = 0.5 * (min(e.tau for e in tied) + max(e.tau for e in tied))
    pick = min(tied, key=lambda e: (abs(e.tau - middle), e.tau))
    built = build_roadmap(pairs, cfg=replace(base, tau=pick.tau), tree=tree)
    return TauResult(pick.tau, pick.n_edges, pick.n_nodes, pick.n_components, tuple(evals), built)
