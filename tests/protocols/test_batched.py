"""Batched trials: same seeds, same metrics as sequential trials within a stated tolerance."""

from __future__ import annotations

import json

import pytest

from clothlab.errors import ConfigError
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


def test_batch_settings_are_checked_before_anything_is_written(tmp_path):
    cfg = RunCfg("towel", "pg2", "towel-small", "idle", trials=2, preset="coarse", workers=2)
    with pytest.raises(ConfigError, match="one worker"):
        run_subtask(cfg, tmp_path / "a", batch=2)
    with pytest.raises(ConfigError, match="batched trials"):
        run_subtask(RunCfg("towel", "pg2", "towel-small", "idle"), tmp_path / "b", device="cuda")
    with pytest.raises(ConfigError, match="batch"):
        run_subtask(RunCfg("towel", "pg2", "towel-small", "idle"), tmp_path / "c", batch=0)
    assert not any(tmp_path.iterdir())
