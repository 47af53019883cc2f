"""When an episode solves the held cloth's balance of forces: a fixed rate, backing off on failure.

A force solve that does not converge gives no force reading (only converged readings count as
forces; they decide slips too, but for a loose pinch dragged along the cloth), yet it costs the
most: it runs to its iteration limit. So after a failed solve the next one waits twice as long,
up to a cap, and a converged solve restores the full rate.

The cap is 1 s for every cloth. Measured with ``benchmarks/trial_phases.py``
(docs/performance.md):

- the coarse [sh] pg2 dressing trial: once the shirt lay on the head, every solve failed after
  the garment's 128 Newton iterations (about 10 s of wall time each); at a 0.2 s cap that was
  five a simulated second, for no reading. The 1 s cap cut the failed solves' time by 40 %.
- the coarse towel pg2 trial: while the towel was dragged over the table in the fold (2–12 s),
  every solve failed (0 of 46), 0.5 s each. The 1 s cap took the trial from 176 to 145 s of wall
  time with the same outcome (fold area, converged solves, mean wrist force to 0.01 N).
"""

from __future__ import annotations

from dataclasses import dataclass

from clothlab.validate import require_positive

#: Longest wait after failed solves [s] (see the module docstring).
BACKOFF_MAX_S = 1.0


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
