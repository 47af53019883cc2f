"""The simulated folding task of the Latent Space Roadmap: corner folds of a square towel.

A square towel lies flat on the table, centred on the world origin. Each of its four corners
(``TL``, ``TR``, ``BR``, ``BL`` as seen by the top camera: top left is ``-x, +y``) is either
lying at home or folded in towards the centre, so the task has **16 states**; the text form joins
the folded corners in that order (``TL+BR``) and ``flat`` is none. Actions are single-grasp
pick-and-place folds:

- ``fold c``: pick corner ``c`` at table height (``h = 0``: every layer under the gripper) and
  release it at :attr:`FoldTaskCfg.fold_fraction` of the way from its home to the centre, which
  folds a triangle over along a line between two edge points;
- ``unfold c``: pick the tip of the folded corner ``c`` from the top layer only (``h = 1``) and
  release it back at its home.

Both kinds are legal in every state that allows them, so the task is reversible (the T-shirt of
Paper B had no unfold; its roadmap is built directed, and so is this one, from the observed
directions). Stopping the folded tips short of the centre (0.8 by default) keeps the four tips
apart, so an unfold picks one flap, not all.

The true state of a simulated cloth is read from its geometry (:func:`read_state`): each corner
vertex must lie within :attr:`FoldTaskCfg.state_tolerance` (a fraction of the home-to-target
distance) of its home or of its folded target; anything else is an undefined state (``None``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from clothlab.errors import ConfigError
from clothlab.validate import require_positive, require_range

__all__ = [
    "CORNERS",
    "FoldAction",
    "FoldTaskCfg",
    "all_fold_states",
    "apply_fold",
    "corner_vertices",
    "format_fold_state",
    "legal_fold_actions",
    "parse_fold_state",
    "read_state",
]

CORNERS: tuple[str, ...] = ("TL", "TR", "BR", "BL")
"""Corner names as the top camera sees them (image rows grow towards ``-y``)."""
_CORNER_SIGNS = {"TL": (-1, 1), "TR": (1, 1), "BR": (1, -1), "BL": (-1, -1)}
_MESH_CORNER = {"TL": "-u+v", "TR": "+u+v", "BR": "+u-v", "BL": "-u-v"}

FoldState = frozenset
"""A state: the set of folded corner names."""


@dataclass(frozen=True)
class FoldTaskCfg:
    """The towel, its simulation and the fold primitive (SI units)."""

    side_m: float = 0.30
    """Side of the square towel [m] (the benchmark's 30 × 30 cm small towel)."""
    material: str = "cotton-terry"
    """Cloth material (:data:`clothlab.cloth.materials.MATERIALS`)."""
    cells: int = 10
    """Mesh cells along a side, even. A fold line runs along the mesh's alternating diagonals
    when ``fold_fraction · cells / 2`` is an even whole number (defaults: 4); otherwise it
    crosses cells and the fold bunches up."""
    physics_rate_hz: float = 250.0
    """VBD substep rate [Hz] (a divisor of the 1 kHz control rate)."""
    iterations: int = 5
    """VBD iterations per substep."""
    fold_fraction: float = 0.8
    """A folded tip's target, as a fraction of the way from its home to the centre [-]."""
    travel_s: float = 0.8
    """Duration of the carry from pick to release [s]."""
    settle_s: float = 0.4
    """Simulated time after the release before the cloth is observed [s]."""
    lift_ratio: float = 0.5
    """Arc height of the carry as a fraction of its horizontal length (at least 3 cm) [-]."""
    grasp_radius_m: float = 0.02
    """Vertices within this horizontal distance of the pick point are grasped [m]."""
    top_layer_band_m: float = 0.0015
    """``h = 1``: only grasped vertices within this of the highest one are kept [m] (less than
    the spacing of two layers in contact, about the cloth's thickness)."""
    release_gap_m: float = 0.004
    """Release height above the highest cloth under the release point [m]."""
    pick_noise_m: float = 0.003
    """Standard deviation of the executed pick point around the commanded one (data) [m]."""
    release_noise_m: float = 0.006
    """Standard deviation of the executed release point (data) [m]."""
    view_side_m: float = 0.42
    """Side of the square area the top camera sees, centred on the origin [m]."""
    state_tolerance: float = 0.3
    """A corner is home or folded within this fraction of its home-to-target distance [-]."""

    def __post_init__(self) -> None:
        require_range("towel side", self.side_m, 0.1, 1.0, "m")
        require_range("cells", self.cells, 2, 60)
        if self.cells % 2:
            raise ConfigError(
                f"cells must be even (got {self.cells}): only then do the mesh diagonals run "
                "along every corner's fold line"
            )
        require_positive("physics rate", self.physics_rate_hz, "Hz")
        require_range("iterations", self.iterations, 1, 100)
        require_range("fold fraction", self.fold_fraction, 0.3, 0.95)
        require_positive("travel time", self.travel_s, "s")
        require_range("settle time", self.settle_s, 0.0, 10.0, "s")
        require_range("lift ratio", self.lift_ratio, 0.0, 2.0)
        require_positive("grasp radius", self.grasp_radius_m, "m")
        require_positive("top-layer band", self.top_layer_band_m, "m")
        require_range("release gap", self.release_gap_m, 0.0, 0.05, "m")
        require_range("pick noise", self.pick_noise_m, 0.0, 0.05, "m")
        require_range("release noise", self.release_noise_m, 0.0, 0.05, "m")
        if self.view_side_m <= self.side_m:
            raise ConfigError(
                f"the camera's view ({self.view_side_m} m) must be larger than the towel "
                f"({self.side_m} m)"
            )
        require_range("state tolerance", self.state_tolerance, 0.05, 0.49)

    def home_xy(self, corner: str) -> np.ndarray:
        """Home position of a corner on the flat towel [m]."""
        sx, sy = _CORNER_SIGNS[corner]
        return 0.5 * self.side_m * np.array([sx, sy], dtype=float)

    def target_xy(self, corner: str) -> np.ndarray:
        """Where a fold releases the corner [m]."""
        return (1.0 - self.fold_fraction) * self.home_xy(corner)

    @property
    def fold_length_m(self) -> float:
        """Distance from a corner's home to its folded target [m]."""
        return self.fold_fraction * self.side_m / math.sqrt(2.0)


@dataclass(frozen=True)
class FoldAction:
    """A symbolic action: fold or unfold one corner."""

    kind: str
    """``fold`` or ``unfold``."""
    corner: str
    """One of :data:`CORNERS`."""

    @property
    def top_layer(self) -> bool:
        """The pick height flag ``h``: 1 (top layer only) for an unfold."""
        return self.kind == "unfold"

    def __str__(self) -> str:
        return f"{self.kind} {self.corner}"


def all_fold_states() -> list[frozenset]:
    """The 16 states, flat first, in a fixed order."""
    masks = sorted(range(16), key=lambda m: (m.bit_count(), [i for i in range(4) if m >> i & 1]))
    return [frozenset(c for i, c in enumerate(CORNERS) if m >> i & 1) for m in masks]


def format_fold_state(state: frozenset | None) -> str:
    """``TL+BR`` (corners in :data:`CORNERS` order), ``flat`` for none, ``?`` for undefined."""
    if state is None:
        return "?"
    if not state:
        return "flat"
    return "+".join(c for c in CORNERS if c in state)


def parse_fold_state(text: str) -> frozenset:
    """Inverse of :func:`format_fold_state` (any case).

    Raises:
        ConfigError: Not ``flat`` or a list of distinct corner names.
    """
    t = text.strip().upper()
    if t == "FLAT":
        return frozenset()
    parts = [p.strip() for p in t.split("+")]
    if not parts or any(p not in CORNERS for p in parts) or len(set(parts)) != len(parts):
        raise ConfigError(
            f"a folding state is 'flat' or the folded corners among {', '.join(CORNERS)} joined "
            f"by '+', e.g. 'TL' or 'TL+BR'; got {text!r}"
        )
    return frozenset(parts)


def legal_fold_actions(state: frozenset) -> list[FoldAction]:
    """Every action the state allows: fold an unfolded corner, unfold a folded one."""
    return [FoldAction("unfold" if c in state else "fold", c) for c in CORNERS]


def apply_fold(state: frozenset, action: FoldAction) -> frozenset:
    """The state after a successful action.

    Raises:
        ConfigError: The action is not legal in ``state``.
    """
    if action not in legal_fold_actions(state):
        raise ConfigError(f"{action} is not legal in state {format_fold_state(state)}")
    return state - {action.corner} if action.kind == "unfold" else state | {action.corner}


def corner_vertices(mesh) -> dict[str, int]:
    """Vertex index of each named corner of the towel's rectangle mesh."""
    corners = mesh.corners
    return {c: corners[_MESH_CORNER[c]] for c in CORNERS}


def read_state(positions: np.ndarray, corners: dict[str, int], cfg: FoldTaskCfg):
    """The true state of a simulated towel, or ``None`` if a corner is neither home nor folded.

    Args:
        positions: ``(N, 3)`` vertex positions [m].
        corners: :func:`corner_vertices` of the mesh.
        cfg: The task (homes, targets, tolerance).
    """
    tol = cfg.state_tolerance * cfg.fold_length_m
    folded = set()
    for c in CORNERS:
        xy = np.asarray(positions)[corners[c], :2]
        if np.linalg.norm(xy - cfg.target_xy(c)) < tol:
            folded.add(c)
        elif np.linalg.norm(xy - cfg.home_xy(c)) >= tol:
            return None
    return frozenset(folded)
