"""Many runs in one table, beside the published baselines (``clothlab protocol compare``).

Reads the canonical score sheet (``score_sheet.json``) of each run folder and makes one row per
run and segment (a towel run has one per fold): the successes of every phase over the trials
that have it, the mean execution time and end-effector force minimum / mean / maximum over the
successful trials (as the score sheet's summary computes them), the share of the force samples
that were measurements, Task 3's largest force on the head, and the wall time per trial. Beside
them stand Paper C's real-robot figures for the sub-task (Table C.2), on a run's first segment,
the only one the paper reports.

The rows are ordered as Table C.2 (task, object or head code, start), then by folder. Nothing
is recomputed from recordings: a sheet is as its run or ``clothlab protocol report`` wrote it.
"""

from __future__ import annotations

import csv
import io
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from clothlab.errors import ConfigError
from clothlab.protocols.published import PUBLISHED
from clothlab.protocols.results import TrialResult
from clothlab.protocols.tasks import PHASES

SHEET_FILE = "score_sheet.json"
START_ORDER = ("pg2", "pg1", "cr", "ft", "fd")
FOOTNOTE = (
    "Time and EE F: means over the successful trials (the score sheet's summary). Valid force "
    "samples (measurements) and head F max: over every trial. Paper C: Table C.2, first segment."
)


@dataclass(frozen=True)
class CompareRow:
    """One run's segment beside the published row."""

    run: str
    """The run folder's name."""
    task_number: int
    object_code: str
    """The benchmark's object or head code (``[sh]``, ``[st]``)."""
    start: str
    strategy: str
    segment: int
    """1-based; towel runs have one per fold."""
    trials: int
    phases: dict[str, tuple[int, int]]
    """Phase → (successes, trials that had the phase); phases the start lacks are left out."""
    published_rates: dict[str, float | None] | None
    """Paper C's success rates [fraction] (first segment only; None: no published row)."""
    time_s: float | None
    """Mean execution time over the successful trials [s]."""
    published_time_s: float | None
    force_N: tuple[float | None, float | None, float | None]
    """Means of the successful trials' end-effector force minimum, mean and maximum [N]."""
    published_force_N: tuple[float, float, float] | None
    valid_fraction: float | None
    """Mean over the trials of the share of force samples that were measurements [-]."""
    head_force_max_N: float | None
    """Task 3: the largest force on the head in any trial [N]."""
    wall_time_s: tuple[float, float] | None
    """The shortest and longest wall time of a trial [s]."""


def load_sheet(folder: Path) -> dict[str, Any]:
    """The score sheet of a run folder.

    Raises:
        ConfigError: No such folder, no sheet in it, or not a clothlab score sheet.
    """
    path = Path(folder) / SHEET_FILE
    if not Path(folder).is_dir():
        raise ConfigError(f"{folder} is not a folder: give run folders of 'clothlab protocol run'")
    if not path.is_file():
        raise ConfigError(
            f"{folder} has no {SHEET_FILE}: not a run folder, or its run has not written a sheet "
            "yet (a run writes it at its end; 'clothlab protocol report DIR' rebuilds it)"
        )
    try:
        sheet = json.loads(path.read_text())
    except json.JSONDecodeError as error:
        raise ConfigError(f"{path} is not valid JSON ({error})") from error
    if sheet.get("format") != "clothlab-score-sheet":
        raise ConfigError(f"{path} is not a clothlab score sheet (format {sheet.get('format')!r})")
    return sheet


def sheet_rows(sheet: dict[str, Any], run: str) -> list[CompareRow]:
    """The rows of one score sheet, one per segment."""
    trials = [TrialResult.from_dict(t) for t in sheet["trials"]]
    rows = []
    for i, seg in enumerate(sheet["summary"]["segments"]):
        segs = [t.segments[i] for t in trials if len(t.segments) > i]
        phases = {}
        for p in PHASES:
            marks = [s.phases.get(p) for s in segs if s.phases.get(p) is not None]
            if marks:
                phases[p] = (sum(marks), len(marks))
        stats = [s.force_stats() for s in segs if s.force_stats() is not None]
        heads = [s.measurements.get("head_force_max_N") for s in segs]
        heads = [h for h in heads if h is not None]
        pub = sheet.get("published") if i == 0 else None  # the paper reports the first
        pub_force = (pub or {}).get("force_N")
        walls = [t.wall_time_s for t in trials if t.wall_time_s > 0.0]
        rows.append(
            CompareRow(
                run=run,
                task_number=int(sheet["task_number"]),
                object_code=sheet.get("object_code") or "",
                start=sheet["start"],
                strategy=sheet["strategy"],
                segment=i + 1,
                trials=len(segs),
                phases=phases,
                published_rates=None if pub is None else dict(pub["success_rate"]),
                time_s=seg["time_s"]["mean"],
                published_time_s=None if pub is None else pub.get("time_s"),
                force_N=tuple(seg[f"force_{k}_N"]["mean"] for k in ("min", "avg", "max")),
                published_force_N=None
                if pub_force is None
                else tuple(pub_force[k] for k in ("min", "avg", "max")),
                valid_fraction=sum(f.converged_fraction for f in stats) / len(stats)
                if stats
                else None,
                head_force_max_N=max(heads) if heads else None,
                wall_time_s=(min(walls), max(walls)) if walls else None,
            )
        )
    return rows


def compare_rows(folders: list[Path]) -> list[CompareRow]:
    """The rows of every run folder, in the benchmark's order.

    Raises:
        ConfigError: No folder given, or one that holds no score sheet (nothing is read on).
    """
    if not folders:
        raise ConfigError("give at least one run folder")
    sheets = [(Path(f), load_sheet(Path(f))) for f in folders]  # every one checked first
    rows = [r for f, sheet in sheets for r in sheet_rows(sheet, f.name)]

    codes = list(dict.fromkeys(code for _, code, _ in PUBLISHED))  # Table C.2's order

    def key(r: CompareRow):
        start = START_ORDER.index(r.start) if r.start in START_ORDER else len(START_ORDER)
        code = codes.index(r.object_code) if r.object_code in codes else len(codes)
        return (r.task_number, code, r.object_code, start, r.run, r.segment)

    return sorted(rows, key=key)


#: The table's columns, in order (Markdown and CSV).
COLUMNS = (
    "run", "task", "object", "start", "strategy", "segment", "trials", *PHASES,
    "Paper C GR1 / GR2 / MAN", "time [s]", "Paper C time [s]", "EE F min / avg / max [N]",
    "Paper C EE F [N]", "valid force samples", "head F max [N]", "wall per trial [min]",
)  # fmt: skip


def _num(value: float | None, digits: int = 2) -> str:
    return "—" if value is None else f"{value:.{digits}f}"


def _rate(rate: float | None) -> str:
    return "—" if rate is None else f"{rate * 100:.0f} %"


def _joined(values, fmt=_num) -> str:
    """``a / b / c``; ``—`` where there is none of them."""
    if values is None or all(v is None for v in values):
        return "—"
    return " / ".join(fmt(v) for v in values)


def _cells(r: CompareRow) -> dict[str, str]:
    """The table's cells of one row, as text, keyed by :data:`COLUMNS`."""
    pub = r.published_rates
    wall = r.wall_time_s
    values = (
        r.run, str(r.task_number), r.object_code, r.start, r.strategy, str(r.segment),
        str(r.trials), *(f"{r.phases[p][0]} of {r.phases[p][1]}" if p in r.phases else "—"
                         for p in PHASES),
        _joined(None if pub is None else [pub.get(p) for p in PHASES], _rate),
        _num(r.time_s, 1), _num(r.published_time_s, 1), _joined(r.force_N),
        _joined(r.published_force_N),
        "—" if r.valid_fraction is None else f"{r.valid_fraction:.0%}",
        _num(r.head_force_max_N, 1),
        "—" if wall is None else f"{wall[0] / 60:.1f}–{wall[1] / 60:.1f}",
    )  # fmt: skip
    return dict(zip(COLUMNS, values, strict=True))


def to_markdown(rows: list[CompareRow]) -> str:
    """A Markdown table (the force and time columns over successful trials only)."""
    lines = ["| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    lines += ["| " + " | ".join(_cells(r).values()) + " |" for r in rows]
    return "\n".join(lines) + "\n\n" + FOOTNOTE + "\n"


def to_csv(rows: list[CompareRow]) -> str:
    """The same table as CSV (one header row)."""
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=COLUMNS, lineterminator="\n")
    writer.writeheader()
    for r in rows:
        writer.writerow(_cells(r))
    return buf.getvalue()


def to_json(rows: list[CompareRow]) -> str:
    """The rows as JSON (numbers, not text; None where there is none)."""
    from dataclasses import asdict

    return json.dumps([asdict(r) for r in rows], indent=2) + "\n"
