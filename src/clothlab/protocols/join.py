"""Join the folders of one run (``clothlab protocol join``).

A run shared between machines or processes with ``protocol run --only`` leaves its trials in
several folders. :func:`join_runs` copies their finished trials into one run folder and writes its
score sheets, after checking that every folder holds the same run: the same config (the keys
that make a run's identity: task, start, object, strategy, seed, preset, head, ...; not the
trial count, workers or snapshot interval), the same seeds, the same grasp model and start
settling. A trial found in two folders must be the same trial (its ``result.json`` equal but for
the wall time); two different results for one trial are refused, as is anything that would
replace a trial already in the target. Nothing is written before every check has passed, and
each trial folder is put in place in one rename.

The joined ``run.json`` keeps the first folder's provenance and lists every source under
``joined`` (its path, the trials taken from it and its own provenance), so a sheet whose trials
ran on different machines or revisions says which.
"""

from __future__ import annotations

import json
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from clothlab.errors import ConfigError

_TRIAL = re.compile(r"trial_(\d+)")
_MARKERS = ("garment_settle", "pinch")
"""``run.json`` entries beside the config that also make a run's identity."""


def _finished_trials(folder: Path) -> dict[int, Path]:
    """Trial number → folder, for every finished trial (one with its ``result.json``)."""
    from clothlab.protocols.runner import RESULT_FILE

    found = {}
    for sub in sorted((folder / "trials").glob("trial_*")):
        match = _TRIAL.fullmatch(sub.name)
        if match and (sub / RESULT_FILE).is_file():
            found[int(match.group(1))] = sub
    return found


def _stable(folder: Path) -> dict[str, Any]:
    """A trial's result without its wall time (which a rerun of the same seed changes)."""
    from clothlab.protocols.runner import RESULT_FILE

    result = json.loads((folder / RESULT_FILE).read_text())
    return {k: v for k, v in result.items() if k != "wall_time_s"}


def _check_same_run(first: tuple[Path, dict], other: tuple[Path, dict]) -> None:
    """Refuse ``other`` unless it is the run of ``first`` (config identity, seeds, markers)."""
    from clothlab.protocols.runner import config_differences

    (a, run_a), (b, run_b) = first, other
    differ = config_differences(run_a["config"], run_b["config"])
    named = {d.split(" ", 1)[0] for d in differ}  # a key only the first folder has, too
    differ += [d for d in config_differences(run_b["config"], run_a["config"])
               if d.split(" ", 1)[0] not in named]  # fmt: skip
    differ += [f"{k} {run_a.get(k)!r} there, {run_b.get(k)!r} here" for k in _MARKERS
               if run_a.get(k) != run_b.get(k)]  # fmt: skip
    seeds_a, seeds_b = run_a.get("seeds", {}), run_b.get("seeds", {})
    differ += [f"trial {k}'s seed {seeds_a[k]} there, {seeds_b[k]} here"
               for k in sorted(set(seeds_a) & set(seeds_b), key=int)
               if seeds_a[k] != seeds_b[k]]  # fmt: skip
    if differ:
        raise ConfigError(f"{b} holds another run than {a} ({'; '.join(differ)}); only the "
                          "folders of one run can be joined")  # fmt: skip


def join_runs(out: Path, sources: Sequence[Path]) -> tuple[dict[str, Any], dict[int, Path]]:
    """Copy the finished trials of ``sources`` into the run folder ``out``; write its sheets.

    Args:
        out: The joined run folder: new, empty, or a folder of the same run (its trials stay).
        sources: Run folders of one run (``protocol run`` output), in order of precedence
            for the joined ``run.json``'s config and provenance.

    Returns:
        The canonical score sheet, and the trials copied (trial → the folder it came from).

    Raises:
        ConfigError: No sources; a folder is not a run folder or holds another run; one trial
            has two different results; ``out`` holds something else. Nothing is written.
    """
    from clothlab.platform.atomic import write_json_atomic
    from clothlab.platform.folder_lock import LOCK_FILE, folder_lock
    from clothlab.platform.packed import pack_folder, unpack_folder
    from clothlab.protocols.report import load_run, write_report
    from clothlab.protocols.runner import RESULT_FILE, RUN_FILE, trial_dir

    out = Path(out)
    paths = list(dict.fromkeys(Path(s).resolve() for s in sources))  # each folder once
    paths = [p for p in paths if p != out.resolve()]  # the target's own trials stay anyway
    if not paths:
        raise ConfigError("name at least one run folder to join, other than the target")
    runs = [(p, load_run(p)) for p in paths]
    for other in runs[1:]:
        _check_same_run(runs[0], other)
    target = None
    if (out / RUN_FILE).exists():
        target = (out, load_run(out))
        _check_same_run(runs[0], target)
    elif out.exists() and any(p.name != LOCK_FILE for p in out.iterdir()):
        raise ConfigError(f"{out} is neither empty nor a run folder; join into a new folder")
    kept = _finished_trials(out) if target else {}
    taken: dict[int, Path] = {}
    for path, _ in runs:
        for k, folder in _finished_trials(path).items():
            have = kept.get(k) or taken.get(k)
            if have is None:
                taken[k] = folder
            elif _stable(have) != _stable(folder):
                raise ConfigError(f"trial {k} has two different results, in {have} and "
                                  f"{folder}; remove the one that is not wanted")  # fmt: skip
    every = ([target] if target else []) + runs
    run = dict(every[0][1])
    run["config"] = {**run["config"],
                     "trials": max(int(r["config"]["trials"]) for _, r in every)}  # fmt: skip
    seeds: dict[str, Any] = {}
    for _, r in every:
        seeds.update(r.get("seeds", {}))
    run["seeds"] = dict(sorted(seeds.items(), key=lambda kv: int(kv[0])))

    def trials_of(path: Path) -> list[int]:
        return sorted(k for k, f in taken.items() if f.parent.parent == path)

    run["joined"] = list(run.get("joined", [])) + [
        {"from": str(path), "trials": trials_of(path), "provenance": r["provenance"]}
        for path, r in runs
    ]
    with folder_lock(out, "run folder"):  # no run may write the folder meanwhile
        for k, folder in sorted(taken.items()):
            unpack_folder(pack_folder(folder), trial_dir(out, k), last=RESULT_FILE)
        write_json_atomic(out / RUN_FILE, run)
        return write_report(out, rejudge=True), taken
