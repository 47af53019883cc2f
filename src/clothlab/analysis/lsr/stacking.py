"""Box stacking (Paper B's validation task): rules, states, actions and transitions.

Four *distinguishable* boxes (ids 0–3, each with its own texture) stand in a vertical 3 × 3 grid
seen from the front: three columns and three height levels. A cell holds at most one box. The
stacking rules are: a box can be picked only when no box is on top of it (it is the top of its
column), and it can be released only on the ground or on top of another box inside the grid
(the lowest free cell of another column); boxes are never added or removed.

How the 288 configurations arise: the state is which box, if any, occupies each cell. Gravity
makes every column a stack, so a state is an ordered triple of stacks. The column heights
``(h0, h1, h2)`` sum to 4 with each ``h ≤ 3`` (the grid has three levels): 15 compositions of 4
into three parts minus the three with a part of 4 leaves 12 occupancy patterns (Paper E's "12
placements" for interchangeable boxes), and the 4! = 24 orders of the distinguishable boxes over
the four occupied cells give 12 × 24 = 288 states.

Conventions: a cell is ``(row, col)`` with ``row`` the height level (0 = on the ground, 2 = top)
and ``col`` the column (0 = left in the image). An action is ``u = (pick_row, pick_col,
release_row, release_col)``. The state is a tuple of three columns, each a tuple of box ids from
the ground up; :func:`state_to_grid` gives the 3 × 3 cell array (``-1`` = empty, row 0 = ground).
"""

from __future__ import annotations

from functools import cache
from itertools import permutations

import numpy as np

from clothlab.errors import ConfigError

__all__ = [
    "EMPTY",
    "N_BOXES",
    "N_COLS",
    "N_ROWS",
    "Action",
    "StackState",
    "action_between",
    "all_states",
    "apply",
    "check_state",
    "grid_to_state",
    "inverse_action",
    "is_legal",
    "is_valid_transition",
    "legal_actions",
    "state_index",
    "state_to_grid",
    "transition_count",
]

N_BOXES = 4
"""Boxes in play (always all of them)."""
N_ROWS = 3
"""Height levels of the grid (row 0 = ground)."""
N_COLS = 3
"""Columns of the grid (col 0 = left)."""
EMPTY = -1
"""Grid value of an empty cell."""

StackState = tuple[tuple[int, ...], tuple[int, ...], tuple[int, ...]]
"""Three columns, each the box ids from the ground up."""
Action = tuple[int, int, int, int]
"""``(pick_row, pick_col, release_row, release_col)``."""


def check_state(state: StackState) -> StackState:
    """Return ``state`` as a canonical tuple of tuples, or raise if it breaks the rules.

    Raises:
        ConfigError: Wrong number of columns, a column taller than the grid, or not every box
            exactly once.
    """
    cols = tuple(tuple(int(b) for b in col) for col in state)
    if len(cols) != N_COLS:
        raise ConfigError(f"a stacking state has {N_COLS} columns, got {len(cols)}: {state!r}")
    if any(len(c) > N_ROWS for c in cols):
        raise ConfigError(f"a column holds at most {N_ROWS} boxes: {state!r}")
    boxes = sorted(b for c in cols for b in c)
    if boxes != list(range(N_BOXES)):
        raise ConfigError(f"every box 0..{N_BOXES - 1} must appear exactly once, got {state!r}")
    return cols  # type: ignore[return-value]


@cache
def all_states() -> tuple[StackState, ...]:
    """All 288 states, in a fixed (sorted) order; see the module docstring for the count."""
    states: set[StackState] = set()
    for order in permutations(range(N_BOXES)):
        for h0 in range(N_ROWS + 1):
            for h1 in range(N_ROWS + 1):
                h2 = N_BOXES - h0 - h1
                if 0 <= h2 <= N_ROWS:
                    cut = (h0, h0 + h1)
                    states.add((order[: cut[0]], order[cut[0] : cut[1]], order[cut[1] :]))
    return tuple(sorted(states))


@cache
def _index() -> dict[StackState, int]:
    return {s: i for i, s in enumerate(all_states())}


def state_index(state: StackState) -> int:
    """Position of ``state`` in :func:`all_states` (0–287)."""
    return _index()[check_state(state)]


def state_to_grid(state: StackState) -> np.ndarray:
    """The ``(3, 3)`` int array ``grid[row, col]`` of box ids (``EMPTY`` = -1, row 0 = ground)."""
    grid = np.full((N_ROWS, N_COLS), EMPTY, dtype=np.int64)
    for c, col in enumerate(check_state(state)):
        for r, box in enumerate(col):
            grid[r, c] = box
    return grid


def grid_to_state(grid: np.ndarray) -> StackState:
    """Inverse of :func:`state_to_grid`.

    Raises:
        ConfigError: The grid is not 3 × 3, has a floating box (an empty cell below a box), or
            does not hold every box exactly once.
    """
    g = np.asarray(grid)
    if g.shape != (N_ROWS, N_COLS):
        raise ConfigError(f"a stacking grid is {N_ROWS} × {N_COLS}, got shape {g.shape}")
    cols = []
    for c in range(N_COLS):
        col = [int(v) for v in g[:, c]]
        height = sum(v != EMPTY for v in col)
        if any(v == EMPTY for v in col[:height]):
            raise ConfigError(f"column {c} has a box above an empty cell: {col} (ground first)")
        cols.append(tuple(col[:height]))
    return check_state(tuple(cols))  # type: ignore[arg-type]


def legal_actions(state: StackState) -> list[Action]:
    """Every action the stacking rules allow in ``state`` (pick a top box, release elsewhere)."""
    cols = check_state(state)
    out: list[Action] = []
    for pc, src in enumerate(cols):
        if not src:
            continue
        for rc, dst in enumerate(cols):
            if rc != pc and len(dst) < N_ROWS:
                out.append((len(src) - 1, pc, len(dst), rc))
    return out


def is_legal(state: StackState, u: Action) -> bool:
    """Whether action ``u`` is allowed in ``state``."""
    return tuple(int(v) for v in u) in legal_actions(state)


def apply(state: StackState, u: Action) -> StackState:
    """The state after action ``u``.

    Raises:
        ConfigError: ``u`` breaks the stacking rules in ``state`` (the message lists the legal
            actions).
    """
    u = tuple(int(v) for v in u)  # type: ignore[assignment]
    if not is_legal(state, u):
        raise ConfigError(
            f"action {u} (pick row, pick col, release row, release col) is not allowed in "
            f"{state!r}; legal actions: {legal_actions(state)}"
        )
    cols = [list(c) for c in check_state(state)]
    box = cols[u[1]].pop()
    cols[u[3]].append(box)
    return tuple(tuple(c) for c in cols)  # type: ignore[return-value]


def inverse_action(u: Action) -> Action:
    """The action that undoes ``u`` (pick where it released, release where it picked)."""
    return (u[2], u[3], u[0], u[1])


def action_between(a: StackState, b: StackState) -> Action | None:
    """The single legal action taking ``a`` to ``b``, or ``None`` if there is none."""
    for u in legal_actions(a):
        if apply(a, u) == check_state(b):
            return u
    return None


def is_valid_transition(a: StackState, b: StackState) -> bool:
    """Whether one legal action turns state ``a`` into state ``b`` (``a == b`` is not one)."""
    return action_between(a, b) is not None


def transition_count() -> int:
    """Number of directed legal transitions over all 288 states."""
    return sum(len(legal_actions(s)) for s in all_states())
