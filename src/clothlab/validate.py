"""Small validators used by the ``__post_init__`` of the frozen config dataclasses."""

from __future__ import annotations

import math

from clothlab.errors import ConfigError


def require_finite(name: str, value: float) -> None:
    """Refuse NaN and infinities."""
    if not math.isfinite(value):
        raise ConfigError(f"{name} must be a finite number, got {value!r}")


def require_positive(name: str, value: float, unit: str = "") -> None:
    """Refuse values that are not strictly positive."""
    require_finite(name, value)
    if value <= 0:
        raise ConfigError(f"{name} must be > 0{' ' + unit if unit else ''}, got {value!r}")


def require_non_negative(name: str, value: float, unit: str = "") -> None:
    """Refuse negative values."""
    require_finite(name, value)
    if value < 0:
        raise ConfigError(f"{name} must be >= 0{' ' + unit if unit else ''}, got {value!r}")


def require_range(name: str, value: float, lo: float, hi: float, unit: str = "") -> None:
    """Refuse values outside the closed interval ``[lo, hi]``."""
    require_finite(name, value)
    if not lo <= value <= hi:
        u = f" {unit}" if unit else ""
        raise ConfigError(f"{name} must lie in [{lo:g}, {hi:g}]{u}, got {value!r}{u}")
