"""Online jerk-limited tracking of moving joint targets at the control rate (ruckig)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import numpy as np
import ruckig

from clothlab.errors import ClothlabError
from clothlab.robots.spec import JointLimits
from clothlab.robots.trajectory import (
    _OK,
    TrajectoryCfg,
    _check_positions,
    _check_waypoints,
    _scaled,
)


def _brake_speed(d: np.ndarray, a: np.ndarray, j: np.ndarray) -> np.ndarray:
    """Largest speed [rad/s or m/s] that a jerk-limited stop turns into a distance within ``d``.

    Inverse of d = v·√(v/j) (for v ≤ a²/j) and d = v/2·(v/a + a/j), starting at zero acceleration.
    """
    d = np.maximum(d, 0.0)
    v1 = np.cbrt(d * d * j)
    v2 = 0.5 * (-(a * a / j) + np.sqrt((a * a / j) ** 2 + 8.0 * a * d))
    return np.where(v1 <= a * a / j, v1, v2)


class OnlineTracker:
    """Jerk-limited servoing to a moving target, one ruckig ``update`` per control period.

    Targets are clamped inside the position limits less the margin, and their velocity is capped
    so that a target moving towards a limit can still brake before it. ruckig itself does not
    enforce position limits: a tracker that cannot brake in time leaves them and is refused.

    Args:
        limits: The robot's joint limits.
        start_q: (n,) start position, at rest [rad or m].
        cfg: Limit scales, control period and margin; defaults to :class:`TrajectoryCfg`.
        joint_names: Names for messages.
    """

    def __init__(
        self,
        limits: JointLimits,
        start_q: np.ndarray,
        cfg: TrajectoryCfg | None = None,
        joint_names: Sequence[str] | None = None,
    ) -> None:
        self.cfg = cfg = cfg or TrajectoryCfg()
        self.limits = limits
        self.joint_names = tuple(joint_names or (f"joint{j}" for j in range(limits.dof)))
        no_margin = replace(cfg, position_margin_rad=0.0)
        q0 = _check_waypoints(limits, start_q, no_margin, self.joint_names)[0]
        n, scaled = limits.dof, _scaled(limits, cfg)
        self._otg = ruckig.Ruckig(n, cfg.control_dt_s)
        self._inp, self._out = ruckig.InputParameter(n), ruckig.OutputParameter(n)
        self._inp.current_position = q0.tolist()
        self._inp.minimum_duration = cfg.control_dt_s  # meet a near target at the next tick
        self._inp.max_velocity, self._inp.max_acceleration, self._inp.max_jerk = scaled
        self._vmax, self._amax, self._jmax = (np.asarray(x) for x in scaled)
        self._lo, self._hi = np.asarray(limits.position_min), np.asarray(limits.position_max)
        self._lo_m, self._hi_m = (
            self._lo + cfg.position_margin_rad,
            self._hi - cfg.position_margin_rad,
        )
        v, a, j = self._vmax, self._amax, self._jmax  # beyond this room no cap is needed:
        self._far = np.where(v <= a * a / j, v * np.sqrt(v / j), 0.5 * v * (v / a + a / j))
        self.state = (q0, np.zeros(n), np.zeros(n))
        """Current position, velocity and acceleration."""

    def _shape(
        self, target_q: np.ndarray, target_qd: np.ndarray | None, target_qdd: np.ndarray | None
    ) -> tuple[list[float], ...]:
        """Clamp the target inside the limits and cap its velocity to what can still brake."""
        q = np.minimum(np.maximum(np.asarray(target_q, float), self._lo_m), self._hi_m)
        if target_qd is None:
            zero = [0.0] * len(q)
            return q.tolist(), zero, zero
        qd = np.asarray(target_qd, float)
        room = np.where(qd > 0.0, self._hi_m - q, q - self._lo_m)
        cap = self._vmax
        if (room < self._far).any():
            cap = np.minimum(cap, _brake_speed(room, self._amax, self._jmax))
        qdd = np.zeros_like(q) if target_qdd is None else np.asarray(target_qdd, float)
        qdd = np.where(np.abs(qd) > cap, 0.0, np.minimum(np.maximum(qdd, -self._amax), self._amax))
        return q.tolist(), np.minimum(np.maximum(qd, -cap), cap).tolist(), qdd.tolist()

    def step(
        self,
        target_q: np.ndarray,
        target_qd: np.ndarray | None = None,
        target_qdd: np.ndarray | None = None,
    ) -> tuple[np.ndarray, ...]:
        """Advance one control period towards a target.

        Args:
            target_q: (n,) target position [rad or m] for the next control tick; a target that
                cannot be reached within one tick is reached time-optimally.
            target_qd: (n,) target velocity [rad/s or m/s]; zero when omitted.
            target_qdd: (n,) target acceleration [rad/s² or m/s²]; zero when omitted. Giving the
                target's velocity and acceleration removes the lag of tracking its position only.

        Returns:
            The new position, velocity and acceleration (n,) each.

        Raises:
            ClothlabError: ruckig failed, or the motion left the position limits.
        """
        inp, out = self._inp, self._out
        inp.target_position, inp.target_velocity, inp.target_acceleration = self._shape(
            target_q, target_qd, target_qdd
        )
        result = self._otg.update(inp, out)
        if result not in _OK:
            raise ClothlabError(f"online tracker: ruckig failed with {result}")
        out.pass_to_input(inp)
        q = np.array(out.new_position)
        if (q < self._lo).any() or (q > self._hi).any():
            _check_positions(self.limits, q[None], np.zeros(1), self.joint_names)
        self.state = (q, np.array(out.new_velocity), np.array(out.new_acceleration))
        return self.state
