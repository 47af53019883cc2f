"""Renderers of the score sheet: JSON (canonical), CSV, Markdown, HTML and the official .xlsx.

Every renderer reads the dictionary of :func:`clothlab.protocols.sheet.build_sheet` and nothing
else, so a run's outputs can be rebuilt from ``score_sheet.json`` alone. Every file is written
atomically. :func:`write_all` writes the five files of one sub-task into its run folder; see
``docs/score-sheets.md`` for what each file holds.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from clothlab.errors import ConfigError
from clothlab.platform.atomic import write_json_atomic
from clothlab.protocols.sheets.html import render_html, write_html
from clothlab.protocols.sheets.markdown import render_markdown, write_markdown
from clothlab.protocols.sheets.table_csv import render_csv, write_csv
from clothlab.protocols.sheets.xlsx import cell_values, fill_template

__all__ = [
    "FILE_NAMES",
    "fill_template",
    "render_csv",
    "render_html",
    "render_markdown",
    "write_all",
    "write_csv",
    "write_html",
    "write_markdown",
]

#: Format → file name inside the run folder.
FILE_NAMES = {
    "json": "score_sheet.json",
    "csv": "score_sheet.csv",
    "md": "score_sheet.md",
    "html": "score_sheet.html",
    "xlsx": "score_sheet.xlsx",
}


def write_all(
    sheet: dict[str, Any], run_dir: str | os.PathLike[str], *, xlsx: bool | None = None
) -> dict[str, Path]:
    """Write ``score_sheet.{json,csv,md,html,xlsx}`` of one sub-task into ``run_dir``.

    The JSON goes first, so the canonical record exists even if a later renderer refuses.

    Args:
        sheet: A score sheet from :func:`clothlab.protocols.sheet.build_sheet`.
        run_dir: The run folder (created if needed); ``sheet["files"]`` is relative to it.
        xlsx: Fill the official template too: ``True`` always (refusing a sheet it cannot
            hold), ``False`` never, ``None`` when it can hold the sheet (at most five trials per
            start configuration; a task with a template).

    Returns:
        Format (``json``, ``csv``, ``md``, ``html``, ``xlsx``) → the path written.

    Raises:
        ConfigError: ``xlsx=True`` and the official template cannot hold the sheet.
    """
    run = Path(run_dir)
    paths = {"json": write_json_atomic(run / FILE_NAMES["json"], sheet)}
    paths["csv"] = write_csv(sheet, run / FILE_NAMES["csv"])
    paths["md"] = write_markdown(sheet, run / FILE_NAMES["md"])
    paths["html"] = write_html(sheet, run, run / FILE_NAMES["html"])
    if xlsx is not False:
        try:
            cell_values([sheet])  # the checks, without opening the template
        except ConfigError:
            if xlsx:
                raise
            return paths
        paths["xlsx"] = fill_template([sheet], run / FILE_NAMES["xlsx"])
    return paths
