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
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from functools import partial
from pathlib import Path

import numpy as np

__all__ = ["run_batched"]


def _drive(cfg, prep, out: Path, view):
    from clothlab.protocols.runner import run_prepared

    return run_prepared(cfg, prep, view, out)


def run_batched(cfg, out: Path, trials: Sequence[int], batch: int, device: str | None = None,
                on_done: Callable[[int], None] | None = None) -> None:  # fmt: skip
    """Run ``trials`` of ``cfg`` in groups of ``batch`` worlds.

    Args:
        cfg: The run (:class:`~clothlab.protocols.runner.RunCfg`).
        out: The run folder.
        trials: Trial numbers to run.
        batch: Worlds per group.
        device: Warp device of the batch (default: the scene's).
        on_done: Called with each trial number as its folder is complete.

    Raises:
        ClothlabError: The first error of a trial that failed (after its group finished).
    """
    from dataclasses import replace

    from clothlab.platform.batch import ClothBatch, run_lockstep
    from clothlab.protocols.runner import prepare_trial

    first_error = None
    for g in range(0, len(trials), batch):
        group = list(trials[g : g + batch])
        preps = [prepare_trial(cfg, k) for k in group]
        scene = preps[0].scene if device is None else replace(preps[0].scene, device=device)
        worlds = ClothBatch(scene, preps[0].mesh, np.stack([p.positions for p in preps]))
        results = run_lockstep(worlds, [partial(_drive, cfg, p, out) for p in preps])
        for k, result in zip(group, results, strict=True):
            if isinstance(result, Exception):
                first_error = first_error or result
            elif on_done:
                on_done(k)
    if first_error is not None:
        raise first_error
