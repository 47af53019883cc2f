"""Small formatting rules shared by the score-sheet renderers: numbers, units, labels.

Reports show success rates and quality errors in percent, times in seconds and forces in
newtons; ``None`` becomes ``n/a`` (the value does not exist or was not measured). Quality values
in the canonical sheet are fractions, except keys ending in ``_percent`` (the Task 2 fold error),
which are percent already.
"""

from __future__ import annotations

import re
from typing import Any

from clothlab.protocols.tasks import get_protocol

#: Shown where a value of ours does not exist (a phase the start lacks, no successful trial).
NA = "n/a"

#: Quality keys in the order the benchmark lists them; others follow alphabetically.
QUALITY_ORDER = ("rotation", "length", "width", "fold_error_percent")

_UNITS = (("_m2", "m²"), ("_m", "m"), ("_s", "s"), ("_N", "N"), ("_percent", "%"))


def num(value: float | None, digits: int = 2) -> str:
    """``value`` with ``digits`` decimals, or :data:`NA`."""
    return NA if value is None else f"{value:.{digits}f}"


def percent(fraction: float | None, digits: int = 1) -> str:
    """A fraction shown in percent (``0.8`` → ``"80.0"``), or :data:`NA`."""
    return NA if fraction is None else f"{100 * fraction:.{digits}f}"


def phase_mark(mark: int | None) -> str:
    """A phase outcome: ``1``, ``0``, or blank where the phase does not exist."""
    return "" if mark is None else str(mark)


def quality_in_percent(key: str, value: float | None) -> float | None:
    """A quality value in percent (keys ending in ``_percent`` already are)."""
    if value is None:
        return None
    return value if key.endswith("_percent") else 100.0 * value


def quality_label(key: str) -> str:
    """Human name of a quality key: ``rotation`` → ``rotation error``."""
    base = key.removesuffix("_percent").replace("_", " ")
    return base if base.endswith("error") else f"{base} error"


def measurement_label(key: str) -> str:
    """A measurement key with its unit: ``h1`` → ``h1 [m]``, ``area_m2`` → ``area [m²]``."""
    if re.fullmatch(r"h\d", key):
        return f"{key} [m]"
    for suffix, unit in _UNITS:
        if key.endswith(suffix):
            return f"{key.removesuffix(suffix).replace('_', ' ')} [{unit}]"
    return key.replace("_", " ")


def measurement_digits(key: str) -> int:
    """Decimals for a measurement: millimetres for lengths, square centimetres for areas."""
    return 4 if key.endswith("_m2") else 3


def mean_var(stats: dict[str, Any] | None, digits: int = 2) -> str:
    """A summary's ``{"mean", "var", "n"}`` as ``mean ± var`` (variance, not deviation)."""
    if not stats or stats.get("mean") is None:
        return NA
    if stats.get("var") is None:
        return f"{stats['mean']:.{digits}f} (n={stats.get('n', 1)})"
    return f"{stats['mean']:.{digits}f} ± {stats['var']:.{digits}f}"


def segment_name(sheet: dict[str, Any], index: int) -> str:
    """``Fold 2`` where the task scores folds, ``Manipulation`` where it scores one segment."""
    if get_protocol(sheet["task"]).folds > 1 or len(sheet["phases"]) > 1:
        return f"Fold {index + 1}"
    return "Manipulation"


def quality_keys(found: list[str] | set[str]) -> list[str]:
    """Quality keys in :data:`QUALITY_ORDER`, then the others alphabetically."""
    return ordered_keys(QUALITY_ORDER, sorted(found))


def ordered_keys(preferred: tuple[str, ...] | list[str], found: list[str]) -> list[str]:
    """``preferred`` keys that were ``found``, then the other ``found`` keys in first-seen order."""
    seen = dict.fromkeys(found)
    return [k for k in preferred if k in seen] + [k for k in seen if k not in preferred]
