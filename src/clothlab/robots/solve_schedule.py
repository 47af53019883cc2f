"""When an episode solves the held cloth's balance of forces: a fixed rate, backing off on failure.

A force solve that does not converge gives no reading (only converged readings count as forces
or decide slips), yet it costs the most: it runs to its iteration limit. So after a failed solve
the next one waits twice as long, up to a cap, and a converged solve restores the full rate.

The cap depends on the cloth. Measured on the coarse [sh] pg2 dressing trial
(``benchmarks/trial_phases.py --task dressing``, docs/performance.md): once the shirt lay on the
head (from 9.5 s of simulated time to the end, 22 s), every solve failed after the garment's
128 Newton iterations, about 10 s of wall time each; at the 0.2 s cap that was five a simulated
second, 640 s of the trial's 1656 s, for no reading. A garment waits up to 1 s; a sheet
(towel, tablecloth, strip), whose failed solves are short-lived (cloth dragged over the table)
and cheaper, keeps 0.2 s.
"""

from __future__ import annotations

from dataclasses import dataclass

from clothlab.validate import require_positive

#: Longest wait after failed solves [s], for sheets and for garments (see the module docstring).
BACKOFF_MAX_SHEET_S = 0.2
BACKOFF_MAX_GARMENT_S = 1.0


def backoff_max_for(world) -> float:
    """The back-off cap for the world's cloth [s]: longer for a garment (module docstring)."""
    return BACKOFF_MAX_GARMENT_S if hasattr(world.mesh, "points") else BACKOFF_MAX_SHEET_S


@dataclass
class SolveSchedule:
    """Which frames solve the balance of forces.

    Args:
        every: Frames between solves at the full rate [-].
        backoff_max: Most frames between solves after failures [-] (at least ``every``).
    """

    every: int
    backoff_max: int

    def __post_init__(self) -> None:
        require_positive("solve interval", self.every, "frames")
        self.backoff_max = max(self.every, int(self.backoff_max))
        self.interval = self.every
        self.next_frame = 0

    @classmethod
    def from_rates(
        cls, frame_dt_s: float, solve_rate_hz: float, backoff_max_s: float
    ) -> SolveSchedule:
        """A schedule from a solve rate [Hz] and a back-off cap [s] on frames of ``frame_dt_s``."""
        require_positive("solve rate", solve_rate_hz, "Hz")
        require_positive("back-off cap", backoff_max_s, "s")
        every = max(1, round(1.0 / (solve_rate_hz * frame_dt_s)))
        return cls(every, round(backoff_max_s / frame_dt_s))

    def due(self, frame: int) -> bool:
        """Is a solve due at ``frame``?"""
        return frame >= self.next_frame

    def solved(self, frame: int, converged: bool) -> None:
        """Record a solve at ``frame``: double the interval if it failed, else the full rate."""
        self.interval = min(2 * self.interval, self.backoff_max) if not converged else self.every
        self.next_frame = frame + self.interval
