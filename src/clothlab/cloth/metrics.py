"""The measurements of a cloth state that a settle (or a trial) reports, as one JSON-ready dict."""

from __future__ import annotations

from dataclasses import asdict
from typing import Any

import numpy as np

from clothlab.cloth.measure import drop_lengths, render_top_view
from clothlab.cloth.measure.topview import TopView, TopViewCfg
from clothlab.cloth.mesh import ClothMesh
from clothlab.cloth.objects import ClothObjectCfg
from clothlab.platform.table import TableCfg
from clothlab.protocols.quality import tablecloth_errors, tablecloth_errors_sheet_formula

#: h1 and h3 are measured this far in from the front corners [m]: a draped corner hangs diagonally,
#: so the skirt's drop is read a hand-width inside it (see docs/metrics.md).
DROP_CORNER_INSET_M = 0.10


def state_metrics(
    positions: np.ndarray,
    mesh: ClothMesh,
    table: TableCfg,
    cloth: ClothObjectCfg,
    view: TopView | None = None,
    corner_inset_m: float = DROP_CORNER_INSET_M,
) -> dict[str, Any]:
    """Measure a cloth state.

    Returns a dict with ``area_top_m2`` (visible cloth area seen from above), ``area_rest_m2``,
    ``table_coverage`` (fraction of the table top covered), ``corners_m`` (corner name → xyz),
    ``lowest_z_m``, ``highest_z_m`` and, when the cloth hangs over at least one table edge,
    ``drop_lengths_m`` (h1…h6, ``None`` where it does not hang over); when all six drops exist
    and the cloth is larger than the table, ``tablecloth_errors`` with the paper's formulas and
    the official sheet's (see ``docs/metrics.md``). The paper's rotation term uses the distance
    between the h1 and h3 stations (``t_l − 2 × corner_inset_m``) for ``t_l``, so that it is the
    tangent of the cloth's rotation.
    """
    view = view or render_top_view(positions, mesh.faces, table, TopViewCfg())
    out: dict[str, Any] = {
        "area_top_m2": view.visible_area_m2,
        "area_rest_m2": mesh.rest_area_m2,
        "table_coverage": view.table_coverage,
        "corners_m": {name: positions[i].tolist() for name, i in mesh.corners.items()},
        "lowest_z_m": float(positions[:, 2].min()),
        "highest_z_m": float(positions[:, 2].max()),
    }
    # The cloth must cross a table edge within one mesh cell of it to count as hanging over.
    cell = float(np.linalg.norm(np.diff(mesh.rest_uv[mesh.edges()], axis=1), axis=-1).max())
    drops = drop_lengths(
        positions,
        mesh.faces,
        table,
        edge_tolerance_m=max(0.03, cell),
        corner_inset_m=corner_inset_m,
    )
    if any(h is not None for h in drops.values()):
        out["drop_lengths_m"] = drops
    larger = cloth.length_m > table.length_m and cloth.width_m > table.width_m
    if larger and all(h is not None for h in drops.values()):
        sizes = (table.length_m, table.width_m, cloth.length_m, cloth.width_m)
        baseline = table.length_m - 2.0 * corner_inset_m
        out["tablecloth_errors"] = {
            "paper": asdict(tablecloth_errors(drops, *sizes, rotation_baseline_m=baseline)),
            "official_sheet_formula": asdict(tablecloth_errors_sheet_formula(drops, *sizes)),
        }
    return out
