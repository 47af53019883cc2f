"""The score sheet as CSV (``score_sheet.csv``): one row per trial and manipulation segment.

Columns, in order: ``task, object, object_code``, ``variant`` (only where the sheet has one:
Task 3's head size ``sh``/``bh``, whose code ``[sh]``/``[bh]`` is then the ``object_code``),
``start, strategy, trial, seed, segment`` (1-based: the spreading, or the fold), ``GR1, GR2,
MAN`` (1, 0, blank where the start has no such phase), every measurement key of the sheet (drops
``h1`` … ``h6`` [m], ``area_before_m2``, ``area_after_m2`` [m²], or Task 3's
``head_force_min_N``, ``head_force_avg_N``, ``head_force_max_N`` [N], the cloth's contact force
on the head during MAN), ``quality_<key>`` for every quality function (``rotation``,
``length``, ``width`` as fractions, or ``fold_error_percent`` in percent), ``time_s``,
``force_min_N, force_avg_N, force_max_N, force_converged_fraction`` (over all robots),
``force_<robot>_{min,avg,max}_N`` and ``force_<robot>_converged_fraction`` per robot,
``notes`` (joined by ``; ``). Blank cells are values that do not exist (``None`` in
``score_sheet.json``). Floats are written with Python's ``repr`` (round-trip exact).
"""

from __future__ import annotations

import csv
import io
import os
from pathlib import Path
from typing import Any

from clothlab.platform.atomic import write_text_atomic
from clothlab.protocols.sheets.format import ordered_keys, quality_keys
from clothlab.protocols.tasks import PHASES, get_protocol

_IDENTITY = ("task", "object", "object_code", "start", "strategy", "trial", "seed", "segment")
_FORCE_STATS = ("min_N", "avg_N", "max_N", "converged_fraction")


def _segments(sheet: dict[str, Any]) -> list[tuple[dict[str, Any], int, dict[str, Any]]]:
    return [(t, i, s) for t in sheet["trials"] for i, s in enumerate(t["segments"])]


def _identity(sheet: dict[str, Any]) -> tuple[str, ...]:
    if sheet.get("variant") is None:
        return _IDENTITY
    at = _IDENTITY.index("object_code") + 1
    return (*_IDENTITY[:at], "variant", *_IDENTITY[at:])


def columns(sheet: dict[str, Any]) -> list[str]:
    """The CSV header of ``sheet`` (see the module docstring)."""
    segs = [s for _, _, s in _segments(sheet)]
    found = [k for s in segs for k in s.get("measurements", {})]
    meas = ordered_keys(get_protocol(sheet["task"]).measurements, found)
    qual = quality_keys({k for s in segs for k in (s.get("quality") or {})})
    robots = sorted({r for s in segs for r in s.get("forces", {})})
    return [
        *_identity(sheet),
        *PHASES,
        *meas,
        *(f"quality_{k}" for k in qual),
        "time_s",
        *(f"force_{k}" for k in _FORCE_STATS),
        *(f"force_{r}_{k}" for r in robots for k in _FORCE_STATS),
        "notes",
    ]


def _cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return str(int(value))
    return repr(value) if isinstance(value, float) else str(value)


def rows(sheet: dict[str, Any]) -> list[dict[str, str]]:
    """One dict per trial and segment, keyed by :func:`columns`."""
    out = []
    for trial, index, seg in _segments(sheet):
        row: dict[str, Any] = {
            "task": sheet["task"],
            "object": sheet["object"],
            "object_code": sheet.get("object_code", ""),
            "start": sheet["start"],
            "strategy": sheet["strategy"],
            "trial": trial["trial"],
            "seed": trial["seed"],
            "segment": index + 1,
            "time_s": seg.get("time_s"),
            "notes": "; ".join(seg.get("notes", ())),
        }
        if sheet.get("variant") is not None:
            row["variant"] = sheet["variant"]
        row.update({p: seg["phases"].get(p) for p in PHASES})
        row.update(seg.get("measurements", {}))
        row.update({f"quality_{k}": v for k, v in (seg.get("quality") or {}).items()})
        row.update({f"force_{k}": v for k, v in (seg.get("force_stats") or {}).items()})
        for robot, stats in seg.get("forces", {}).items():
            row.update({f"force_{robot}_{k}": v for k, v in stats.items()})
        out.append({k: _cell(v) for k, v in row.items()})
    return out


def render_csv(sheet: dict[str, Any]) -> str:
    """The CSV text of ``sheet`` (CR LF line ends, as the csv module writes them)."""
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=columns(sheet), restval="", extrasaction="raise")
    writer.writeheader()
    writer.writerows(rows(sheet))
    return buf.getvalue()


def write_csv(sheet: dict[str, Any], path: str | os.PathLike[str]) -> Path:
    """Atomically write the score sheet's CSV to ``path``.

    Args:
        sheet: A score sheet from :func:`clothlab.protocols.sheet.build_sheet`.
        path: Final path, conventionally ``score_sheet.csv``.

    Returns:
        The final path.
    """
    return write_text_atomic(path, render_csv(sheet))
