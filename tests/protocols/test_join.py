"""Joining the folders of one run shared with ``--only`` (``clothlab protocol join``)."""

import json
import shutil

import pytest

from clothlab.cli.main import main
from clothlab.errors import ConfigError
from clothlab.protocols.join import join_runs
from clothlab.protocols.runner import RESULT_FILE, RUN_FILE, RunCfg, run_subtask, trial_dir


def _cfg():
    return RunCfg(task="towel", start="pg2", object_name="towel-small", strategy="idle",
                  trials=2)  # fmt: skip


@pytest.fixture(scope="module")
def parts(tmp_path_factory):
    """Trial 1 of a two-trial run in one folder, trial 2 in another (as two machines would)."""
    root = tmp_path_factory.mktemp("parts")
    run_subtask(_cfg(), root / "a", only=[1])
    run_subtask(_cfg(), root / "b", only=[2])
    return root / "a", root / "b"


def _result(folder, k):
    return json.loads((trial_dir(folder, k) / RESULT_FILE).read_text())


def test_join_copies_every_finished_trial_and_writes_the_sheet(parts, tmp_path, capsys):
    a, b = parts
    out = tmp_path / "joined"
    assert main(["protocol", "join", str(out), str(a), str(b)]) == 0
    assert "joined 2 trials" in capsys.readouterr().out
    sheet = json.loads((out / "score_sheet.json").read_text())
    assert [t["trial"] for t in sheet["trials"]] == [1, 2]
    assert _result(out, 1) == _result(a, 1) and _result(out, 2) == _result(b, 2)
    for name in ("recording.h5", "video.mp4", "final.png", "forces.png"):
        assert (trial_dir(out, 2) / name).exists(), name
    run = json.loads((out / RUN_FILE).read_text())
    assert run["config"]["trials"] == 2 and set(run["seeds"]) == {"1", "2"}
    assert [(j["from"], j["trials"]) for j in run["joined"]] == [
        (str(a.resolve()), [1]), (str(b.resolve()), [2])]  # fmt: skip
    # joining again takes nothing new and changes no trial, nor the run's record
    before = (trial_dir(out, 1) / RESULT_FILE).stat().st_mtime_ns
    _, taken = join_runs(out, [a, b])
    assert taken == {} and (trial_dir(out, 1) / RESULT_FILE).stat().st_mtime_ns == before
    assert json.loads((out / RUN_FILE).read_text()) == run
    # a join of a join keeps who ran what
    again = tmp_path / "again"
    join_runs(again, [out])
    (entry,) = json.loads((again / RUN_FILE).read_text())["joined"]
    assert entry["trials"] == [1, 2] and [j["trials"] for j in entry["joined"]] == [[1], [2]]


def test_join_adds_to_a_folder_of_the_same_run(parts, tmp_path):
    """Its finished trials stay; an unfinished trial folder (no result) is replaced."""
    a, b = parts
    out = tmp_path / "a-copy"
    shutil.copytree(a, out)
    trial_dir(out, 2).mkdir(parents=True)
    (trial_dir(out, 2) / "recording.h5").write_bytes(b"half a trial")
    sheet, taken = join_runs(out, [b])
    assert sorted(taken) == [2] and [t["trial"] for t in sheet["trials"]] == [1, 2]
    recording = trial_dir(out, 2) / "recording.h5"
    assert recording.read_bytes() == (trial_dir(b, 2) / "recording.h5").read_bytes()


def test_join_never_replaces_a_finished_trial_of_the_target(parts, tmp_path):
    a, b = parts
    out = tmp_path / "b-copy"
    shutil.copytree(b, out)
    path = trial_dir(out, 2) / RESULT_FILE
    path.write_text(json.dumps({**json.loads(path.read_text()), "sim_time_s": 9.0}))
    before = path.read_text()
    with pytest.raises(ConfigError, match="trial 2 has two different results"):
        join_runs(out, [a, b])
    assert path.read_text() == before and not trial_dir(out, 1).exists()


def _altered(src, dst, edit):
    shutil.copytree(src, dst)
    edit(dst)
    return dst


def _edit_run(change):
    def edit(folder):
        run = json.loads((folder / RUN_FILE).read_text())
        change(run)
        (folder / RUN_FILE).write_text(json.dumps(run))

    return edit


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda r: r["config"].update(start="pg1"), "start 'pg2' in a, 'pg1' in other"),
        (lambda r: r["config"].pop("preset"), "preset 'coarse' in a, None in other"),
        (lambda r: r.update(pinch="patch"), "pinch 'pads' in a, 'patch' in other"),
        (lambda r: r["seeds"].update({"1": 7}), "trial 1's seed"),
    ],
)
def test_join_refuses_another_run_and_writes_nothing(parts, tmp_path, change, message):
    a, b = parts
    other = _altered(b, tmp_path / "other", _edit_run(change))
    out = tmp_path / "joined"
    with pytest.raises(ConfigError, match=f"another run.*{message}"):
        join_runs(out, [a, b, other])  # the odd one out third
    assert not out.exists()


def test_join_refuses_a_run_it_cannot_score_before_writing(parts, tmp_path):
    a, _ = parts
    alien = _altered(a, tmp_path / "alien", _edit_run(lambda r: r["config"].update(
        strategy="nosuch.module:Strategy")))  # fmt: skip
    out = tmp_path / "joined"
    with pytest.raises(ConfigError, match="cannot import strategy"):
        join_runs(out, [alien])
    assert not out.exists()


def test_join_refuses_two_results_for_one_trial(parts, tmp_path):
    _, b = parts

    def other_result(folder):
        path = trial_dir(folder, 2) / RESULT_FILE
        result = json.loads(path.read_text())
        result["sim_time_s"] += 1.0
        path.write_text(json.dumps(result))

    rerun = _altered(b, tmp_path / "rerun", other_result)
    out = tmp_path / "joined"
    with pytest.raises(ConfigError, match="trial 2 has two different results"):
        join_runs(out, [b, rerun])
    assert not out.exists()
    # only the wall time differs: the same trial, taken once
    same = _altered(b, tmp_path / "same", lambda f: None)
    path = trial_dir(same, 2) / RESULT_FILE
    result = json.loads(path.read_text())
    path.write_text(json.dumps({**result, "wall_time_s": result["wall_time_s"] + 5.0}))
    assert sorted(join_runs(out, [b, same])[1]) == [2]


def test_join_refuses_a_target_that_is_not_a_run_and_no_sources(parts, tmp_path):
    a, _ = parts
    busy = tmp_path / "busy"
    busy.mkdir()
    (busy / "notes.txt").write_text("mine")
    with pytest.raises(ConfigError, match="neither empty nor a run folder"):
        join_runs(busy, [a])
    assert sorted(p.name for p in busy.iterdir()) == ["notes.txt"]
    with pytest.raises(ConfigError, match="at least one run folder"):
        join_runs(a, [a])
    with pytest.raises(ConfigError, match="a file, not a folder"):
        join_runs(busy / "notes.txt", [a])
    with pytest.raises(ConfigError, match="not a protocol run folder"):
        join_runs(tmp_path / "new", [busy])
