"""Join the folders of one run (``clothlab protocol join``).

A run shared between machines or processes with ``protocol run --only`` leaves its trials in
several folders. :func:`join_runs` copies their finished trials into one run folder and writes its
score sheets, after checking that every folder holds the same run: the same config (the keys
that make a run's identity: task, start, object, strategy, seed, preset, head, ...; not the
trial count, workers or snapshot interval), the same seeds, the same grasp model and start
settling, and a config this code can score. A trial found in two folders must be the same trial
(its stored ``result.json`` equal but for the wall time); two different results for one trial
are refused, as is anything that would replace a finished trial of the target. All of it is
checked with the target's folder lock held (no ``protocol run`` can write it meanwhile) and
before anything is written; each trial folder is then put in place in one rename, and the
sheets are rebuilt from the recordings (``protocol report``'s rejudging).

The joined ``run.json`` keeps the target's own provenance if it already was a run folder, else
the first source's, and appends to ``joined`` one entry per source that gave trials: its path,
those trials and its own provenance (and, for a source that was itself a join, its ``joined``
list), so the ``run.json`` says which machine and revision ran which trial. The score sheets
show the kept provenance only.
"""

from __future__ import annotations

import json
import re
import shutil
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from clothlab.errors import ConfigError

_TRIAL = re.compile(r"trial_(\d+)")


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
    from clothlab.protocols.runner import GARMENT_SETTLE, PINCH, config_differences

    (a, run_a), (b, run_b) = first, other
    diff = config_differences(run_a["config"], run_b["config"])
    named = {k for k, _, _ in diff}  # and the keys only the first folder has
    diff += [(k, there, here) for k, here, there in config_differences(run_b["config"],
             run_a["config"]) if k not in named]  # fmt: skip
    diff += [(k, run_a.get(k), run_b.get(k)) for k in (GARMENT_SETTLE, PINCH)
             if run_a.get(k) != run_b.get(k)]  # fmt: skip
    seeds_a, seeds_b = run_a.get("seeds", {}), run_b.get("seeds", {})
    diff += [(f"trial {k}'s seed", seeds_a[k], seeds_b[k])
             for k in sorted(set(seeds_a) & set(seeds_b), key=int)
             if seeds_a[k] != seeds_b[k]]  # fmt: skip
    if diff:
        words = "; ".join(f"{k} {x!r} in {a.name}, {y!r} in {b.name}" for k, x, y in diff)
        raise ConfigError(f"{b} holds another run than {a} ({words}); only the folders of one "
                          "run can be joined")  # fmt: skip


def _copy_trial(folder: Path, dest: Path) -> None:
    """Put a finished trial folder in place at ``dest`` in one rename (temporary files left)."""
    from clothlab.platform.packed import pack_folder, unpack_folder
    from clothlab.protocols.runner import RESULT_FILE

    files = {rel: data for rel, data in pack_folder(folder).items()
             if not any(part.startswith(".") or part.endswith(".tmp")
                        for part in rel.split("/"))}  # fmt: skip  # a killed attempt's leftovers
    unpack_folder(files, dest, last=RESULT_FILE)


def join_runs(out: Path, sources: Sequence[Path]) -> tuple[dict[str, Any], dict[int, Path]]:
    """Copy the finished trials of ``sources`` into the run folder ``out``; write its sheets.

    Args:
        out: The joined run folder: new, empty, or a folder of the same run (its trials stay).
        sources: Run folders of one run (``protocol run`` output); the first one's config and
            provenance are kept where ``out`` has none.

    Returns:
        The canonical score sheet, and the trials copied (trial → the folder it came from).

    Raises:
        ConfigError: No sources; a folder is not a run folder or holds another run; one trial
            has two different results; ``out`` holds something else. Nothing is written.
        FolderBusyError: A ``protocol run`` is writing ``out``.
    """
    from clothlab.platform.folder_lock import folder_lock
    from clothlab.protocols.report import load_run, resolve_run

    out = Path(out)
    if out.exists() and not out.is_dir():
        raise ConfigError(f"{out} is a file, not a folder; name a folder to join into")
    paths = list(dict.fromkeys(Path(s).resolve() for s in sources))  # each folder once
    paths = [p for p in paths if p != out.resolve()]  # the target's own trials stay anyway
    if not paths:
        raise ConfigError("name at least one run folder to join, other than the target")
    runs = [(p, load_run(p)) for p in paths]
    for other in runs[1:]:
        _check_same_run(runs[0], other)
    resolve_run(runs[0][1]["config"])  # what the sheets need, before anything is written
    existed = out.exists()
    if existed:  # checked again under the lock; refused here, the folder gets no lock file
        _check_target(out)
    try:
        with folder_lock(out, "run folder"):  # no run may write the folder meanwhile
            return _join_locked(out, runs)
    except ConfigError:
        if not existed:  # the lock made the folder; take it away again
            shutil.rmtree(out, ignore_errors=True)
        raise


def _check_target(out: Path) -> None:
    """Refuse a target folder that is neither empty nor a run folder."""
    from clothlab.platform.folder_lock import LOCK_FILE
    from clothlab.protocols.runner import RUN_FILE

    if not (out / RUN_FILE).exists() and any(p.name != LOCK_FILE for p in out.iterdir()):
        raise ConfigError(f"{out} is neither empty nor a run folder; join into a new folder")


def _join_locked(out: Path, runs: list[tuple[Path, dict]]) -> tuple[dict, dict[int, Path]]:
    """:func:`join_runs` with the target's lock held: check the target, copy, write."""
    from clothlab.platform.atomic import write_json_atomic
    from clothlab.protocols.report import load_run, write_report
    from clothlab.protocols.runner import RUN_FILE, trial_dir

    _check_target(out)
    target = None
    if (out / RUN_FILE).exists():
        target = (out, load_run(out))
        _check_same_run(runs[0], target)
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
    trials = max(int(r["config"]["trials"]) for _, r in every)
    if taken or target is None or trials != int(run["config"]["trials"]):
        run["config"] = {**run["config"], "trials": trials}
        seeds: dict[str, Any] = {}
        for _, r in every:
            seeds.update(r.get("seeds", {}))
        run["seeds"] = dict(sorted(seeds.items(), key=lambda kv: int(kv[0])))
        joined = list(target[1].get("joined", [])) if target else []  # this folder's sources
        for path, r in runs:
            mine = sorted(k for k, f in taken.items() if f.parent.parent == path)
            if mine:
                entry = {"from": str(path), "trials": mine, "provenance": r["provenance"]}
                joined.append({**entry, **({"joined": r["joined"]} if "joined" in r else {})})
        run["joined"] = joined
        for k, folder in sorted(taken.items()):
            _copy_trial(folder, trial_dir(out, k))
        write_json_atomic(out / RUN_FILE, run)
    return write_report(out, rejudge=True), taken
