"""Time-optimal, jerk-limited joint trajectories with ruckig, for the arms and TIAGo's base.

ruckig does not enforce position limits (its ``position_extrema`` was also seen wrong), so every
plan is sampled and refused when a joint leaves its limits. The pip build of ruckig passes
through intermediate waypoints only through its cloud API (an external server); that is opt-in
(:attr:`TrajectoryCfg.intermediate_waypoints`) and falls back to stopping at each waypoint.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np
import ruckig

from clothlab.errors import ClothlabError, ConfigError
from clothlab.robots.spec import JointLimits

_OK = (ruckig.Result.Working, ruckig.Result.Finished)
_INTERMEDIATE = {"available": True}  # False once ruckig refused intermediate waypoints


@dataclass(frozen=True)
class TrajectoryCfg:
    """How joint trajectories use the robot's limits."""

    velocity_scale: float = 1.0
    """Fraction of the velocity limits used, in (0, 1] [-]."""
    acceleration_scale: float = 0.25
    """Fraction of the acceleration limits, in (0, 1] [-]; 0.25 is MoveIt's realistic Panda."""
    jerk_scale: float = 1.0
    """Fraction of the jerk limits used, in (0, 1] [-]."""
    control_dt_s: float = 1e-3
    """Control period the trajectory is sampled at [s]."""
    position_margin_rad: float = 1e-3
    """How far inside the position limits waypoints must lie [rad or m]."""
    intermediate_waypoints: bool = False
    """Pass through waypoints without stopping (Ruckig Pro, or the pip build's cloud API)."""

    def __post_init__(self) -> None:
        for name in ("velocity_scale", "acceleration_scale", "jerk_scale"):
            if not 0.0 < getattr(self, name) <= 1.0:
                raise ConfigError(
                    f"trajectory: {name} must be in (0, 1], got {getattr(self, name)}"
                )
        if not self.control_dt_s > 0.0:
            raise ConfigError(f"trajectory: control_dt_s must be > 0, got {self.control_dt_s}")
        if not self.position_margin_rad >= 0.0:
            raise ConfigError("trajectory: position_margin_rad must be >= 0")


@dataclass(frozen=True)
class _Segment:
    via: np.ndarray  # (m, n) intermediate positions [rad or m]
    goal: np.ndarray  # (n,) where the segment comes to rest [rad or m]
    steps: int = 0  # control periods it lasts [-]


@dataclass(frozen=True)
class _Plan:
    limits: JointLimits
    cfg: TrajectoryCfg
    start_velocity: np.ndarray
    segments: tuple[_Segment, ...]


@dataclass(frozen=True)
class JointTrajectory:
    """A joint trajectory sampled every control period from 0 to its duration inclusive."""

    time_s: np.ndarray
    """Sample times (T,) [s]."""
    position: np.ndarray
    """Joint positions (T, n) [rad or m]."""
    velocity: np.ndarray
    """Joint velocities (T, n) [rad/s or m/s]."""
    acceleration: np.ndarray
    """Joint accelerations (T, n) [rad/s² or m/s²]."""
    jerk: np.ndarray
    """Joint jerks (T, n) [rad/s³ or m/s³] at the sample times (piecewise constant)."""
    duration_s: float
    """Duration [s]."""
    joint_names: tuple[str, ...]
    """Joint names, one per column."""
    plan: _Plan | None = field(default=None, repr=False, compare=False)
    """What the trajectory was planned from, for :func:`synchronize`."""

    @property
    def dt_s(self) -> float:
        """Sample period [s]."""
        return float(self.time_s[1] - self.time_s[0]) if len(self.time_s) > 1 else math.nan

    def sample(self, t_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """State at a time, linearly interpolated between samples; the last state after the end.

        Args:
            t_s: Time since the start [s].

        Returns:
            Position, velocity and acceleration (n,) each.
        """
        last = len(self.time_s) - 1
        x = min(max(t_s, 0.0), self.duration_s) / self.dt_s if last else 0.0
        k = min(int(x), max(last - 1, 0))
        w, m = x - k, min(k + 1, last)
        arrays = (self.position, self.velocity, self.acceleration)
        return tuple((1.0 - w) * a[k] + w * a[m] for a in arrays)  # type: ignore[return-value]

    def concatenate(self, other: JointTrajectory) -> JointTrajectory:
        """This trajectory followed by ``other``, which must start where this one ends.

        Raises:
            ConfigError: The joints, sample periods or the joining states differ.
        """
        if other.joint_names != self.joint_names:
            raise ConfigError("concatenate: the trajectories move different joints")
        if (
            len(self.time_s) > 1
            and len(other.time_s) > 1
            and not math.isclose(self.dt_s, other.dt_s, rel_tol=1e-9)
        ):
            raise ConfigError(f"concatenate: sample periods {self.dt_s} and {other.dt_s} differ")
        for name in ("position", "velocity", "acceleration"):
            if not np.allclose(getattr(self, name)[-1], getattr(other, name)[0], atol=1e-6):
                raise ConfigError(f"concatenate: the {name} where they join differs")
        a, b = self.plan, other.plan
        same = a is not None and b is not None and (a.limits, a.cfg) == (b.limits, b.cfg)
        plan = replace(a, segments=a.segments + b.segments) if same else None  # type: ignore[arg-type]
        return JointTrajectory(
            time_s=np.concatenate([self.time_s, other.time_s[1:] + self.duration_s]),
            **{k: np.concatenate([getattr(self, k), getattr(other, k)[1:]]) for k in _STATE},
            duration_s=self.duration_s + other.duration_s,
            joint_names=self.joint_names,
            plan=plan,
        )


_STATE = ("position", "velocity", "acceleration", "jerk")


def _scaled(limits: JointLimits, cfg: TrajectoryCfg) -> tuple[list[float], ...]:
    return tuple(
        [x * s for x in lim]
        for lim, s in (
            (limits.velocity, cfg.velocity_scale),
            (limits.acceleration, cfg.acceleration_scale),
            (limits.jerk, cfg.jerk_scale),
        )
    )


def _run_segment(
    plan: _Plan, state: tuple[np.ndarray, ...], seg: _Segment, min_steps: int | None
) -> tuple[np.ndarray, int]:
    """Sample one rest-to-rest segment at the control period; rows (steps, 4, n) and steps."""
    n, dt, m = plan.limits.dof, plan.cfg.control_dt_s, len(seg.via)
    otg = ruckig.Ruckig(n, dt, m) if m else ruckig.Ruckig(n, dt)
    inp = ruckig.InputParameter(n)
    inp.current_position, inp.current_velocity, inp.current_acceleration = (
        s.tolist() for s in state
    )
    inp.target_position = seg.goal.tolist()
    if m:
        inp.intermediate_positions = seg.via.tolist()
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = _scaled(plan.limits, plan.cfg)
    inp.duration_discretization = ruckig.DurationDiscretization.Discrete
    if min_steps:
        inp.minimum_duration = (min_steps - 0.5) * dt  # Discrete rounds up to min_steps
    out = ruckig.OutputParameter(n, m) if m else ruckig.OutputParameter(n)
    rows: list[tuple[list[float], ...]] = []
    steps = -1
    while steps < 0 or len(rows) < steps:
        try:
            result = otg.update(inp, out)
        except ruckig.RuckigError as error:  # e.g. intermediate waypoints without the cloud
            raise ClothlabError(f"ruckig could not plan the motion: {error}") from error
        if result not in _OK:
            raise ClothlabError(f"ruckig could not plan the motion: {result}")
        if steps < 0:
            steps = round(out.trajectory.duration / dt)
            if steps == 0:
                break
        rows.append((out.new_position, out.new_velocity, out.new_acceleration, out.new_jerk))
        out.pass_to_input(inp)
    data = np.asarray(rows, dtype=float).reshape(-1, 4, n)
    if steps:  # at t = duration exactly (ruckig's clock sums dt and may end a hair short)
        data[-1, 0], data[-1, 1:3] = seg.goal, 0.0
    return data, steps


def _execute(
    plan: _Plan, q0: np.ndarray, names: tuple[str, ...], steps: Sequence[int] | None = None
) -> JointTrajectory:
    """Sample every segment of a plan (with the given step counts) and check position limits."""
    n = plan.limits.dof
    state = (q0, plan.start_velocity, np.zeros(n))
    chunks, segments = [np.stack([q0, plan.start_velocity, np.zeros(n), np.zeros(n)])[None]], []
    for i, seg in enumerate(plan.segments):
        rows, k = _run_segment(plan, state, seg, None if steps is None else steps[i])
        chunks.append(rows)
        segments.append(replace(seg, steps=k))
        state = (seg.goal, np.zeros(n), np.zeros(n))
    data = np.concatenate(chunks)
    data[0, 3] = data[1, 3] if len(data) > 1 else 0.0  # the jerk that starts the motion
    dt = plan.cfg.control_dt_s
    time_s = np.arange(len(data)) * dt
    _check_positions(plan.limits, data[:, 0], time_s, names)
    return JointTrajectory(
        time_s=time_s,
        **{k: data[:, i].copy() for i, k in enumerate(_STATE)},
        duration_s=(len(data) - 1) * dt,
        joint_names=names,
        plan=replace(plan, segments=tuple(segments)),
    )


def _check_positions(
    limits: JointLimits, q: np.ndarray, t: np.ndarray, names: Sequence[str]
) -> None:
    """Refuse sampled positions (T, n) that leave the limits, naming the joint and the limit."""
    lo, hi = np.asarray(limits.position_min), np.asarray(limits.position_max)
    excess = np.maximum(lo - q, q - hi)
    if excess.max() > 0.0:
        k, j = np.unravel_index(np.argmax(excess), excess.shape)
        side, lim = ("below", lo[j]) if q[k, j] < lo[j] else ("above", hi[j])
        raise ClothlabError(
            f"trajectory leaves the position limits: {names[j]} reaches {q[k, j]:.4f} at "
            f"t = {t[k]:.3f} s, {side} its limit {lim} (ruckig does not enforce position limits)"
        )


def _check_waypoints(
    limits: JointLimits, waypoints: np.ndarray, cfg: TrajectoryCfg, names: Sequence[str]
) -> np.ndarray:
    """Waypoints as a (K, n) array, refused if outside the limits less the margin."""
    wps = np.atleast_2d(np.asarray(waypoints, dtype=float))
    if wps.ndim != 2 or wps.shape[1] != limits.dof or not np.isfinite(wps).all():
        raise ConfigError(f"waypoints must be a finite (K, {limits.dof}) array, got {wps.shape}")
    lo = np.asarray(limits.position_min) + cfg.position_margin_rad
    hi = np.asarray(limits.position_max) - cfg.position_margin_rad
    for k, j in zip(*np.nonzero((wps < lo) | (wps > hi)), strict=True):
        lim = lo[j] if wps[k, j] < lo[j] else hi[j]
        raise ConfigError(
            f"waypoint {k}: {names[j]} = {wps[k, j]} is outside its position limit {lim:.4f} "
            f"(limits less the {cfg.position_margin_rad} margin: [{lo[j]:.4f}, {hi[j]:.4f}])"
        )
    return wps


def plan_trajectory(
    limits: JointLimits,
    waypoints: np.ndarray,
    cfg: TrajectoryCfg | None = None,
    joint_names: Sequence[str] | None = None,
    start_velocity: np.ndarray | None = None,
) -> JointTrajectory:
    """Time-optimal, jerk-limited motion from the first waypoint through all the others.

    The motion stops at each waypoint (or passes through, see
    :attr:`TrajectoryCfg.intermediate_waypoints`) and ends at rest on the last one.

    Args:
        limits: The robot's joint limits.
        waypoints: (K, n) joint positions [rad or m]; the first is the start.
        cfg: Limit scales and control period; defaults to :class:`TrajectoryCfg`.
        joint_names: Names for messages; ``joint0``, ``joint1``, … when omitted.
        start_velocity: (n,) velocity at the start [rad/s or m/s]; at rest when omitted.

    Raises:
        ConfigError: A waypoint outside the position limits, or a malformed input.
        ClothlabError: ruckig failed, or the plan leaves the position limits.
    """
    cfg = cfg or TrajectoryCfg()
    names = tuple(joint_names or (f"joint{j}" for j in range(limits.dof)))
    if len(names) != limits.dof:
        raise ConfigError(f"joint_names has {len(names)} entries, expected {limits.dof}")
    wps = _check_waypoints(limits, waypoints, cfg, names)
    v0 = np.zeros(limits.dof) if start_velocity is None else np.asarray(start_velocity, float)
    if v0.shape != (limits.dof,) or (np.abs(v0) > np.asarray(limits.velocity)).any():
        raise ConfigError(f"start_velocity must be (n,) within the velocity limits, got {v0}")
    goals = wps[1:] if len(wps) > 1 else wps
    empty = np.zeros((0, limits.dof))
    stops = tuple(_Segment(via=empty, goal=g) for g in goals)
    if cfg.intermediate_waypoints and len(goals) > 1 and _INTERMEDIATE["available"]:
        through = _Plan(limits, cfg, v0, (_Segment(via=goals[:-1], goal=goals[-1]),))
        try:
            return _execute(through, wps[0], names)
        except ClothlabError as error:  # the pip build offline: stop at every waypoint
            if not isinstance(error.__cause__, ruckig.RuckigError):
                raise
            _INTERMEDIATE["available"] = False
    return _execute(_Plan(limits, cfg, v0, stops), wps[0], names)


def _stretch(steps: Sequence[int], total: int) -> list[int]:
    """Share ``total`` control periods among segments in proportion to their ``steps``."""
    weights = np.asarray(steps, float) if sum(steps) else np.eye(len(steps))[-1]
    share = weights * total / weights.sum()
    out = np.floor(share).astype(int)
    for i in np.argsort(out - share)[: total - out.sum()]:
        out[i] += 1
    return out.tolist()


def synchronize(trajectories: Sequence[JointTrajectory]) -> list[JointTrajectory]:
    """Replan trajectories so that they start and end together, with the longest duration.

    Each segment is replanned with ruckig's ``minimum_duration`` stretched in proportion, so
    all trajectories share the same sample times.

    Raises:
        ConfigError: A trajectory was not made by :func:`plan_trajectory` (or a concatenation
            of those with equal limits), or the control periods differ.
    """
    if any(t.plan is None for t in trajectories):
        raise ConfigError("synchronize: every trajectory must come from plan_trajectory")
    if len({t.plan.cfg.control_dt_s for t in trajectories}) > 1:  # type: ignore[union-attr]
        raise ConfigError("synchronize: the trajectories have different control periods")
    total = max(len(t.time_s) - 1 for t in trajectories)
    synced = []
    for t in trajectories:
        steps = [s.steps for s in t.plan.segments]  # type: ignore[union-attr]
        if sum(steps) == total:
            synced.append(t)
            continue
        new = _execute(t.plan, t.position[0], t.joint_names, _stretch(steps, total))  # type: ignore[arg-type]
        if len(new.time_s) != total + 1:
            raise ClothlabError(f"synchronize: ruckig gave {new.duration_s} s, not {total} steps")
        synced.append(new)
    return synced
