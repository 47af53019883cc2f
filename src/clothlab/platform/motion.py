"""Smooth point-to-point motion profiles for kinematic anchors."""

from __future__ import annotations

import numpy as np


def min_jerk(tau: float) -> float:
    """Minimum-jerk progress ``s(τ) = 10τ³ − 15τ⁴ + 6τ⁵`` for ``τ`` in [0, 1] (clipped)."""
    t = min(max(tau, 0.0), 1.0)
    return t * t * t * (10.0 + t * (-15.0 + 6.0 * t))


def move_duration(start: np.ndarray, goal: np.ndarray, mean_speed: float, min_s: float) -> float:
    """Duration [s] so that the farthest of the points moves at ``mean_speed`` [m/s] on average."""
    dist = float(np.linalg.norm(np.asarray(goal) - np.asarray(start), axis=-1).max(initial=0.0))
    return max(min_s, dist / mean_speed)


def interpolate(start: np.ndarray, goal: np.ndarray, t: float, duration: float) -> np.ndarray:
    """Positions at time ``t`` [s] of a minimum-jerk move from ``start`` to ``goal``."""
    s = min_jerk(t / duration) if duration > 0 else 1.0
    return np.asarray(start) + s * (np.asarray(goal) - np.asarray(start))
