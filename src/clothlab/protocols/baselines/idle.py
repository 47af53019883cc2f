"""A strategy that does nothing: every phase is marked and fails.

Useful as the floor of every comparison, to see a task's score sheet and files quickly, and to
time the runner's own overhead (setup, recording, scoring, pictures) without any manipulation.
"""

from __future__ import annotations

from typing import ClassVar

from clothlab.protocols.strategy import Strategy, TrialRun


class StrategyIdle(Strategy):
    """Holds still through every phase of every segment."""

    name = "idle"
    description = "does nothing (every phase fails): the floor, and the runner's overhead"
    team = "panda-pair-wide"
    supports: ClassVar[dict[str, tuple[str, ...]]] = {
        "towel": ("pg2", "pg1", "ft", "cr"),
        "tablecloth": ("pg2", "pg1", "cr", "fd"),
    }
    assumptions = frozenset()
    hold_s = 0.2
    """How long it holds still in each MAN phase [s]."""

    def planned_grasps(self, task: str, start: str) -> dict[str, tuple[float, float]]:
        """No grasps planned."""
        return {}

    def run(self, trial: TrialRun) -> None:
        """Mark the first segment's phases, waiting a little in MAN."""
        for phase in trial.phases(0):
            with trial.phase(phase, 0):
                if phase == "MAN":
                    trial.episode.wait(self.hold_s)
