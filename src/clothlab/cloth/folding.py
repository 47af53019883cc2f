"""Analytic folds of a cloth state: fold the part beyond a line over onto the rest.

Each fold rolls every layer around one common axis just above the top layer, each layer at its own
radius, so the folded layers stay parallel, ordered and separated by ``gap_m`` (an isometric map of
each layer: no stretch, no interpenetration). Used to lay out the folded start configuration.
"""

from __future__ import annotations

import numpy as np

from clothlab.validate import require_positive


def fold_over_line(
    positions: np.ndarray,
    point_xy: np.ndarray,
    normal_xy: np.ndarray,
    gap_m: float,
) -> np.ndarray:
    """Fold the vertices on the ``+normal`` side of a line over onto the other side.

    Args:
        positions: ``(N, 3)`` positions of a cloth lying in horizontal layers [m].
        point_xy: A point of the fold line in the horizontal plane [m].
        normal_xy: Horizontal direction pointing into the part that is folded over.
        gap_m: Distance between consecutive layers after the fold [m].

    Returns:
        ``(N, 3)`` folded positions.
    """
    require_positive("fold gap", gap_m, "m")
    n = np.asarray(normal_xy, dtype=float)
    n = n / np.linalg.norm(n)
    p = positions.astype(float).copy()
    d = (p[:, :2] - np.asarray(point_xy, dtype=float)) @ n
    axis_z = p[:, 2].max() + 0.5 * gap_m
    moving = d > 0.0
    rho = axis_z - p[moving, 2]
    s = d[moving]
    phi = np.minimum(s / rho, np.pi)
    along = np.where(s <= np.pi * rho, rho * np.sin(phi), -(s - np.pi * rho))
    height = np.where(s <= np.pi * rho, axis_z - rho * np.cos(phi), axis_z + rho)
    p[moving, :2] += np.outer(along - s, n)
    p[moving, 2] = height
    return p
