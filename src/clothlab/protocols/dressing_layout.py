"""Task 3's scene layouts: where the table top lies under the head and the robots.

The dressing team's two Pandas and the head stand at the same world heights in every layout
(the robots' bases at :data:`DRESSING_BASE_Z_M`, the crown 0.25 m above them, where the arms
hold the 0.5 m T-shirt clear above it). What differs is the table top, and so the room under
the head for the shirt's body once it has passed:

- ``pedestals`` (the default since 2026-12-24): the table 13 cm lower, the robots on 13 cm
  pedestals, the head on a podium 13 cm taller. The head's cut plane is then 0.297 m above the
  table, as in Paper C's setup (its crown 0.38 m above the table), and a dressed shirt hangs
  below the head instead of heaping round its stand up to the cut (docs/dressing.md).
- ``table``: everything on one 0.73 m table, the crown 0.25 m above it (clothlab's layout before
  2026-12-24; the score sheets of that time were made in it).
"""

from __future__ import annotations

from dataclasses import dataclass

from clothlab.registry import lookup
from clothlab.validate import require_positive

DRESSING_BASE_Z_M = 0.73
"""World height of the dressing team's robot bases [m] (``panda-pair-dressing``)."""
CROWN_ABOVE_BASES_M = 0.25
"""The head's crown above the robots' bases, in every layout [m]."""
DRESSING_TABLE_SIZE_M = (1.40, 1.20)
"""Length and width of Task 3's table top, in every layout [m]."""


@dataclass(frozen=True)
class DressingLayoutCfg:
    """One Task 3 layout."""

    name: str
    """Registry name."""
    table_height_m: float
    """Height of the table top [m]; below :data:`DRESSING_BASE_Z_M`, the robots stand on
    pedestals that make up the difference."""
    description: str
    """One line for ``--help`` and the docs."""

    def __post_init__(self) -> None:
        require_positive("table height", self.table_height_m, "m")

    @property
    def crown_height_m(self) -> float:
        """The head's crown above the table top [m]."""
        return round(DRESSING_BASE_Z_M + CROWN_ABOVE_BASES_M - self.table_height_m, 6)

    @property
    def pedestal_height_m(self) -> float:
        """Height of the pedestals under the robots' bases [m] (0: on the table)."""
        return round(max(0.0, DRESSING_BASE_Z_M - self.table_height_m), 6)

    def table(self):
        """The scene's table (a :class:`~clothlab.platform.table.TableCfg`)."""
        from clothlab.platform.table import TableCfg

        length, width = DRESSING_TABLE_SIZE_M
        return TableCfg(length, width, self.table_height_m, enforce_protocol_ranges=False)


DRESSING_LAYOUTS: dict[str, DressingLayoutCfg] = {
    layout.name: layout
    for layout in (
        DressingLayoutCfg(
            "pedestals",
            0.60,
            "table top 0.60 m, robots on 0.13 m pedestals, crown 0.38 m above the table "
            "(Paper C's room under the head)",
        ),
        DressingLayoutCfg(
            "table", 0.73, "robots and head on one 0.73 m table, crown 0.25 m above it"
        ),
    )
}
"""Task 3 layouts by name; :data:`DEFAULT_LAYOUT` is the default."""

DEFAULT_LAYOUT = "pedestals"


def as_written(record: dict) -> tuple[str, float]:
    """The layout and neckband [N/m, 0: none] of a run's config or a recording's metadata.

    One written before 2026-12-24 has no ``layout``: it was made on ``table``, and its
    ``collar_stretch_n_m`` of None meant no band.
    """
    return record.get("layout") or "table", float(record.get("collar_stretch_n_m") or 0.0)


def get_dressing_layout(name: str) -> DressingLayoutCfg:
    """A registered layout by name (a clear error for an unknown one)."""
    return lookup(DRESSING_LAYOUTS, name, "dressing layout")
