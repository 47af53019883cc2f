"""The score sheet as one self-contained HTML page (``score_sheet.html``).

The page shows what the Markdown report shows (both lay out :mod:`.report`), plus each trial's
images, embedded as base64 ``data:`` URIs so the page travels alone: snapshots, the planned
grasping points drawn on the cloth, the force plot. Videos are not embedded (they are large):
a ``<video>`` element points at the file by its path relative to the page, so it plays while the
page sits next to the run's files. A file that is missing shows a visible ``missing: path`` note.
The summary table has the element id ``summary``, the comparison table ``published``.
"""

from __future__ import annotations

import base64
import html
import os
from pathlib import Path
from typing import Any
from urllib.parse import quote

from clothlab.platform.atomic import write_text_atomic
from clothlab.protocols.sheets.blocks import Block, Code, Heading, Items, Media, Table, Text
from clothlab.protocols.sheets.report import sections, title

_MIME = {
    ".png": "image/png",
    ".jpg": "image/jpeg",
    ".jpeg": "image/jpeg",
    ".gif": "image/gif",
    ".svg": "image/svg+xml",
    ".webp": "image/webp",
}

_CSS = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 76em; color: #222; }
h1 { font-size: 1.6em; } h2 { border-bottom: 1px solid #ccc; margin-top: 1.6em; }
table { border-collapse: collapse; margin: 0.6em 0 1.2em; font-size: 0.9em; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.6em; text-align: left; vertical-align: top; }
th { background: #f0f0f0; }
tr:nth-child(even) td { background: #fafafa; }
pre { background: #f6f6f6; padding: 0.8em; overflow: auto; font-size: 0.85em; }
figure { display: inline-block; margin: 0.4em; vertical-align: top; }
figure img { max-width: 24em; border: 1px solid #ccc; }
figcaption { font-size: 0.8em; color: #555; }
video { max-width: 32em; display: block; }
.missing { color: #a00; font-weight: bold; }
"""


def _e(text: object) -> str:
    return html.escape(str(text), quote=True)


def _table(table: Table) -> str:
    ident = f' id="{_e(table.id)}"' if table.id else ""
    head = "".join(f"<th>{_e(h)}</th>" for h in table.headers)
    body = "".join(
        "<tr>" + "".join(f"<td>{_e(c)}</td>" for c in row) + "</tr>" for row in table.rows
    )
    return f"<table{ident}><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _missing(path: str, why: str = "missing") -> str:
    return f'<p class="missing">{why}: {_e(path)}</p>'


def image_data_uri(path: Path) -> str:
    """The file at ``path`` as a ``data:`` URI (MIME type from the suffix)."""
    mime = _MIME.get(path.suffix.lower(), "application/octet-stream")
    return f"data:{mime};base64,{base64.b64encode(path.read_bytes()).decode('ascii')}"


def _media(media: Media, run_dir: Path, page_dir: Path) -> str:
    full = run_dir / media.path
    if not full.is_file():
        return _missing(media.path)
    if media.kind == "video":
        src = quote(Path(os.path.relpath(full, page_dir)).as_posix())
        return (
            f'<p>video: <a href="{_e(src)}">{_e(media.path)}</a></p>'
            f'<video controls preload="metadata" src="{_e(src)}"></video>'
        )
    try:
        uri = image_data_uri(full)
    except OSError:
        return _missing(media.path, "unreadable")
    return (
        f'<figure><img src="{uri}" alt="{_e(media.kind)}">'
        f"<figcaption>{_e(media.kind)}: {_e(media.path)}</figcaption></figure>"
    )


def _block(block: Block, run_dir: Path, page_dir: Path) -> str:
    if isinstance(block, Table):
        return _table(block)
    if isinstance(block, Text):
        return f"<p>{_e(block.text)}</p>"
    if isinstance(block, Heading):
        return f"<h3>{_e(block.text)}</h3>"
    if isinstance(block, Items):
        return "<ul>" + "".join(f"<li>{_e(i)}</li>" for i in block.items) + "</ul>"
    if isinstance(block, Code):
        return f"<pre>{_e(block.text)}</pre>"
    if isinstance(block, Media):
        return _media(block, run_dir, page_dir)
    raise TypeError(f"unknown report block {type(block).__name__}")  # pragma: no cover


def render_html(
    sheet: dict[str, Any],
    run_dir: str | os.PathLike[str],
    *,
    page_dir: str | os.PathLike[str] | None = None,
) -> str:
    """The score-sheet report as a self-contained HTML page.

    Args:
        sheet: A score sheet from :func:`clothlab.protocols.sheet.build_sheet`.
        run_dir: Folder the paths of ``sheet["files"]`` are relative to.
        page_dir: Folder the page will be saved in (video links are relative to it);
            ``None`` takes ``run_dir``.

    Returns:
        The page as text (UTF-8).
    """
    run = Path(run_dir)
    page = Path(page_dir) if page_dir is not None else run
    parts = [f"<h1>{_e(title(sheet))}</h1>"]
    for section in sections(sheet):
        parts.append(f"<section><h2>{_e(section.title)}</h2>")
        parts += [_block(b, run, page) for b in section.blocks]
        parts.append("</section>")
    body = "\n".join(parts)
    return (
        '<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        f"<title>{_e(title(sheet))}</title>\n<style>{_CSS}</style>\n</head>\n"
        f"<body>\n{body}\n</body>\n</html>\n"
    )


def write_html(
    sheet: dict[str, Any], run_dir: str | os.PathLike[str], path: str | os.PathLike[str]
) -> Path:
    """Atomically write :func:`render_html` of ``sheet`` to ``path``; returns the path.

    Args:
        sheet: A score sheet from :func:`clothlab.protocols.sheet.build_sheet`.
        run_dir: Folder the paths of ``sheet["files"]`` are relative to.
        path: Where the page goes (video links are made relative to its folder).
    """
    page_dir = Path(path).parent
    return write_text_atomic(path, render_html(sheet, run_dir, page_dir=page_dir))
