"""Task 3's success test: has the head passed through the neck hole, with the shirt below it?

The protocol's goal (SPEC §3): the head has passed through the T-shirt's neck hole and the whole
T-shirt lies below the head's top part (the plane of its cut face). On the mesh:

- **through the neck** — the neck ring, projected on the horizontal plane, winds around the
  head's axis (winding number ±1). The stand joins the head to the table, so a closed ring can
  only come to encircle it below the head by passing over the head: with the second condition
  this is the head having gone through the hole, not the shirt lying beside it;
- **below the top part** — every vertex is below the cut plane.

:func:`dressing_state` also names the states between, for the report: ``beside`` (the ring does
not enclose the axis), ``on top`` (it does, but cloth is still above the cut plane: caught on the
head), ``dressed``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class DressingState:
    """What the shirt's mesh says about the head."""

    encloses: bool
    """The neck ring winds around the head's axis (horizontal projection)."""
    highest_above_cut_m: float
    """Height of the shirt's highest vertex above the head's cut plane [m] (negative: below)."""
    ring_lowest_above_cut_m: float
    """Height of the neck ring's lowest vertex above the cut plane [m]."""

    @property
    def dressed(self) -> bool:
        """The protocol's success: through the neck and wholly below the top part."""
        return self.encloses and self.highest_above_cut_m < 0.0

    @property
    def label(self) -> str:
        """``dressed``, ``on top`` or ``beside``."""
        if self.dressed:
            return "dressed"
        return "on top" if self.encloses else "beside"

    def note(self) -> str:
        """One line for the report."""
        return (
            f"shirt {self.label}: neck ring {'encloses' if self.encloses else 'misses'} the head "
            f"axis, highest point {self.highest_above_cut_m * 100:+.1f} cm from the cut plane"
        )


def winding_number(ring_xy: np.ndarray, point_xy: np.ndarray) -> int:
    """How often the closed polygon ``ring_xy`` winds around ``point_xy`` (signed)."""
    d = np.asarray(ring_xy, dtype=float) - np.asarray(point_xy, dtype=float)
    a = np.arctan2(d[:, 1], d[:, 0])
    turn = np.diff(np.r_[a, a[0]])
    turn = (turn + np.pi) % (2.0 * np.pi) - np.pi
    return int(np.rint(turn.sum() / (2.0 * np.pi)))


def dressing_state(positions: np.ndarray, neck_ring, axis_xy, cut_z: float) -> DressingState:
    """The shirt's state about the head.

    Args:
        positions: ``(N, 3)`` shirt vertex positions [m].
        neck_ring: Vertex indices of the neck ring, in order around it.
        axis_xy: World x, y of the head's axis [m].
        cut_z: World z of the head top part's lower plane (the cut face) [m].
    """
    p = np.asarray(positions, dtype=float)
    ring = p[np.asarray(neck_ring, dtype=int)]
    return DressingState(
        encloses=winding_number(ring[:, :2], np.asarray(axis_xy, dtype=float)) != 0,
        highest_above_cut_m=float(p[:, 2].max() - cut_z),
        ring_lowest_above_cut_m=float(ring[:, 2].min() - cut_z),
    )
