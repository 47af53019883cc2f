"""Fill the benchmark's official scoring-sheet template (``score_sheet.xlsx``).

:func:`fill_template` opens the task's template (``ProtocolSpec.template``) and enters the
trials of one or more score sheets — one per start configuration of the same task (Task 3: one
per start configuration and head size, each head in its half of the block) — into the input
cells of their blocks (:mod:`.layout`): the object code, the per-trial 1/0 phase cells (blank
where the start has no such phase), drops in cm or areas in cm², the time, the force
min/avg/max where the template has those columns, the success rates where the template has
plain cells for them instead of formulas (Task 3), the YES/NO cell of every assumption that
applies to the start, the new assumptions, the table and cloth dimensions where the template has
such cells and the planned grasping points (per trial where it has a column for them). Formula
cells are never written: the template's own formulas (with their known defects, see
``docs/score-sheets.md``) are recomputed by the spreadsheet program when the file is opened.
The score sheet's JSON and HTML summaries are authoritative, not the workbook's summary cells.
"""

from __future__ import annotations

import os
from importlib import resources
from pathlib import Path
from typing import Any

from clothlab.errors import ConfigError
from clothlab.platform.atomic import atomic_write
from clothlab.protocols.sheets.layout import TemplateLayout, get_layout, shift_column
from clothlab.protocols.sheets.xlsx_media import share_media
from clothlab.protocols.tasks import ProtocolSpec, get_protocol


def template_path(spec: ProtocolSpec) -> Any:
    """The packaged template of a task (a :mod:`importlib.resources` traversable)."""
    return resources.files("clothlab.protocols").joinpath("templates", spec.template)


def _check_sheets(sheets: list[dict[str, Any]], layout: TemplateLayout) -> None:
    tasks = sorted({s["task"] for s in sheets})
    if len(tasks) != 1:
        raise ConfigError(f"one workbook holds one task; these sheets are of {', '.join(tasks)}")
    for s in sheets:
        if s.get("object_code", "") not in layout.codes:
            raise ConfigError(
                f"the template has no object {s.get('object_code')!r}; "
                f"it has {', '.join(layout.codes)}"
            )
    blocks = [(s["start"], layout.column_offset(s.get("object_code", ""))) for s in sheets]
    if len(set(blocks)) != len(blocks):
        got = ", ".join(f"[{s['start']}] {s.get('object_code', '')}".strip() for s in sheets)
        per = " and object code" if layout.column_offsets else ""
        raise ConfigError(f"one sheet per start configuration{per} in a workbook, got {got}")
    for s in sheets:
        if s["start"] not in layout.first_row:
            raise ConfigError(
                f"the template has no block for start {s['start']!r}; "
                f"it has {', '.join(layout.first_row)}"
            )
        if len(s["trials"]) > layout.rows:
            raise ConfigError(
                f"the official template holds {layout.rows} trials per start configuration; "
                f"[{s['start']}] has {len(s['trials'])} (run {layout.rows} trials, or skip the "
                ".xlsx: write_all(..., xlsx=False))"
            )
        if any(len(t["segments"]) > len(layout.folds) for t in s["trials"]):
            raise ConfigError(f"the template scores at most {len(layout.folds)} segments")


def _put_once(values: dict[str, Any], cell: str, value: Any, what: str) -> None:
    if cell in values and values[cell] != value:
        raise ConfigError(f"the sheets disagree on the {what} ({values[cell]} vs {value})")
    values[cell] = value


def _grasps_line(sheet: dict[str, Any]) -> str:
    points = sheet["planned_grasps"].items()
    return f"[{sheet['start']}] " + "; ".join(
        f"{k} (a, b) = ({u:.3f}, {v:.3f})" for k, (u, v) in points
    )


def _trial_grasps(points: dict[str, Any]) -> str:
    """One trial's planned grasping points, as text.

    They are fractions of the cloth's length and width from its ``-u-v`` corner
    (:meth:`clothlab.protocols.strategy.Strategy.planned_grasps`), so no unit is written.
    """
    return "; ".join(f"{k} (a, b) = ({u:.3f}, {v:.3f})" for k, (u, v) in points.items())


def _header_values(layout: TemplateLayout, sheets: list[dict[str, Any]]) -> dict[str, Any]:
    values: dict[str, Any] = {}
    for s in sheets:
        dims = []
        cloth = layout.cloth_dims.get(s.get("object_code", ""))
        if cloth is not None:
            dims.append(("cloth", cloth, s["object_size_m"]))
        if layout.table_dims is not None:
            dims.append(("table", layout.table_dims, s["table_size_m"]))
        for what, cells, size in dims:
            for side, cell, v in zip(("length", "width"), cells, size, strict=False):
                _put_once(values, cell, round(v * layout.length_per_m, 6), f"{what} {side}")
    lines = [_grasps_line(s) for s in sheets if s.get("planned_grasps")]
    if lines and layout.grasps_cell is not None:
        values[layout.grasps_cell] = "\n".join(lines)
    return values


def _segment_values(layout: TemplateLayout, row: int, seg: dict[str, Any], fold: int) -> dict:
    cols = layout.folds[fold]
    values: dict[str, Any] = {f"{c}{row}": seg["phases"].get(p) for p, c in cols.phases.items()}
    ok = seg["phases"].get("MAN") == 1
    if ok or layout.failed_measurements:
        for key, col in cols.measurements.items():
            v = seg.get("measurements", {}).get(key)
            values[f"{col}{row}"] = None if v is None else round(v * layout.scale(key), 6)
    values[f"{cols.time}{row}"] = seg.get("time_s") if ok else None
    stats = seg.get("force_stats") if ok else None
    for col, key in zip(cols.forces, ("min_N", "avg_N", "max_N"), strict=False):
        values[f"{col}{row}"] = None if stats is None else stats[key]
    return values


def _block_values(layout: TemplateLayout, sheet: dict[str, Any]) -> dict[str, Any]:
    layout = layout.for_code(sheet.get("object_code", ""))  # its half of the block, if halved
    first = layout.first_row[sheet["start"]]
    values: dict[str, Any] = {}
    if layout.object_cell is not None:
        col, offset = layout.object_cell
        values[f"{col}{first + offset}"] = sheet.get("object_code", "")
    for i, trial in enumerate(sheet["trials"]):
        for fold, seg in enumerate(trial["segments"]):
            values.update(_segment_values(layout, first + i, seg, fold))
        points = trial.get("planned_grasps") or sheet.get("planned_grasps")
        if layout.grasps_column is not None and points:
            values[f"{layout.grasps_column}{first + i}"] = _trial_grasps(points)
    if layout.rates_row is not None:  # plain cells in the template, not formulas
        for cols, seg in zip(layout.folds, sheet["summary"]["segments"], strict=False):
            for phase, col in cols.phases.items():
                values[f"{col}{first + layout.rates_row}"] = seg["success_rate"].get(phase)
    for a in sheet["assumptions"]:
        col, offset = layout.assumptions[a["key"]]
        values[f"{col}{first + offset}"] = "YES" if a["used"] else "NO"
    new = list(sheet.get("new_assumptions") or [])
    if len(new) > layout.rows:  # the rest joins the last row
        new = [*new[: layout.rows - 1], "; ".join(new[layout.rows - 1 :])]
    for i, text in enumerate(new):
        values[f"{layout.new_assumptions}{first + i}"] = text
    return values


def cell_values(sheets: list[dict[str, Any]]) -> dict[str, Any]:
    """Every input cell :func:`fill_template` writes: coordinate → value.

    The template's rules apply when writing: formula cells are skipped, merged cells go to
    their top-left cell.

    Raises:
        ConfigError: The sheets are of different tasks, repeat a start configuration (Task 3: a
            start configuration and head size), name an object the template does not take, hold
            more trials or segments than the template has rows, or disagree on dimensions.
    """
    if not sheets:
        raise ConfigError("fill_template needs at least one score sheet")
    layout = get_layout(sheets[0]["task"])
    _check_sheets(sheets, layout)
    values = _header_values(layout, sheets)
    for s in sheets:
        values.update(_block_values(layout, s))
    return values


def _check_template(ws: Any, layout: TemplateLayout, spec: ProtocolSpec) -> None:
    """Refuse a template whose labels are not where the layout expects them (in every half)."""
    texts = {a.key: a.text for a in spec.assumptions}
    halves = [(c, layout.for_code(c)) for c in layout.column_offsets] or [("", layout)]
    for code, half in halves:
        for start, row in half.first_row.items():
            _expect(ws, spec, f"{half.label_column}{row}", f"[{start}]")
            if code and half.object_cell is not None:
                col, offset = half.object_cell
                _expect(ws, spec, f"{col}{row + offset}", code)
            for key, (col, offset) in half.assumptions.items():
                _expect(ws, spec, f"{shift_column(col, -1)}{row + offset}", texts[key])


def _expect(ws: Any, spec: ProtocolSpec, coord: str, text: str) -> None:
    found = str(ws[coord].value or "").strip()
    if found.casefold() != text.casefold():
        raise ConfigError(f"{spec.template}: expected {text!r} at {coord}, found {found!r}")


def _write(ws: Any, values: dict[str, Any]) -> None:
    """Write ``values`` into ``ws``: never over a formula; merged cells go to their top-left."""
    from openpyxl.cell.cell import MergedCell

    tops = {c: r.coord.split(":")[0] for r in ws.merged_cells.ranges for c in _coords(r)}
    ours: set[str] = set()
    for coord, value in values.items():
        if isinstance(ws[coord], MergedCell):
            coord = tops[coord]
            if value is None:
                continue
            if coord in ours and isinstance(ws[coord].value, str) and isinstance(value, str):
                value = f"{ws[coord].value}; {value}"
            elif coord in ours:
                continue  # a merged numeric input keeps the first value
        cell = ws[coord]
        if isinstance(cell.value, str) and cell.value.startswith("="):
            continue
        cell.value = value
        ours.add(coord)


def _coords(cell_range: Any) -> list[str]:
    from openpyxl.utils import get_column_letter

    return [f"{get_column_letter(c)}{r}" for r, c in cell_range.cells]


def fill_template(sheets: list[dict[str, Any]], out_path: str | os.PathLike[str]) -> Path:
    """Fill the task's official template with ``sheets`` and write it atomically to ``out_path``.

    Args:
        sheets: Score sheets of one task (from :func:`clothlab.protocols.sheet.build_sheet`),
            at most one per start configuration (Task 3: per start configuration and head
            size); each goes into its start's block (Task 3: its head's half of the block).
        out_path: Final path of the workbook, conventionally ``score_sheet.xlsx``.

    Returns:
        The final path.

    Raises:
        ConfigError: See :func:`cell_values`; or the template does not have the expected labels.
    """
    import openpyxl

    values = cell_values(sheets)
    spec, layout = get_protocol(sheets[0]["task"]), get_layout(sheets[0]["task"])
    with template_path(spec).open("rb") as f:
        wb = openpyxl.load_workbook(f)
    ws = wb.worksheets[0]
    _check_template(ws, layout, spec)
    _write(ws, values)
    wb.calculation.fullCalcOnLoad = True  # spreadsheet programs recompute every formula on open

    def save(tmp: Path) -> None:
        wb.save(tmp)
        share_media(tmp)

    return atomic_write(out_path, save)
