"""The building blocks of a score-sheet report: tables, text, lists, code and trial files.

:mod:`.report` says what a report holds in these terms; :mod:`.markdown` and :mod:`.html` lay
them out.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Table:
    """A table of text cells."""

    headers: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    id: str = ""
    """HTML element id (``summary``, ``published``); empty for none."""


@dataclass(frozen=True)
class Text:
    """A paragraph."""

    text: str


@dataclass(frozen=True)
class Heading:
    """A sub-heading inside a section."""

    text: str


@dataclass(frozen=True)
class Items:
    """A bulleted list."""

    items: tuple[str, ...]


@dataclass(frozen=True)
class Code:
    """Preformatted text (the resolved config as JSON)."""

    text: str


@dataclass(frozen=True)
class Media:
    """A file of a trial: an image (embedded in HTML) or a video (linked)."""

    kind: str
    """``snapshots``, ``grasps``, ``forces`` or ``video``."""
    path: str
    """Path relative to the run folder."""


Block = Table | Text | Heading | Items | Code | Media


@dataclass(frozen=True)
class Section:
    """A titled part of the report."""

    title: str
    blocks: tuple[Block, ...]
