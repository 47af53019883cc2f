"""Batched trials: same seeds, same metrics as sequential trials within a stated tolerance."""

from __future__ import annotations

import contextlib
import dataclasses
import json
from pathlib import Path

import pytest

from clothlab.errors import ConfigError, SimulationError
from clothlab.protocols.runner import RunCfg, run_subtask

#: A batched world's physics differs from its own world's by float32 rounding and VBD's colour
#: order; a held towel's mean wrist force then differs by a few per cent [-].
FORCE_AVG_RTOL = 0.10


def _results(folder, trials):
    return [json.loads((folder / "trials" / f"trial_{k:02d}" / "result.json").read_text())
            for k in range(1, trials + 1)]  # fmt: skip


@pytest.mark.slow
def test_batched_trials_score_as_sequential_ones(tmp_path):
    cfg = RunCfg("towel", "pg2", "towel-small", "idle", trials=2, preset="coarse")
    sequential = run_subtask(cfg, tmp_path / "seq")
    batched = run_subtask(cfg, tmp_path / "batch", batch=2)
    assert sequential.keys() == batched.keys()
    for a, b in zip(_results(tmp_path / "seq", 2), _results(tmp_path / "batch", 2), strict=True):
        assert a["seed"] == b["seed"] and a["sim_time_s"] == pytest.approx(b["sim_time_s"])
        sa, sb = a["segments"][0], b["segments"][0]
        assert sa["success"] == sb["success"] and sa["phases"] == sb["phases"]
        for arm in ("left", "right"):
            fa, fb = sa["forces"][arm], sb["forces"][arm]
            assert fb["avg_N"] == pytest.approx(fa["avg_N"], rel=FORCE_AVG_RTOL)
            assert fb["converged_fraction"] == pytest.approx(fa["converged_fraction"], abs=0.05)


def _without_wall_times(result):
    return {k: v for k, v in result.items() if "wall" not in k}


@pytest.mark.slow
def test_groups_in_worker_processes_score_as_groups_in_this_process(tmp_path):
    cfg = RunCfg("towel", "pg2", "towel-small", "idle", trials=4, preset="coarse")
    here = run_subtask(cfg, tmp_path / "here", batch=2)
    spread = run_subtask(dataclasses.replace(cfg, workers=2), tmp_path / "spread", batch=2)
    assert spread.keys() == here.keys()
    for a, b in zip(_results(tmp_path / "here", 4), _results(tmp_path / "spread", 4), strict=True):
        assert _without_wall_times(a) == _without_wall_times(b)  # the same batches, bit for bit


class _Unpicklable(Exception):
    """An error whose constructor differs from its args: pickling it back would fail."""

    def __init__(self, trial: int, why: str):
        super().__init__(f"trial {trial} {why}")


def _fake_group(cfg, out, group, device):
    """Write a result for each trial but trial 3, which fails (as a trial's error is returned);
    only into a folder of the job's own, never the run folder."""
    from clothlab.protocols.runner import trial_dir

    assert (Path(out) / "run.json").exists() is False and "clothlab-group-" in str(out)
    results = []
    for k in group:
        if k == 3:
            results.append(_Unpicklable(3, "fails"))
            continue
        trial_dir(out, k).mkdir(parents=True)
        (trial_dir(out, k) / "notes.txt").write_text(f"trial {k} on {device}")
        (trial_dir(out, k) / "result.json").write_text(json.dumps({"trial": k}))
        results.append({"trial": k})
    return results


def test_groups_as_executor_jobs_put_every_finished_trial_in_place(tmp_path, monkeypatch):
    from clothlab.platform.executors import LocalExecutor
    from clothlab.protocols import batched

    monkeypatch.setattr(batched, "_run_group", _fake_group)
    cfg = RunCfg("towel", "pg2", "towel-small", "idle", trials=5, preset="coarse")
    done = []
    with pytest.raises(SimulationError, match="trial 3 failed: _Unpicklable: trial 3 fails"):
        batched.run_batched(
            cfg, tmp_path, [1, 2, 3, 4, 5], 2, "cpu", done.append, pool=LocalExecutor(1)
        )  # fmt: skip  (after every group ran)
    assert sorted(done) == [1, 2, 4, 5]
    trials = sorted(p.name for p in (tmp_path / "trials").iterdir())
    assert trials == ["trial_01", "trial_02", "trial_04", "trial_05"]
    assert (tmp_path / "trials/trial_04/notes.txt").read_text() == "trial 4 on cpu"
    assert json.loads((tmp_path / "trials/trial_05/result.json").read_text()) == {"trial": 5}


def test_a_group_job_sends_a_failed_trial_back_as_text_with_its_traceback(monkeypatch):
    """Its exception might not survive pickling back to the driver; its description does."""
    import pickle

    from clothlab.protocols import batched

    monkeypatch.setattr(batched, "_run_group", _fake_group)
    cfg = RunCfg("towel", "pg2", "towel-small", "idle", trials=4)
    packed, error = pickle.loads(pickle.dumps(batched.run_group_packed(cfg, "cpu", (3, 4))))
    assert sorted(packed) == [4] and packed[4]["notes.txt"] == b"trial 4 on cpu"
    assert error.startswith("trial 3 failed: _Unpicklable: trial 3 fails")
    with pytest.raises(TypeError):  # what the exception itself would have done
        pickle.loads(pickle.dumps(_Unpicklable(3, "fails")))


@pytest.mark.parametrize(
    ("workers", "executor", "trials", "spread"),
    [(2, "local", 4, True), (2, "local", 2, False), (1, "local", 4, False), (1, "ray", 2, True)],
)
def test_groups_spread_over_the_executor_only_when_there_are_several(
    tmp_path, monkeypatch, workers, executor, trials, spread
):
    """--batch 2: with several workers and more trials than a group, or on Ray, each group is
    a job; otherwise the groups run here, one after another."""
    from clothlab.platform import executors
    from clothlab.protocols import batched

    seen = []
    monkeypatch.setattr(batched, "run_batched", lambda cfg, out, todo, batch, device, on_done,
                        pool: seen.append((list(todo), pool is not None)))  # fmt: skip
    monkeypatch.setattr(executors, "get_executor", lambda *a, **k: object())
    cfg = RunCfg("towel", "pg2", "towel-small", "idle", trials=trials, workers=workers)
    with contextlib.suppress(Exception):  # the report finds no trials: only the call counts
        run_subtask(cfg, tmp_path / "r", batch=2, executor=executor)
    assert seen == [(list(range(1, trials + 1)), spread)]


def test_batch_settings_are_checked_before_anything_is_written(tmp_path):
    with pytest.raises(ConfigError, match="batched trials"):
        run_subtask(RunCfg("towel", "pg2", "towel-small", "idle"), tmp_path / "b", device="cuda")
    with pytest.raises(ConfigError, match="batch"):
        run_subtask(RunCfg("towel", "pg2", "towel-small", "idle"), tmp_path / "c", batch=0)
    assert not any(tmp_path.iterdir())
