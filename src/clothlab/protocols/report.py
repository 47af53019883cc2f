"""Build a run's score sheets from what is on disk (``clothlab protocol report``).

With ``rejudge=True`` every trial is scored again from its ``recording.h5`` alone (the judge is a
pure function of the recording), so the sheets can be rebuilt — and checked — without the
simulator; otherwise the trials' stored ``result.json`` files are used.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from clothlab.errors import ConfigError
from clothlab.protocols.results import TrialResult


def _trial_results(out: Path, trials: int, rejudge: bool) -> list[TrialResult]:
    from clothlab.platform.recording import read_recording
    from clothlab.protocols.judge import judge_trial
    from clothlab.protocols.runner import RESULT_FILE, trial_dir

    results = []
    for k in range(1, trials + 1):
        folder = trial_dir(out, k)
        if rejudge and (folder / "recording.h5").exists() and (folder / RESULT_FILE).exists():
            results.append(judge_trial(read_recording(folder / "recording.h5")))
        elif (folder / RESULT_FILE).exists():
            results.append(TrialResult.from_dict(json.loads((folder / RESULT_FILE).read_text())))
    return results


def _recorded_table(out: Path, trials: list[TrialResult], cfg: dict[str, Any]):
    """The table the trials ran on, from the first recording.

    With no recording (no trial yet, or the recordings left behind when the run was copied),
    the table of the run's config: Task 3's layout's, or the protocol's default one.
    """
    from clothlab.platform.recording import read_recording
    from clothlab.platform.table import TableCfg
    from clothlab.protocols.runner import trial_dir

    for t in trials:
        path = trial_dir(out, t.trial) / "recording.h5"
        if path.exists():
            return TableCfg(**read_recording(path).meta["table"])
    if cfg["task"] == "dressing":
        from clothlab.protocols.dressing_layout import as_written, get_dressing_layout

        return get_dressing_layout(as_written(cfg)[0]).table()
    return TableCfg()


def load_run(out: Path) -> dict[str, Any]:
    """The run's ``run.json`` (config, seeds, provenance)."""
    from clothlab.protocols.runner import RUN_FILE

    path = Path(out) / RUN_FILE
    if not path.exists():
        raise ConfigError(f"{out} is not a protocol run folder (no {RUN_FILE})")
    return json.loads(path.read_text())


def resolve_run(cfg: dict[str, Any]) -> tuple[Any, Any, type]:
    """What a run's sheet is made from: its protocol, cloth object and strategy class.

    Raises:
        ConfigError: The config names a task, object or strategy this installation lacks.
    """
    from clothlab.cloth.catalog import resolve_cloth
    from clothlab.protocols.strategies import get_strategy
    from clothlab.protocols.tasks import get_protocol

    measures = cfg.get("tshirt_measures")
    obj = resolve_cloth(cfg["object_name"], None if measures is None else tuple(measures))
    return get_protocol(cfg["task"]), obj, get_strategy(cfg["strategy"])


def build_run_sheet(out: Path, rejudge: bool = True) -> dict[str, Any]:
    """The canonical score sheet of a run folder."""
    from clothlab.cloth.catalog import size_m
    from clothlab.protocols.runner import trial_files
    from clothlab.protocols.sheet import build_sheet

    out = Path(out)
    run = load_run(out)
    cfg = run["config"]
    spec, obj, strategy = resolve_run(cfg)
    trials = _trial_results(out, int(cfg["trials"]), rejudge)
    table = _recorded_table(out, trials, cfg)
    return build_sheet(
        spec,
        object_name=cfg["object_name"],
        object_size_m=size_m(obj),
        table_size_m=(table.length_m, table.width_m, table.height_m),
        start=cfg["start"],
        strategy=cfg["strategy"],
        team=strategy.team,
        assumptions=strategy.assumptions,
        new_assumptions=strategy.new_assumptions,
        trials=trials,
        config={**cfg, "seeds": run["seeds"]},
        provenance=run["provenance"],
        files={str(t.trial): trial_files(out, t.trial) for t in trials},
        variant=cfg.get("head"),
    )


def write_report(out: Path, rejudge: bool = True) -> dict[str, Any]:
    """Build the sheet and write ``score_sheet.*`` into the run folder; returns the sheet."""
    from clothlab.protocols.sheets import write_all

    sheet = build_run_sheet(out, rejudge)
    write_all(sheet, Path(out))
    return sheet
