"""Measurements of a cloth state: top view, visible area, table coverage, drop lengths."""

from clothlab.cloth.measure.drops import (
    DROP_STATIONS,
    DropStation,
    drop_length,
    drop_lengths,
    drop_stations,
)
from clothlab.cloth.measure.topview import (
    TopView,
    TopViewCfg,
    render_top_view,
    save_png,
    table_coverage,
    visible_area_m2,
)

__all__ = [
    "DROP_STATIONS",
    "DropStation",
    "TopView",
    "TopViewCfg",
    "drop_length",
    "drop_lengths",
    "drop_stations",
    "render_top_view",
    "save_png",
    "table_coverage",
    "visible_area_m2",
]
