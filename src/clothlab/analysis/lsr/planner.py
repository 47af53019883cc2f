"""Planning on a Latent Space Roadmap (Paper B, Sec. 6.3) and execution with re-planning.

A plan works on encodings only: the caller encodes the start and goal observations, and decodes
the plan's representative encodings into images with its own decoder (:meth:`Plan.decode`).

- :func:`plan`: the nodes nearest to the start and goal encodings (representative distance under
  the roadmap metric), then **all** shortest paths between them (fewest edges, following edge
  direction on a directed roadmap; ``networkx.all_shortest_paths``). If the goal cannot be
  reached from the start node, node pairs further away are tried — nearest-but-one start or
  goal node, and so on up to ``fallback`` ranks, pairs with the smallest summed rank first
  (fallback pairs whose start is their goal are skipped).
- :func:`path_actions`: the action of each step of a path, from an action proposal callable (the
  APN) or, without one, the element-wise median of the actions stored on the edge for that
  travel direction (Paper B's action averaging baseline uses the mean; the median ignores
  outliers). For discrete actions the median of an even number of values may fall between two.
- :func:`replan`: execution that observes, plans, executes only the first action of the first
  shortest path (or the one ``choose`` picks) and repeats, so a failed or wrong action is
  absorbed by the next plan. The goal is reached when the observation's nearest node is the
  goal's nearest node.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from clothlab.analysis.lsr.roadmap import LatentRoadmap, LsrError
from clothlab.errors import ConfigError

__all__ = ["Execution", "Plan", "ProposeFn", "path_actions", "plan", "replan"]

ProposeFn = Callable[[np.ndarray, np.ndarray], np.ndarray]
"""Action proposal: (n, d) current encodings, (n, d) next encodings -> (n, k) actions."""


@dataclass(frozen=True, eq=False)
class Plan:
    """All shortest node paths from a start to a goal encoding."""

    start_node: int
    """Node the paths start from (nearest to the start, or a fallback)."""
    goal_node: int
    """Node the paths end at."""
    paths: tuple[tuple[int, ...], ...]
    """Every shortest path as node ids, start and goal included; empty if none was found."""
    latent: tuple[np.ndarray, ...]
    """(L, d) representative encodings of each path's nodes."""
    fallback_rank: tuple[int, int]
    """Rank of the start and goal node among the nearest ones ((0, 0): the nearest two)."""

    @property
    def found(self) -> bool:
        """Whether at least one path was found."""
        return bool(self.paths)

    @property
    def n_steps(self) -> int:
        """Actions per path (all shortest paths have the same length); -1 if none."""
        return len(self.paths[0]) - 1 if self.paths else -1

    def decode(self, decoder: Callable[[np.ndarray], Any]) -> list[Any]:
        """Apply ``decoder`` to each path's (L, d) encodings (e.g. the VAE decoder -> images)."""
        return [decoder(z) for z in self.latent]


def plan(
    roadmap: LatentRoadmap, z_start: np.ndarray, z_goal: np.ndarray, *, fallback: int = 3
) -> Plan:
    """All shortest paths between the nodes nearest to ``z_start`` and ``z_goal`` (each (d,)).

    Args:
        roadmap: The roadmap.
        z_start: Start encoding.
        z_goal: Goal encoding.
        fallback: How many further-away nodes per end may be tried when no path joins the
            nearest ones (0: none).

    Returns:
        The plan; ``plan.found`` is False when no tried node pair is joined.
    """
    import networkx as nx

    if not isinstance(fallback, int) or fallback < 0:
        raise ConfigError(f"fallback must be an integer >= 0, got {fallback!r}")
    starts = roadmap.nearest_nodes(z_start, fallback + 1)
    goals = roadmap.nearest_nodes(z_goal, fallback + 1)
    ranks = sorted(
        ((i, j) for i in range(len(starts)) for j in range(len(goals))),
        key=lambda r: (r[0] + r[1], max(r), r[0]),
    )
    graph = roadmap.graph
    for i, j in ranks:
        s, g = int(starts[i]), int(goals[j])
        if s == g and (i, j) != (0, 0):
            continue  # a fallback that starts at the goal is no plan
        if nx.has_path(graph, s, g):
            paths = tuple(tuple(p) for p in nx.all_shortest_paths(graph, s, g))
            latent = tuple(roadmap.node_z[list(p)] for p in paths)
            return Plan(s, g, paths, latent, (i, j))
    return Plan(int(starts[0]), int(goals[0]), (), (), (0, 0))


def path_actions(
    roadmap: LatentRoadmap, path: Sequence[int], propose: ProposeFn | None = None
) -> np.ndarray:
    """(L - 1, k) actions for the steps of ``path`` (node ids).

    Args:
        roadmap: The roadmap the path runs on.
        path: Node ids, consecutive ones joined by an edge.
        propose: Action proposal callable (e.g. :meth:`ApnModel.predict
            <clothlab.analysis.lsr.apn.ApnModel.predict>`); without it the median of the actions
            stored on each edge for that direction is used.

    Raises:
        LsrError: Two consecutive nodes are not joined, or (without ``propose``) no action was
            observed in that direction.
    """
    path = [int(v) for v in path]
    steps = list(itertools.pairwise(path))
    for a, b in steps:
        roadmap.edge(a, b)  # raises if the step is not an edge
    if propose is not None:
        if not steps:
            return np.zeros((0, roadmap.action_dim))
        z = roadmap.node_z
        out = np.asarray(propose(z[path[:-1]], z[path[1:]]), dtype=float)
        return out.reshape(len(steps), -1)
    rows = []
    for a, b in steps:
        seen = roadmap.edge(a, b).actions_along(a, b)
        if len(seen) == 0:
            raise LsrError(
                f"no action was observed from node {a} to node {b} (the data only hold the "
                "other direction); pass propose= (an action proposal network)"
            )
        rows.append(np.median(seen, axis=0))
    return np.array(rows, dtype=float).reshape(len(steps), roadmap.action_dim)


@dataclass(frozen=True, eq=False)
class Execution:
    """What :func:`replan` did."""

    reached: bool
    """Whether the last observation's nearest node is the goal node."""
    n_actions: int
    """Actions executed."""
    nodes: tuple[int, ...]
    """Nearest node of every observation, the first (before any action) included."""
    actions: tuple[np.ndarray, ...]
    """Every executed action."""
    reason: str
    """``goal``, ``no path`` or ``max steps``."""


def replan(
    roadmap: LatentRoadmap,
    z_goal: np.ndarray,
    observe: Callable[[], np.ndarray],
    act: Callable[[np.ndarray], Any],
    *,
    propose: ProposeFn | None = None,
    choose: Callable[[Plan], int] | None = None,
    max_actions: int = 50,
    fallback: int = 3,
) -> Execution:
    """Execute towards ``z_goal`` with a new plan after every action.

    Args:
        roadmap: The roadmap.
        z_goal: Goal encoding (d,).
        observe: Returns the encoding (d,) of the current observation.
        act: Executes one action (k,); its result is ignored (the next observation tells).
        propose: Action proposal callable, see :func:`path_actions`.
        choose: Picks which of a plan's shortest paths to follow (index); default the first.
        max_actions: Most actions executed before giving up.
        fallback: See :func:`plan`.
    """
    nodes: list[int] = []
    actions: list[np.ndarray] = []
    goal = int(roadmap.nearest_nodes(z_goal, 1)[0])
    while True:
        z = observe()
        here = int(roadmap.nearest_nodes(z, 1)[0])
        nodes.append(here)
        if here == goal:
            return Execution(True, len(actions), tuple(nodes), tuple(actions), "goal")
        if len(actions) >= max_actions:
            return Execution(False, len(actions), tuple(nodes), tuple(actions), "max steps")
        p = plan(roadmap, z, z_goal, fallback=fallback)
        if not p.found or p.n_steps == 0:
            return Execution(False, len(actions), tuple(nodes), tuple(actions), "no path")
        path = p.paths[choose(p) if choose else 0]
        u = path_actions(roadmap, path[:2], propose)[0]
        act(u)
        actions.append(u)
