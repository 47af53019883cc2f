"""The score sheet as Markdown (``score_sheet.md``): the report of :mod:`.report`, as text.

Images and videos of the trials are linked by their paths relative to the run folder, so the
page shows them when it sits in that folder (as ``write_all`` puts it).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from clothlab.platform.atomic import write_text_atomic
from clothlab.protocols.sheets.blocks import Block, Code, Heading, Items, Media, Table, Text
from clothlab.protocols.sheets.report import sections, title


def _cell(text: str) -> str:
    return text.replace("\\", "\\\\").replace("|", "\\|").replace("\n", " ")


def _table(table: Table) -> list[str]:
    lines = [
        "| " + " | ".join(_cell(h) for h in table.headers) + " |",
        "|" + "|".join("---" for _ in table.headers) + "|",
    ]
    lines += ["| " + " | ".join(_cell(c) for c in row) + " |" for row in table.rows]
    return [*lines, ""]


def _link(path: str) -> str:
    return path.replace(" ", "%20").replace("(", "%28").replace(")", "%29")


def _block(block: Block) -> list[str]:
    if isinstance(block, Table):
        return _table(block)
    if isinstance(block, Text):
        return [block.text, ""]
    if isinstance(block, Heading):
        return [f"### {block.text}", ""]
    if isinstance(block, Items):
        return [*(f"- {item}" for item in block.items), ""]
    if isinstance(block, Code):
        return ["```json", block.text, "```", ""]
    if isinstance(block, Media):
        if block.kind == "video":
            return [f"- video: [{block.path}]({_link(block.path)})", ""]
        return [f"![{block.kind}: {block.path}]({_link(block.path)})", ""]
    raise TypeError(f"unknown report block {type(block).__name__}")  # pragma: no cover


def render_markdown(sheet: dict[str, Any]) -> str:
    """The score-sheet report as Markdown.

    Args:
        sheet: A score sheet from :func:`clothlab.protocols.sheet.build_sheet`.

    Returns:
        The page: title, sub-task identity, per-segment trial tables, summary, comparison with
        the published baseline, assumptions, planned grasping points, notes, files, provenance.
    """
    lines = [f"# {title(sheet)}", ""]
    for section in sections(sheet):
        lines += [f"## {section.title}", ""]
        for block in section.blocks:
            lines += _block(block)
    return "\n".join(lines).rstrip() + "\n"


def write_markdown(sheet: dict[str, Any], path: str | os.PathLike[str]) -> Path:
    """Atomically write :func:`render_markdown` of ``sheet`` to ``path``; returns the path."""
    return write_text_atomic(path, render_markdown(sheet))
