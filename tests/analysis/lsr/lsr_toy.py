"""Synthetic latent data with a known state graph, shared by the LSR core tests."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

STATE_EDGES = ((0, 1), (1, 2), (2, 3), (3, 4), (4, 5), (5, 0), (0, 3))
"""Directed transitions of the 6-state toy task (each seen only in this direction)."""
N_STATES = 6
DIM = 6


@dataclass
class ToyPairs:
    z1: np.ndarray
    z2: np.ndarray
    action: np.ndarray
    u: np.ndarray
    s1: np.ndarray
    s2: np.ndarray
    centres: np.ndarray

    @property
    def states(self) -> np.ndarray:
        """Ground-truth state of every roadmap point (z1 rows, then z2 rows)."""
        return np.concatenate([self.s1, self.s2])


def centres(spacing: float = 3.0) -> np.ndarray:
    """State centres: scaled unit vectors, so any two are 2·spacing apart in L1."""
    return spacing * np.eye(N_STATES, DIM)


def sample(rng: np.random.Generator, states: np.ndarray, spread: float = 0.05) -> np.ndarray:
    return centres()[states] + rng.normal(0.0, spread, (len(states), DIM))


def toy_pairs(
    seed: int = 0,
    per_edge: int = 8,
    per_state: int = 10,
    spread: float = 0.05,
    edges: tuple[tuple[int, int], ...] = STATE_EDGES,
    n_states: int = N_STATES,
) -> ToyPairs:
    """Action pairs along ``edges`` (u = (from, to)), no-action pairs within each state."""
    rng = np.random.default_rng(seed)
    s1, s2, u = [], [], []
    for a, b in edges:
        s1 += [a] * per_edge
        s2 += [b] * per_edge
        u += [(a, b)] * per_edge
    n_act = len(s1)
    for s in range(n_states):
        s1 += [s] * per_state
        s2 += [s] * per_state
        u += [(0, 0)] * per_state
    s1, s2 = np.array(s1), np.array(s2)
    action = (np.arange(len(s1)) < n_act).astype(int)
    return ToyPairs(
        z1=sample(rng, s1, spread),
        z2=sample(rng, s2, spread),
        action=action,
        u=np.array(u, dtype=float),
        s1=s1,
        s2=s2,
        centres=centres(),
    )


def node_states(roadmap, states: np.ndarray) -> dict[int, int]:
    """Majority ground-truth state of every node."""
    return {
        v: int(np.bincount(states[roadmap.members(v)]).argmax()) for v in range(roadmap.n_nodes)
    }
