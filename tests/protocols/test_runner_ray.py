"""The ray executor scores a sub-task exactly as the local one (a local Ray instance)."""

import json

import pytest

from clothlab.cli.main import main
from clothlab.protocols.runner import RESULT_FILE, trial_dir

pytestmark = pytest.mark.slow

RUN = ["protocol", "run", "towel", "--start", "pg2", "--object", "towel-small",
       "--strategy", "idle", "--trials", "2", "--quiet"]  # fmt: skip


def _stable(sheet):  # what the seeds determine: no wall times, provenance or worker count
    sheet = json.loads(json.dumps(sheet))
    for trial in sheet["trials"]:
        trial.pop("wall_time_s")
    sheet.pop("provenance")
    sheet["config"].pop("workers")
    return sheet


def _files(out, k):
    return sorted(p.name for p in trial_dir(out, k).iterdir())


def test_ray_and_local_runs_give_the_same_score_sheet(tmp_path):
    pytest.importorskip("ray")
    local, ray = tmp_path / "local", tmp_path / "ray"
    assert main([*RUN, "--out", str(local)]) == 0
    assert main([*RUN, "--executor", "ray", "--workers", "2", "--out", str(ray)]) == 0
    sheets = [json.loads((out / "score_sheet.json").read_text()) for out in (local, ray)]
    assert _stable(sheets[0]) == _stable(sheets[1])
    for k in (1, 2):
        results = [json.loads((trial_dir(o, k) / RESULT_FILE).read_text()) for o in (local, ray)]
        assert [r.pop("wall_time_s") >= 0 for r in results] == [True, True]
        assert results[0] == results[1]
        assert _files(local, k) == _files(ray, k)
    assert sorted(p.name for p in (ray / "trials").iterdir()) == ["trial_01", "trial_02"]
