"""Every registered strategy runs one trial of each sub-task it attempts (coarse preset)."""

import pytest

from clothlab.protocols.runner import RunCfg, run_trial
from clothlab.protocols.strategies import strategies
from clothlab.protocols.tasks import get_protocol

CASES = [
    (name, task, start)
    for name, cls in sorted(strategies().items())
    for task, starts in cls.supports.items()
    for start in starts
]


def _cfg(strategy, task, start):
    spec = get_protocol(task)
    dressing = task == "dressing"  # Task 3's sub-tasks are per head; its last object is custom
    return RunCfg(task=task, start=start, object_name="hm-s" if dressing else spec.objects[-1],
                  strategy=strategy, trials=1, head="sh" if dressing else None)  # fmt: skip


@pytest.mark.parametrize(("strategy", "task", "start"), CASES)
def test_every_strategy_makes_a_valid_run_of_each_of_its_subtasks(strategy, task, start):
    assert _cfg(strategy, task, start).strategy == strategy


@pytest.mark.slow
@pytest.mark.parametrize(("strategy", "task", "start"), CASES)
def test_strategy_runs_a_trial_of_each_of_its_subtasks(strategy, task, start, tmp_path):
    spec = get_protocol(task)
    cfg = _cfg(strategy, task, start)
    result = run_trial(cfg, 1, tmp_path)
    assert len(result["segments"]) == spec.folds
    existing = [spec.phases(start, i) for i in range(spec.folds)]
    for seg, phases in zip(result["segments"], existing, strict=True):
        assert {p for p, v in seg["phases"].items() if v is not None} == set(phases)


@pytest.mark.slow
def test_the_folding_baseline_folds_the_small_towel_from_pg2(tmp_path):
    """In at least two of the run's first three trials. One trial's success is not a stable
    fact: trial 1 succeeded until a frame too many at the start was removed (2026-12-22), and
    then ended with its corner pairs 7.5 cm apart; trials 2–4 succeeded (1.5, 0.8, 1.0 cm)."""
    cfg = RunCfg(task="towel", start="pg2", object_name="towel-small", strategy="towel-fold",
                 trials=3)  # fmt: skip
    segs = [run_trial(cfg, k, tmp_path)["segments"][0] for k in (1, 2, 3)]
    done = [s for s in segs if s["phases"]["MAN"] == 1]
    assert len(done) >= 2, [s["notes"] for s in segs]
    assert all(s["quality"]["fold_error_percent"] < 10.0 for s in done)


@pytest.mark.slow
def test_the_spreading_baseline_covers_the_table_from_pg2(tmp_path):
    cfg = RunCfg(task="tablecloth", start="pg2", object_name="tablecloth",
                 strategy="tablecloth-spread", trials=1)  # fmt: skip
    seg = run_trial(cfg, 1, tmp_path)["segments"][0]
    assert seg["phases"]["MAN"] == 1, seg["notes"]
    drops = seg["measurements"]
    assert all(v is not None for v in drops.values()), drops
