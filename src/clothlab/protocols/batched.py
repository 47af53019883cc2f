"""Batched trials: a sub-task's trials as worlds of one Newton model, run in lockstep.

``run_subtask(..., batch=N)`` takes the unfinished trials ``N`` at a time. For each group it
prepares every trial's start as a sequential run would (:func:`~clothlab.protocols.runner.
prepare_trial`: the trial's seed, its settle in a world of its own), replicates the scene as one
world per trial (:class:`~clothlab.platform.batch.ClothBatch`), and runs each trial's own code —
setup hold, strategy, recording, judging, pictures — on its world's view in a thread of its own
(:func:`~clothlab.platform.batch.run_lockstep`). The physics of all worlds advance together; the
metrics are computed by the same code from the same kind of recording, so a batched trial's
result is one sample of the same distribution as a sequential one with that seed (not the same
bits: the batch's colour order and float32 rounding differ, see docs/performance.md).

Each trial writes its own folder, ``result.json`` last, as a sequential trial does; a trial that
raises is reported after its group finishes, and the trials that finished stay on disk.

Groups can also run at once, one group per job of an executor (``--batch N --workers W``, or Ray):
each job runs its batch in a process of its own (:func:`run_group_packed`) and sends its trials'
folders back, and the driver puts them in place as it does for unbatched jobs. One interpreter
runs every world's Python (control, IK, sensors, force solves) of a batch one world after
another; ``W`` groups spread that work over ``W`` processes, which share the GPU.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from functools import partial
from pathlib import Path

import numpy as np

__all__ = ["run_batched", "run_group_packed"]


def _drive(cfg, prep, out: Path, view):
    from clothlab.protocols.runner import run_prepared

    return run_prepared(cfg, prep, view, out)


def _run_group(cfg, out: Path, group: Sequence[int], device: str | None) -> list:
    """One group as one batch, in this process; each trial's result or the error it raised."""
    from dataclasses import replace

    from clothlab.platform.batch import ClothBatch, run_lockstep
    from clothlab.protocols.runner import prepare_trial

    preps = [prepare_trial(cfg, k) for k in group]
    scene = preps[0].scene if device is None else replace(preps[0].scene, device=device)
    worlds = ClothBatch(scene, preps[0].mesh, np.stack([p.positions for p in preps]))
    return run_lockstep(worlds, [partial(_drive, cfg, p, out) for p in preps])


def _described(trial: int, error: Exception) -> str:
    """A failed trial's error as text: its number, type, message and traceback."""
    import traceback

    trace = "".join(traceback.format_exception(error)).rstrip()
    return f"trial {trial} failed: {type(error).__name__}: {error}\n{trace}"


def run_group_packed(cfg, device: str | None, group: Sequence[int]) -> tuple[dict, str | None]:
    """Run one group in a temporary folder (an executor's job); its trials' folders, packed.

    Returns:
        ``{trial: {relative path: bytes}}`` for every trial that finished, and the first error
        of one that did not, as text with its traceback (or ``None``): any exception can be
        described, not every one survives the trip back to the driver (pickling);
        :func:`~clothlab.protocols.runner.unpack_trial` writes each folder.
    """
    import tempfile

    from clothlab.platform.packed import pack_folder
    from clothlab.protocols.runner import trial_dir

    with tempfile.TemporaryDirectory(prefix="clothlab-group-") as tmp:
        results = _run_group(cfg, Path(tmp), group, device)
        done = [k for k, r in zip(group, results, strict=True) if not isinstance(r, Exception)]
        errors = [_described(k, r) for k, r in zip(group, results, strict=True)
                  if isinstance(r, Exception)]  # fmt: skip
        packed = {k: pack_folder(trial_dir(Path(tmp), k)) for k in done}
    return packed, (errors[0] if errors else None)


def run_batched(cfg, out: Path, trials: Sequence[int], batch: int, device: str | None = None,
                on_done: Callable[[int], None] | None = None, pool=None) -> None:  # fmt: skip
    """Run ``trials`` of ``cfg`` in groups of ``batch`` worlds.

    Args:
        cfg: The run (:class:`~clothlab.protocols.runner.RunCfg`).
        out: The run folder.
        trials: Trial numbers to run.
        batch: Worlds per group.
        device: Warp device of the batch (default: the scene's).
        on_done: Called with each trial number as its folder is complete.
        pool: An executor (:mod:`clothlab.platform.executors`) to run the groups as its jobs,
            at once; ``None``: one group after another in this process, writing into ``out``.

    Raises:
        Exception: In this process, the first error of a trial that failed, as it was raised
            (after its group finished).
        SimulationError: With a pool, the first trial that failed, its error and traceback in
            the message (after every group ran; the finished trials are in place).
    """
    groups = [tuple(trials[g : g + batch]) for g in range(0, len(trials), batch)]
    first_error = None
    if pool is None:
        for group in groups:
            results = _run_group(cfg, out, group, device)
            for k, result in zip(group, results, strict=True):
                if isinstance(result, Exception):
                    first_error = first_error or result
                elif on_done:
                    on_done(k)
    else:
        from clothlab.errors import SimulationError
        from clothlab.protocols.runner import unpack_trial

        with pool:
            for _, (packed, error) in pool.map_unordered(
                partial(run_group_packed, cfg, device), groups
            ):
                if error is not None and first_error is None:
                    first_error = SimulationError(
                        f"{error}\n(in a worker; the run's finished trials are kept: run it "
                        "again to retry the others)"
                    )
                for k, files in sorted(packed.items()):
                    unpack_trial(out, k, files)
                    if on_done:
                        on_done(k)
    if first_error is not None:
        raise first_error
