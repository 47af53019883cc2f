"""Jerk-limited trajectories of a differential-drive base: turn, drive straight, turn."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from clothlab.errors import ClothlabError, ConfigError
from clothlab.robots.spec import JointLimits
from clothlab.robots.trajectory import TrajectoryCfg, _Plan, _run_segment, _Segment


def _wrap(angle: float) -> float:
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def _profile_1d(distance: float, v: float, a: float, j: float, dt: float) -> np.ndarray:
    """Positions of a rest-to-rest jerk-limited 1-DoF motion, one per control period (no 0)."""
    limits = JointLimits((-math.inf,), (math.inf,), (v,), (a,), (j,), (1.0,))
    plan = _Plan(limits, TrajectoryCfg(1.0, 1.0, 1.0, dt), np.zeros(1), ())
    rows, _ = _run_segment(
        plan, (np.zeros(1),) * 3, _Segment(np.zeros((0, 1)), np.array([distance])), None
    )
    return rows[:, 0, 0]


def base_lateral_speed(states: np.ndarray, dt_s: float) -> np.ndarray:
    """Sideways speed of a planar base between samples (T - 1,) [m/s]; zero if nonholonomic."""
    d = np.diff(states[:, :2], axis=0) / dt_s
    yaw = states[:-1, 2]
    return -np.sin(yaw) * d[:, 0] + np.cos(yaw) * d[:, 1]


def plan_base_trajectory(
    start_xy_yaw: Sequence[float],
    goal_xy_yaw: Sequence[float],
    v_max_m_s: float = 0.5,
    w_max_rad_s: float = 1.0,
    a_max_m_s2: float = 0.5,
    alpha_max_rad_s2: float = 1.0,
    j_max_m_s3: float = 2.0,
    yaw_jerk_max_rad_s3: float = 4.0,
    dt_s: float = 1e-3,
) -> np.ndarray:
    """Differential-drive motion: turn towards the goal, drive straight, turn to the goal yaw.

    Each part is a jerk-limited rest-to-rest ruckig motion; the defaults are assumptions for
    TIAGo's base (PAL publishes 1 m/s top speed only).

    Args:
        start_xy_yaw: Start pose (x [m], y [m], yaw [rad]).
        goal_xy_yaw: Goal pose (x [m], y [m], yaw [rad]).
        v_max_m_s: Largest forward speed [m/s].
        w_max_rad_s: Largest turning rate [rad/s].
        a_max_m_s2: Largest forward acceleration [m/s²].
        alpha_max_rad_s2: Largest angular acceleration [rad/s²].
        j_max_m_s3: Largest forward jerk [m/s³].
        yaw_jerk_max_rad_s3: Largest angular jerk [rad/s³].
        dt_s: Sample period [s].

    Returns:
        (T, 3) poses (x, y, yaw) every ``dt_s`` from the start to the goal; yaw is continuous
        (it equals the goal yaw modulo 2π at the end).

    Raises:
        ConfigError: A malformed pose or a limit that is not positive.
        ClothlabError: The sampled motion is not nonholonomic (a bug).
    """
    start, goal = (np.asarray(p, dtype=float) for p in (start_xy_yaw, goal_xy_yaw))
    if start.shape != (3,) or goal.shape != (3,) or not np.isfinite([*start, *goal]).all():
        raise ConfigError("base poses must be finite (x, y, yaw) triples")
    lims = (v_max_m_s, w_max_rad_s, a_max_m_s2, alpha_max_rad_s2, j_max_m_s3, yaw_jerk_max_rad_s3)
    if min(*lims, dt_s) <= 0.0:
        raise ConfigError(f"base limits and dt_s must be > 0, got {lims}, {dt_s}")

    def turn(yaw0: float, dyaw: float) -> np.ndarray:
        return yaw0 + _profile_1d(dyaw, w_max_rad_s, alpha_max_rad_s2, yaw_jerk_max_rad_s3, dt_s)

    parts, (x, y, yaw) = [start[None]], start
    dx, dy = goal[:2] - start[:2]
    distance = math.hypot(dx, dy)
    if distance > 1e-9:
        heading = yaw + _wrap(math.atan2(dy, dx) - yaw)
        yaws = turn(yaw, heading - yaw)
        parts.append(np.column_stack([np.full_like(yaws, x), np.full_like(yaws, y), yaws]))
        s = _profile_1d(distance, v_max_m_s, a_max_m_s2, j_max_m_s3, dt_s)
        c, sn = math.cos(heading), math.sin(heading)
        parts.append(np.column_stack([x + s * c, y + s * sn, np.full_like(s, heading)]))
        x, y, yaw = goal[0], goal[1], heading
    yaws = turn(yaw, _wrap(goal[2] - yaw))
    parts.append(np.column_stack([np.full_like(yaws, x), np.full_like(yaws, y), yaws]))
    states = np.concatenate(parts)
    lateral = np.abs(base_lateral_speed(states, dt_s))
    if lateral.size and lateral.max() > 1e-9:
        raise ClothlabError(f"base trajectory moves sideways at {lateral.max():.3g} m/s")
    return states
