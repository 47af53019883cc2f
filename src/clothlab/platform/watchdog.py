"""The watchdog: ends a trial with a reason instead of letting it hang or crash."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from clothlab.platform.table import TableCfg
from clothlab.validate import require_positive

#: Reasons the watchdog can give, in the order they are checked.
WATCHDOG_REASONS = ("non-finite", "exploding", "penetration", "time-limit")


@dataclass(frozen=True)
class WatchdogCfg:
    """Limits that end a trial."""

    max_speed_m_s: float = 25.0
    """A particle faster than this means the solve exploded [m/s]."""
    max_penetration_m: float = 0.03
    """How deep a particle may be inside the table or below the floor [m]."""
    time_limit_s: float = 60.0
    """Simulated time after which the trial ends [s]."""
    check_interval_s: float = 0.01
    """How often the checks run [s] (each check reads the state back from the device)."""

    def __post_init__(self) -> None:
        require_positive("watchdog max speed", self.max_speed_m_s, "m/s")
        require_positive("watchdog max penetration", self.max_penetration_m, "m")
        require_positive("watchdog time limit", self.time_limit_s, "s")
        require_positive("watchdog check interval", self.check_interval_s, "s")


def check_state(
    positions: np.ndarray,
    velocities: np.ndarray,
    time_s: float,
    cfg: WatchdogCfg,
    table: TableCfg | None,
) -> str | None:
    """Return the reason to stop, or ``None`` if the state is healthy.

    Args:
        positions: ``(N, 3)`` particle positions [m].
        velocities: ``(N, 3)`` particle velocities [m/s].
        time_s: Simulated time [s].
        cfg: The limits.
        table: The table whose inside counts as penetration, or ``None``.
    """
    if not (np.isfinite(positions).all() and np.isfinite(velocities).all()):
        return "non-finite"
    speed2 = np.einsum("ij,ij->i", velocities, velocities)
    if speed2.size and speed2.max() > cfg.max_speed_m_s**2:
        return "exploding"
    d = cfg.max_penetration_m
    if positions.size and positions[:, 2].min() < -d:
        return "penetration"
    if table is not None and positions.size:
        hl, hw = table.half_extents_m
        inside = (
            (np.abs(positions[:, 0]) < hl - d)
            & (np.abs(positions[:, 1]) < hw - d)
            & (positions[:, 2] < table.height_m - d)
            & (positions[:, 2] > d)
        )
        if inside.any():
            return "penetration"
    if time_s >= cfg.time_limit_s:
        return "time-limit"
    return None
