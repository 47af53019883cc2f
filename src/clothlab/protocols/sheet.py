"""The canonical score sheet of one sub-task: ``score_sheet.json`` (format version 1).

Every other output (CSV, Markdown, HTML, the filled official ``.xlsx``) is rendered from this
dictionary, and ``clothlab protocol report`` rebuilds it from the trial recordings alone.

Layout::

    format, format_version          "clothlab-score-sheet", 1
    task, task_number, title        "towel", 2, "Task 2: towel folding"
    object, object_code             "towel-big", "[bt]" (Task 3: the head's code, "[sh]")
    variant                         Task 3: the head size "sh" / "bh"; else null
    object_size_m, table_size_m     [length, width], [length, width, height]
    start, strategy, team           "pg2", "towel-fold", "panda-pair"
    phases                          per segment, the phases it has: [["MAN"], ["GR1","GR2","MAN"]…]
    trials                          TrialResult.to_dict() of every trial, in trial order
    summary                         clothlab.protocols.summary.summary(...)
    assumptions                     [{"key", "text", "used"}] — the six of the benchmark document
    new_assumptions                 further assumptions the strategy declares, in words
    planned_grasps                  label → (a, b): fractions of the length and width from -u-v
    published                       the real-robot baseline's row of Paper C Table C.2, or null
    seeds, config, provenance       per-trial seeds; the resolved run config; git and versions
    notes                           remarks the report shows (formula discrepancies, limits)
    files                           per trial number: paths relative to the run folder —
                                    "recording", "snapshots" (list: fold_k.png), "grasps",
                                    "forces", "final" (PNGs), "video" (mp4)
"""

from __future__ import annotations

from typing import Any

from clothlab.protocols.published import published_row
from clothlab.protocols.results import TrialResult
from clothlab.protocols.summary import summary
from clothlab.protocols.tasks import ProtocolSpec

FORMAT_NAME = "clothlab-score-sheet"
FORMAT_VERSION = 1

#: Shown on every Task 1 report (SPEC §4).
ROTATION_NOTE = (
    "The official Task 1 template computes the rotation error as "
    "(ATAN(h1 − h3) / t_l) / (π/4); clothlab reports the paper's "
    "arctan(|h3 − h1| / t_l) / (π/4). The filled .xlsx recomputes the template's own formula, "
    "so its rotation cells can differ from this report's."
)


def dressing_scene_note(config: dict[str, Any]) -> str:
    """Task 3: the run's layout and neckband, as a report note (a run's ``config``)."""
    from clothlab.protocols.dressing_layout import as_written, get_dressing_layout

    name, collar = as_written(config)
    layout = get_dressing_layout(name)
    band = f"a {collar:g} N/m rib-knit neckband" if collar else "no neckband (body jersey)"
    return (
        f"Scene layout '{layout.name}': {layout.description}. T-shirt: {band}. "
        "See docs/dressing.md, 'The scene'."
    )


def build_sheet(
    spec: ProtocolSpec,
    *,
    object_name: str,
    object_size_m: tuple[float, float],
    table_size_m: tuple[float, float, float],
    start: str,
    strategy: str,
    team: str,
    assumptions: frozenset[str],
    new_assumptions: tuple[str, ...],
    trials: list[TrialResult],
    config: dict[str, Any],
    provenance: dict[str, Any],
    files: dict[str, dict[str, Any]] | None = None,
    variant: str | None = None,
) -> dict[str, Any]:
    """Assemble the canonical score sheet (see the module docstring for the layout).

    ``variant`` is the task's further sub-task parameter (Task 3: the head size); the sheet's
    ``object_code`` is then the variant's code (``[sh]``), which keys the template block.
    """
    trials = sorted(trials, key=lambda t: t.trial)
    segments = max((len(t.segments) for t in trials), default=1)
    notes = [ROTATION_NOTE] if spec.task == 1 else []
    if spec.name == "dressing":
        notes.append(dressing_scene_note(config))
    planned = trials[0].planned_grasps if trials else {}
    code = spec.sheet_code(object_name, variant)
    return {
        "format": FORMAT_NAME,
        "format_version": FORMAT_VERSION,
        "task": spec.name,
        "task_number": spec.task,
        "title": spec.title,
        "object": object_name,
        "object_code": code,
        "variant": variant,
        "object_size_m": list(object_size_m),
        "table_size_m": list(table_size_m),
        "start": start,
        "strategy": strategy,
        "team": team,
        "phases": [list(spec.phases(start, i)) for i in range(segments)],
        "trials": [t.to_dict() for t in trials],
        "summary": summary(spec, trials, assumptions, new_assumptions, start),
        "assumptions": [
            {"key": a.key, "text": a.text, "used": a.key in assumptions}
            for a in spec.assumptions_for(start)
        ],
        "new_assumptions": list(new_assumptions),
        "planned_grasps": {k: list(v) for k, v in planned.items()},
        "published": published_row(spec.task, code, start),
        "seeds": [t.seed for t in trials],
        "config": config,
        "provenance": provenance,
        "notes": notes,
        "files": files or {},
    }
