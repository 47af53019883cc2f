"""Quality functions of the benchmark (SPEC §4): tablecloth errors (Task 1), fold error (Task 2).

All errors are returned as fractions (0.0731 means 7.31 %) except :func:`fold_error_percent`,
which follows the benchmark and returns percent.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from clothlab.errors import ConfigError
from clothlab.validate import require_positive

#: Names of the six drop lengths, in order.
DROP_NAMES = ("h1", "h2", "h3", "h4", "h5", "h6")


@dataclass(frozen=True)
class TableclothErrors:
    """The three Task 1 errors."""

    rotation: float
    """Rotation error E_alpha, as a fraction of a 45° rotation [-]."""
    length: float
    """Length error E_l, as a fraction of the total length overhang c_l − t_l [-]."""
    width: float
    """Width error E_w, as a fraction of the total width overhang c_w − t_w [-]."""

    def as_percent(self) -> dict[str, float]:
        """The three errors in percent, keyed "rotation", "length", "width"."""
        return {"rotation": 100 * self.rotation, "length": 100 * self.length,
                "width": 100 * self.width}  # fmt: skip


def _drops(h: Mapping[str, float | None] | Sequence[float | None]) -> tuple[float, ...]:
    """The six drops h1 … h6 [m] from a mapping or a sequence, checked."""
    if isinstance(h, Mapping):
        missing = [k for k in DROP_NAMES if h.get(k) is None]
        if missing:
            raise ConfigError(f"drop lengths missing (the cloth does not hang there): {missing}")
        values = tuple(float(h[k]) for k in DROP_NAMES)
    else:
        if len(h) != 6 or any(v is None for v in h):
            raise ConfigError(f"need six drop lengths h1 … h6, got {list(h)!r}")
        values = tuple(float(v) for v in h)
    for name, v in zip(DROP_NAMES, values, strict=True):
        if not math.isfinite(v) or v < 0:
            raise ConfigError(f"drop length {name} must be a finite number >= 0 m, got {v!r}")
    return values


def _check_sizes(t_l: float, t_w: float, c_l: float, c_w: float) -> None:
    for name, value in (("table length", t_l), ("table width", t_w),
                        ("cloth length", c_l), ("cloth width", c_w)):  # fmt: skip
        require_positive(name, value, "m")
    if c_l <= t_l or c_w <= t_w:
        raise ConfigError(
            f"the tablecloth ({c_l} × {c_w} m) must be longer and wider than the table "
            f"({t_l} × {t_w} m)"
        )


def tablecloth_errors(
    h: Mapping[str, float | None] | Sequence[float | None],
    table_length_m: float,
    table_width_m: float,
    cloth_length_m: float,
    cloth_width_m: float,
    rotation_baseline_m: float | None = None,
) -> TableclothErrors:
    """Task 1 errors by the paper's formulas.

    ``E_alpha = arctan(|h3 − h1| / t_l) / (π/4)``, ``E_l = |h6 − h4| / (c_l − t_l)``,
    ``E_w = |h2 − h5| / (c_w − t_w)``.

    Args:
        h: Drop lengths h1 … h6 [m], as a mapping "h1" … "h6" or a sequence of six.
        table_length_m: Table length t_l [m].
        table_width_m: Table width t_w [m].
        cloth_length_m: Tablecloth length c_l [m].
        cloth_width_m: Tablecloth width c_w [m].
        rotation_baseline_m: Distance between the h1 and h3 stations [m]; ``None`` takes t_l,
            the paper's formula exactly (stations at the corners).

    Raises:
        ConfigError: A drop is missing, ``None`` or negative, or the cloth is not larger than
            the table in both directions.
    """
    h1, h2, h3, h4, h5, h6 = _drops(h)
    _check_sizes(table_length_m, table_width_m, cloth_length_m, cloth_width_m)
    base = table_length_m if rotation_baseline_m is None else rotation_baseline_m
    if not 0.0 < base <= table_length_m:
        raise ConfigError(f"rotation baseline must lie in (0, table length], got {base}")
    return TableclothErrors(
        rotation=math.atan(abs(h3 - h1) / base) / (math.pi / 4),
        length=abs(h6 - h4) / (cloth_length_m - table_length_m),
        width=abs(h2 - h5) / (cloth_width_m - table_width_m),
    )


def tablecloth_errors_sheet_formula(
    h: Mapping[str, float | None] | Sequence[float | None],
    table_length_m: float,
    table_width_m: float,
    cloth_length_m: float,
    cloth_width_m: float,
    units_per_metre: float = 100.0,
) -> TableclothErrors:
    """Task 1 errors as the official ``.xlsx`` template computes them.

    The template's rotation cell is ``(ATAN(h1 − h3) / t_l) / (π/4)``: the division by t_l sits
    outside the arctangent, which is taken of the raw difference in the sheet's units
    (centimetres), and there is no absolute value. That is not the paper's
    ``arctan(|h3 − h1| / t_l) / (π/4)``: the sheet's value depends on the unit, saturates for
    differences of a few centimetres and is negative when h3 > h1. For the real baseline row
    (table 120 × 70 cm, cloth 240 × 145 cm, h = 42, 38.5, 35, 63, 37, 55 cm) the sheet gives
    1.52 % and the paper's formula 7.42 %. Length and width follow the paper (the sheet agrees).
    Use this only to reproduce filled sheets; report with :func:`tablecloth_errors`.

    Args:
        h: Drop lengths h1 … h6 [m].
        table_length_m: Table length t_l [m].
        table_width_m: Table width t_w [m].
        cloth_length_m: Tablecloth length c_l [m].
        cloth_width_m: Tablecloth width c_w [m].
        units_per_metre: Length unit of the sheet, per metre (100 for centimetres).
    """
    require_positive("units_per_metre", units_per_metre)
    paper = tablecloth_errors(h, table_length_m, table_width_m, cloth_length_m, cloth_width_m)
    h1, _, h3, *_ = _drops(h)
    diff = (h1 - h3) * units_per_metre
    rotation = (math.atan(diff) / (table_length_m * units_per_metre)) / (math.pi / 4)
    return TableclothErrors(rotation=rotation, length=paper.length, width=paper.width)


def fold_error_percent(area_before_m2: float, area_after_m2: float) -> float:
    """Task 2 fold error ``E_f = (100 / 0.5) · |A_f / A_i − 0.5|`` [%].

    Args:
        area_before_m2: Top-view area A_i before the fold [m²].
        area_after_m2: Top-view area A_f after the fold [m²].

    Returns:
        The error in percent: 0 for a perfect half fold, 4 for a fold from 0.5 to 0.26 m².
    """
    require_positive("area before the fold", area_before_m2, "m²")
    require_positive("area after the fold", area_after_m2, "m²")
    return (100.0 / 0.5) * abs(area_after_m2 / area_before_m2 - 0.5)
