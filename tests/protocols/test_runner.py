"""The runner: resumable after interruption, seeded per trial, reports rebuilt from recordings."""

import dataclasses
import json

import pytest

from clothlab.cli.main import main
from clothlab.errors import ConfigError
from clothlab.protocols.runner import (
    PINCH,
    RESULT_FILE,
    RunCfg,
    patch_pinch,
    run_subtask,
    trial_dir,
)


def _cfg(trials, workers=1):
    return RunCfg(task="towel", start="pg2", object_name="towel-small", strategy="idle",
                  trials=trials, workers=workers)  # fmt: skip


def _stable(result):  # everything but the wall time is determined by the seed
    return {k: v for k, v in result.items() if k != "wall_time_s"}


@pytest.fixture(scope="module")
def interrupted_then_resumed(tmp_path_factory):
    out = tmp_path_factory.mktemp("run")

    def stop_after_two(done, total):
        if done == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_subtask(_cfg(5), out, progress=stop_after_two)
    first = {k: (trial_dir(out, k) / RESULT_FILE).stat().st_mtime_ns for k in (1, 2)}
    assert not (trial_dir(out, 3) / RESULT_FILE).exists()
    sheet = run_subtask(_cfg(5, workers=2), out)
    return out, first, sheet


def test_an_interrupted_run_resumes_and_finishes_without_redoing_trials(interrupted_then_resumed):
    out, first, sheet = interrupted_then_resumed
    assert [t["trial"] for t in sheet["trials"]] == [1, 2, 3, 4, 5]
    for k, mtime in first.items():  # finished trials were kept, not run again
        assert (trial_dir(out, k) / RESULT_FILE).stat().st_mtime_ns == mtime
    assert len(set(sheet["seeds"])) == 5
    for name in ("json", "csv", "md", "html", "xlsx"):
        assert (out / f"score_sheet.{name}").exists()
    folder = trial_dir(out, 3)
    for name in ("recording.h5", "video.mp4", "final.png", "grasps.png", "forces.png"):
        assert (folder / name).exists(), name


def test_the_same_seed_gives_the_same_trial(interrupted_then_resumed, tmp_path):
    _, _, sheet = interrupted_then_resumed
    again = run_subtask(_cfg(1), tmp_path)  # trial 1 alone, in another folder
    assert _stable(again["trials"][0]) == _stable(sheet["trials"][0])


def test_report_rebuilds_the_score_sheet_exactly_from_the_recordings(interrupted_then_resumed):
    out, _, _ = interrupted_then_resumed
    before = (out / "score_sheet.json").read_text()
    assert main(["protocol", "report", str(out)]) == 0
    assert json.loads((out / "score_sheet.json").read_text()) == json.loads(before)


def test_an_idle_strategy_fails_every_phase(interrupted_then_resumed):
    _, _, sheet = interrupted_then_resumed
    seg = sheet["summary"]["segments"][0]
    assert seg["success_rate"]["MAN"] == 0.0 and seg["time_s"]["mean"] is None


def test_a_run_folder_of_another_config_is_refused(interrupted_then_resumed):
    out, _, _ = interrupted_then_resumed
    other = RunCfg(task="towel", start="pg2", object_name="towel-big", strategy="idle", trials=1)
    with pytest.raises(ConfigError, match="another config"):
        run_subtask(other, out)


def test_bad_run_configs_are_refused_with_the_choices():
    with pytest.raises(ConfigError, match="pg2, pg1, ft, cr"):
        RunCfg(task="towel", start="fd", object_name="towel-small", strategy="idle")
    with pytest.raises(ConfigError, match="towel-big, towel-small"):
        RunCfg(task="towel", start="pg2", object_name="tablecloth", strategy="idle")
    with pytest.raises(ConfigError, match="cannot import"):
        RunCfg(task="towel", start="pg2", object_name="towel-small", strategy="nowhere:Nothing")
    with pytest.raises(ConfigError, match="does not attempt tablecloth fd; it attempts pg2"):
        RunCfg(task="tablecloth", start="fd", object_name="tablecloth",
               strategy="tablecloth-spread")  # fmt: skip
    with pytest.raises(ConfigError, match="does not do task 'towel'"):
        RunCfg(task="towel", start="pg2", object_name="towel-small", strategy="tablecloth-spread")


def test_a_run_collar_softens_the_trial_shirts_neckband():
    from clothlab.protocols.runner import DRESSING_COLLAR_N_M, run_cloth, trial_scene

    rib = RunCfg(task="dressing", start="pg2", object_name="hm-s", strategy="dressing",
                 head="sh")  # fmt: skip
    plain = dataclasses.replace(rib, collar_stretch_n_m=0)
    stiff = dataclasses.replace(rib, collar_stretch_n_m=500)
    assert rib.collar_stretch_n_m == DRESSING_COLLAR_N_M == 300.0  # Task 3's default: a rib band
    assert run_cloth(rib).collar_stretch_n_m == 300.0
    assert run_cloth(plain).collar_stretch_n_m is None  # 0: no band, body fabric
    assert run_cloth(stiff).collar_stretch_n_m == 500.0
    team = "panda-pair-dressing"
    assert trial_scene(rib, team).cloth == run_cloth(rib)
    # the head is made from the same ring: a softer collar changes no measure
    assert trial_scene(rib, team).head == trial_scene(plain, team).head
    assert rib.to_dict()["collar_stretch_n_m"] == 300.0
    with pytest.raises(ConfigError, match="collar stretch stiffness"):
        dataclasses.replace(rib, collar_stretch_n_m=-5)
    with pytest.raises(ConfigError, match="for the dressing task"):
        RunCfg(task="towel", start="pg2", object_name="towel-small", strategy="towel-fold",
               collar_stretch_n_m=300)  # fmt: skip


def test_the_dressing_layouts_lower_the_table_under_the_same_head_and_robots():
    """``pedestals`` (default): the table 13 cm lower, the crown and the robots' bases where
    ``table`` has them; every other task has no layout."""
    from clothlab.protocols.dressing_layout import DRESSING_BASE_Z_M, DRESSING_LAYOUTS
    from clothlab.protocols.runner import trial_scene
    from clothlab.robots.mjcf import get_team

    cfg = RunCfg(task="dressing", start="pg2", object_name="hm-s", strategy="dressing",
                 head="sh")  # fmt: skip
    assert cfg.layout == "pedestals"
    team = "panda-pair-dressing"
    scenes = {k: trial_scene(dataclasses.replace(cfg, layout=k), team) for k in DRESSING_LAYOUTS}
    low, flat = scenes["pedestals"], scenes["table"]
    assert flat.table.height_m == pytest.approx(0.73)
    assert low.table.height_m == pytest.approx(0.60)
    crown = {k: s.head.planes(s.table.height_m)["crown"] for k, s in scenes.items()}
    assert crown["pedestals"] == pytest.approx(crown["table"]) == pytest.approx(0.98)
    assert low.head.crown_height_m == pytest.approx(0.38)  # Paper C's crown above its table
    assert all(m.base_xyz_m[2] == DRESSING_BASE_Z_M for m in get_team(team).members)
    assert DRESSING_LAYOUTS["pedestals"].pedestal_height_m == pytest.approx(0.13)
    assert DRESSING_LAYOUTS["table"].pedestal_height_m == 0.0
    with pytest.raises(ConfigError, match="unknown dressing layout"):
        dataclasses.replace(cfg, layout="floor")
    with pytest.raises(ConfigError, match="for the dressing task"):
        RunCfg(task="towel", start="pg2", object_name="towel-small", strategy="towel-fold",
               layout="table")  # fmt: skip


def test_a_dressing_run_from_before_the_layouts_is_refused_and_other_tasks_resume(tmp_path):
    """A dressing run.json without ``layout`` ran the old defaults (table layout, no band, no
    floor steps): no setting of this code continues it. An old run of another task, without the
    Task 3 keys, still resumes."""
    import json

    from clothlab.protocols.runner import _check_run_file

    cfg = RunCfg(task="dressing", start="pg2", object_name="hm-s", strategy="dressing",
                 head="sh")  # fmt: skip
    old = {k: v for k, v in cfg.to_dict().items() if k != "layout"}
    old["collar_stretch_n_m"] = None  # what a run of that time wrote: no band
    (tmp_path / "run.json").write_text(json.dumps({"config": old}))
    for again in (cfg, dataclasses.replace(cfg, layout="table", collar_stretch_n_m=0)):
        with pytest.raises(ConfigError, match=r"before 2026-12-24.*git_revision"):
            _check_run_file(tmp_path, again, overwrite=False)
    _check_run_file(tmp_path, cfg, overwrite=True)  # --overwrite starts it afresh
    assert json.loads((tmp_path / "run.json").read_text())["config"]["layout"] == "pedestals"

    towel = RunCfg(task="towel", start="pg2", object_name="towel-small", strategy="towel-fold")
    old = {k: v for k, v in towel.to_dict().items()
           if k not in ("layout", "collar_stretch_n_m", "head", "tshirt_measures")}  # fmt: skip
    folder = tmp_path / "towel"
    folder.mkdir()
    (folder / "run.json").write_text(json.dumps({"config": old}))
    _check_run_file(folder, towel, overwrite=False)  # resumes: no error


def test_a_dressing_ft_run_settled_the_old_way_is_refused(tmp_path):
    """A dressing ft run.json without ``garment_settle`` had its flat shirt settled without
    self-contact (its panels inside each other): this code would mix the two starts. A run
    written now carries the key and resumes; an fd run (settled with self-contact all along)
    needs no such key (its ``pinch`` key is another check)."""
    import json

    from clothlab.protocols.runner import GARMENT_SETTLE, _check_run_file

    cfg = RunCfg(task="dressing", start="ft", object_name="hm-s", strategy="dressing",
                 head="sh")  # fmt: skip
    (tmp_path / "run.json").write_text(json.dumps({"config": cfg.to_dict()}))
    with pytest.raises(ConfigError, match=r"ft run from before 2026-12-24.*self-contact"):
        _check_run_file(tmp_path, cfg, overwrite=False)
    _check_run_file(tmp_path, cfg, overwrite=True)  # --overwrite starts it afresh ...
    assert GARMENT_SETTLE in json.loads((tmp_path / "run.json").read_text())
    _check_run_file(tmp_path, cfg, overwrite=False)  # ... and that run resumes
    fd = dataclasses.replace(cfg, start="fd")
    folder = tmp_path / "fd"
    folder.mkdir()
    (folder / "run.json").write_text(json.dumps({"config": fd.to_dict(), "seeds": {},
                                                 PINCH: "patch"}))  # fmt: skip
    _check_run_file(folder, fd, overwrite=False)  # resumes: no error


@pytest.mark.parametrize("start", ["pg1", "pg2", "ft"])
def test_a_dressing_run_of_single_vertex_pinches_is_refused(tmp_path, start):
    """Task 3's hands pinch a patch since 2026-12-24 evening: a run.json without ``pinch`` had
    single-vertex pinches (a shirt hung from one hand spun about it) and is not continued; a
    run written now carries the key and resumes; other tasks keep the pads' model."""
    import json

    from clothlab.protocols.runner import GARMENT_SETTLE, _check_run_file

    cfg = RunCfg(task="dressing", start=start, object_name="hm-s", strategy="dressing",
                 head="sh")  # fmt: skip
    (tmp_path / "run.json").write_text(json.dumps({"config": cfg.to_dict(), "seeds": {},
                                                   GARMENT_SETTLE: "self-contact"}))  # fmt: skip
    with pytest.raises(ConfigError, match="single vertices"):
        _check_run_file(tmp_path, cfg, overwrite=False)
    _check_run_file(tmp_path, cfg, overwrite=True)
    assert PINCH in json.loads((tmp_path / "run.json").read_text())
    _check_run_file(tmp_path, cfg, overwrite=False)


def test_every_task_names_its_pinch_and_a_run_of_another_pinch_is_refused(tmp_path):
    import json

    from clothlab.protocols.runner import _check_run_file
    from clothlab.protocols.tasks import PROTOCOLS

    assert {t: patch_pinch(t) for t in PROTOCOLS} == {t: t == "dressing" for t in PROTOCOLS}
    towel = RunCfg(task="towel", start="pg2", object_name="towel-small", strategy="towel-fold")
    (tmp_path / "run.json").write_text(json.dumps({"config": towel.to_dict(), PINCH: "patch"}))
    with pytest.raises(ConfigError, match="pinched as 'patch'"):
        _check_run_file(tmp_path, towel, overwrite=False)
    _check_run_file(tmp_path, towel, overwrite=True)
    assert json.loads((tmp_path / "run.json").read_text())[PINCH] == "pads"


def test_snapshots_every_s_are_stored_and_change_no_result(interrupted_then_resumed, tmp_path):
    import numpy as np

    from clothlab.platform.recording import read_recording

    out, _, sheet = interrupted_then_resumed
    plain = read_recording(trial_dir(out, 1) / "recording.h5")
    code = main(["protocol", "run", "towel", "--start", "pg2", "--object", "towel-small",
                 "--strategy", "idle", "--trials", "1", "--snapshot-every", "0.05", "--quiet",
                 "--out", str(tmp_path)])  # fmt: skip
    assert code == 0
    rec = read_recording(trial_dir(tmp_path, 1) / "recording.h5")
    again = json.loads((trial_dir(tmp_path, 1) / RESULT_FILE).read_text())
    assert _stable(again) == _stable(sheet["trials"][0])
    extra = np.setdiff1d(rec.snapshots_time_s, plain.snapshots_time_s)
    span = rec.meta["sim_time_s"]
    assert len(extra) >= round(span / 0.05) - 1 >= 3  # the idle trial lasts 0.2 s
    np.testing.assert_allclose(np.diff(extra), 0.05, atol=0.0021)  # to the frame (2 ms)
    assert np.all(np.diff(rec.snapshots_time_s) >= 0.0)
    np.testing.assert_array_equal(rec.final["positions"], plain.final["positions"])
    # not part of the run's identity: the folder resumes with another setting
    assert run_subtask(_cfg(1), tmp_path)["trials"][0]["trial"] == 1
    with pytest.raises(ConfigError, match="snapshot_every_s"):
        RunCfg(task="towel", start="pg2", object_name="towel-small", strategy="idle",
               snapshot_every_s=-1.0)  # fmt: skip


def test_only_runs_the_named_trials_and_another_call_fills_the_rest(interrupted_then_resumed,
                                                                   tmp_path):  # fmt: skip
    _, _, full = interrupted_then_resumed
    out = tmp_path / "shared"
    sheet = run_subtask(_cfg(3), out, only=[3])  # e.g. on another machine
    assert [t["trial"] for t in sheet["trials"]] == [3]
    assert not (trial_dir(out, 1) / RESULT_FILE).exists()
    assert _stable(sheet["trials"][0]) == _stable(full["trials"][2])  # trial 3's own seed
    args = ["protocol", "run", "towel", "--start", "pg2", "--object", "towel-small", "--strategy",
            "idle", "--trials", "3", "--only", "1,3", "--quiet", "--out", str(out)]  # fmt: skip
    assert main(args) == 0  # trial 3 is kept, trial 1 runs
    sheet = json.loads((out / "score_sheet.json").read_text())
    assert [t["trial"] for t in sheet["trials"]] == [1, 3]
    assert _stable(sheet["trials"][0]) == _stable(full["trials"][0])


@pytest.mark.parametrize("only", [[0], [4], []])
def test_only_refuses_trials_outside_the_run(only, tmp_path):
    with pytest.raises(ConfigError, match="not among the run's trials 1…3"):
        run_subtask(_cfg(3), tmp_path, only=only)
    assert not (tmp_path / "run.json").exists()  # refused before anything is written


def test_the_force_precision_is_checked_and_part_of_the_run(tmp_path):
    """A run from before the setting resumes on the float32 path it ran on, and only there."""
    import json

    from clothlab.platform.equilibrium import PRECISIONS
    from clothlab.protocols.runner import _check_run_file

    with pytest.raises(ConfigError, match="float32, float64"):
        RunCfg(task="towel", start="pg2", object_name="towel-small", strategy="idle",
               force_precision="float16")  # fmt: skip
    cfg = RunCfg(task="towel", start="pg2", object_name="towel-small", strategy="idle")
    assert cfg.force_precision == "float32" and PRECISIONS == ("float32", "float64")
    old = {k: v for k, v in cfg.to_dict().items() if k != "force_precision"}
    (tmp_path / "run.json").write_text(json.dumps({"config": old}))
    _check_run_file(tmp_path, cfg, overwrite=False)  # resumes: no error
    with pytest.raises(ConfigError, match="another config"):
        _check_run_file(tmp_path, dataclasses.replace(cfg, force_precision="float64"), False)


def test_a_trial_episode_solves_forces_on_the_runs_path(monkeypatch, tmp_path):
    from clothlab.protocols import runner, setup

    class Built(BaseException):
        """Raised once the episode is built: the rest of the trial is not needed."""

    seen = []
    real = setup.trial_episode

    def spy(*args, **kwargs):
        ep, _ = real(*args, **kwargs)
        seen.append(ep.equilibrium.cfg.precision)
        raise Built

    monkeypatch.setattr(setup, "trial_episode", spy)
    for precision in ("float64", "float32"):
        cfg = RunCfg(task="towel", start="pg2", object_name="towel-small", strategy="idle",
                     trials=1, force_precision=precision)  # fmt: skip
        with pytest.raises(Built):
            runner.run_trial(cfg, 1, tmp_path / precision)
    assert seen == ["float64", "float32"]
