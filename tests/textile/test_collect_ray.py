"""The ray executor collects exactly what the local one does (a local Ray instance)."""

import json

import numpy as np
import pytest

from clothlab.cli.main import main
from clothlab.textile.traces import load_collection

pytestmark = pytest.mark.slow

COLLECT = ["textile", "collect", "--quick", "--samples", "cotton-knitted", "--reps", "1"]


def _without_wall_times(value):
    if isinstance(value, dict):
        return {k: _without_wall_times(v) for k, v in value.items() if not k.startswith("wall_")}
    if isinstance(value, list):
        return [_without_wall_times(v) for v in value]
    return value


def test_ray_and_local_collections_are_the_same(tmp_path):
    pytest.importorskip("ray")
    local, ray = tmp_path / "local", tmp_path / "ray"
    assert main([*COLLECT, "--out", str(local)]) == 0
    assert main([*COLLECT, "--executor", "ray", "--workers", "2", "--out", str(ray)]) == 0
    summaries = [json.loads((out / "summary.json").read_text()) for out in (local, ray)]
    assert _without_wall_times(summaries[0]) == _without_wall_times(summaries[1])
    (meta_a, [a]), (meta_b, [b]) = load_collection(local), load_collection(ray)
    assert meta_a.experiment == meta_b.experiment
    assert a.sample_id == b.sample_id == "cotton-knitted-01"
    np.testing.assert_array_equal(a.pull, b.pull)
    np.testing.assert_array_equal(a.twist, b.twist)
    assert _without_wall_times(a.params) == _without_wall_times(b.params)
