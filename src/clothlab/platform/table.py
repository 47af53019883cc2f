"""The table of the benchmark: a static box standing on the ground."""

from __future__ import annotations

from dataclasses import dataclass

from clothlab.validate import require_positive, require_range

#: Protocol ranges of the table, Task 1 protocol [m].
TABLE_LENGTH_RANGE_M = (1.20, 1.85)
TABLE_WIDTH_RANGE_M = (0.70, 0.80)
TABLE_HEIGHT_RANGE_M = (0.72, 0.75)


@dataclass(frozen=True)
class TableCfg:
    """A rectangular table, centred at the world origin, long side along world x.

    The defaults are the table of the paper's baselines (1.20 × 0.70 × 0.73 m). The top surface is
    at ``z = height_m``; its edges are at ``x = ±length_m / 2`` and ``y = ±width_m / 2``.
    """

    length_m: float = 1.20
    """Table-top length along world x [m]; the protocol allows 1.20–1.85."""
    width_m: float = 0.70
    """Table-top width along world y [m]; the protocol allows 0.70–0.80."""
    height_m: float = 0.73
    """Height of the top surface above the ground [m]; the protocol allows 0.72–0.75."""
    friction: float = 0.5
    """Coulomb friction coefficient of the table surface [-]."""
    enforce_protocol_ranges: bool = True
    """Refuse sizes outside the protocol ranges (turn off for non-benchmark experiments)."""

    def __post_init__(self) -> None:
        if self.enforce_protocol_ranges:
            require_range("table length", self.length_m, *TABLE_LENGTH_RANGE_M, unit="m")
            require_range("table width", self.width_m, *TABLE_WIDTH_RANGE_M, unit="m")
            require_range("table height", self.height_m, *TABLE_HEIGHT_RANGE_M, unit="m")
        else:
            require_positive("table length", self.length_m, "m")
            require_positive("table width", self.width_m, "m")
            require_positive("table height", self.height_m, "m")
        require_range("table friction", self.friction, 0.0, 2.0)

    @property
    def half_extents_m(self) -> tuple[float, float]:
        """Half length and half width of the top [m]."""
        return 0.5 * self.length_m, 0.5 * self.width_m

    @property
    def top_area_m2(self) -> float:
        """Area of the table top [m²]."""
        return self.length_m * self.width_m
