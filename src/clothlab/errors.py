"""The one root exception of clothlab and its few specialisations.

Every error a user can cause is raised as a :class:`ClothlabError` with a message that says what
was wrong and what would be accepted, so that the CLI can print it without a traceback.
"""

from __future__ import annotations

from collections.abc import Iterable


class ClothlabError(Exception):
    """Root of every error clothlab raises on purpose."""


class ConfigError(ClothlabError, ValueError):
    """A configuration value is invalid (out of range, inconsistent, wrong type)."""


class UnknownNameError(ConfigError, KeyError):
    """A name was looked up in a registry that does not hold it.

    Args:
        kind: What was looked up, in words ("cloth object", "start configuration").
        name: The name that was asked for.
        choices: The names that would have been accepted.
    """

    def __init__(self, kind: str, name: str, choices: Iterable[str]):
        self.kind = kind
        self.name = name
        self.choices = sorted(choices)
        super().__init__(f"unknown {kind} {name!r}; choose one of: {', '.join(self.choices)}")

    def __str__(self) -> str:  # KeyError would otherwise quote the message
        return str(self.args[0])

    def __reduce__(self):  # pickled with its own arguments: it crosses to and from workers
        return type(self), (self.kind, self.name, self.choices)


class SimulationError(ClothlabError, RuntimeError):
    """The simulation reached a state it cannot continue from (see the watchdog)."""


class UnreachableError(ClothlabError):
    """A planned pose is out of a robot's reach (the IK report is in the message)."""


class RecordingError(ClothlabError, OSError):
    """A recording file is missing, unreadable or of an unknown format version."""


class AssumptionError(ClothlabError):
    """A strategy asked for knowledge its declared assumptions do not allow."""
