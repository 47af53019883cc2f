"""The Paper D pipeline on a tiny synthetic collection: report files, resuming, skipping."""

import json

import pytest
from synthetic_textile import synthetic_samples, write_collection

from clothlab.analysis import textile_report_steps
from clothlab.analysis.textile_report_run import (
    STEPS,
    TextileReportCfg,
    quick_cfg,
    run_textile_report,
)
from clothlab.errors import ConfigError, UnknownNameError

DATASETS = ("active-pull", "active-twist")


@pytest.fixture(scope="module")
def collection(tmp_path_factory):
    samples = synthetic_samples(per_class=2, reps=3)  # 8 samples, 24 rows per dataset
    return write_collection(tmp_path_factory.mktemp("coll"), samples)


def _cfg(**kw):
    return quick_cfg(**{"datasets": DATASETS, "svm_splits": 1, "cnn_splits": 1, "epochs": 2} | kw)


def _mtimes(out):
    return {p.relative_to(out).as_posix(): p.stat().st_mtime_ns for p in out.glob("parts/*/*")}


def _timings(out):
    return json.loads((out / "results.json").read_text())["provenance"]["timings"]


def test_report_files_results_and_rerun_skips_everything(collection, tmp_path):
    out = tmp_path / "r"
    md, html = run_textile_report(collection, out, _cfg(), progress=False)
    assert md.is_file() and html.is_file() and (out / "results.json").is_file()
    assert "Table D.1" in md.read_text() and "data:image/png;base64," in html.read_text()
    record = json.loads((out / "results.json").read_text())
    res = record["results"]
    assert {t["dataset"] for t in res["svm"]} == set(DATASETS)
    assert len(res["svm"][0]["rows"]) == 7  # Fx … Tz and all, as Table D.1
    assert len(res["cnn"]) == 4 and len(res["confusion"]) == 4 and len(res["tsne"]) == 4
    for entry in res["gradcam"]:
        assert not set(entry["held_out_samples"]) & set(entry["training_samples"])
        assert all((out / p).is_file() for p in entry["images"])
    assert record["trends"], "both targets and both actions give trend checks"
    prov = record["provenance"]
    assert prov["config"]["epochs"] == 2 and prov["seeds"]["cnn_weight_seeds"] == [0]
    assert prov["dataset_source"]["sample_count"] == 8 and prov["versions"]["packages"]
    assert _timings(out)["steps_run_now"] == len(DATASETS) * len(STEPS)

    before = _mtimes(out)
    assert len(before) == len(DATASETS) * len(STEPS)
    run_textile_report(collection, out, _cfg(), progress=False)
    assert _mtimes(out) == before
    assert _timings(out)["steps_reused"] == len(DATASETS) * len(STEPS)


def test_a_changed_setting_reruns_only_the_steps_it_affects(collection, tmp_path):
    out = tmp_path / "r"
    run_textile_report(collection, out, _cfg(datasets=("active-pull",)), progress=False)
    before = _mtimes(out)
    run_textile_report(collection, out, _cfg(datasets=("active-pull",), epochs=3), progress=False)
    after = _mtimes(out)
    changed = {k.split("/")[-1] for k in before if before[k] != after[k]}
    assert changed == {f"{kind}-{t}.json" for kind in ("cnn", "gradcam")
                       for t in ("material", "construction")}  # fmt: skip


def test_an_interrupted_run_resumes_where_it_stopped(collection, tmp_path, monkeypatch):
    out = tmp_path / "r"
    cfg = _cfg(datasets=("active-pull",))

    def boom(*_):
        raise ConfigError("interrupted")

    monkeypatch.setitem(textile_report_steps.STEP_FUNCTIONS, "tsne", boom)
    with pytest.raises(ConfigError, match="interrupted"):
        run_textile_report(collection, out, cfg, progress=False)
    assert len(_mtimes(out)) == len(STEPS) - 1 and not (out / "results.json").exists()
    monkeypatch.undo()
    run_textile_report(collection, out, cfg, progress=False)
    assert _timings(out)["steps_run_now"] == 1


def test_cfg_resolves_aliases_and_refuses_bad_values():
    cfg = TextileReportCfg(datasets=("D_active^pull", "pull"), svm_tables=("D^pull",))
    assert cfg.datasets == ("active-pull", "pull") and cfg.svm_tables == ("pull",)
    with pytest.raises(UnknownNameError, match="passive-twist"):
        TextileReportCfg(datasets=("active-push",))
    with pytest.raises(ConfigError, match="epochs"):
        TextileReportCfg(epochs=0)
    with pytest.raises(UnknownNameError, match="element"):
        TextileReportCfg(pooling="max")
    assert quick_cfg().quick and quick_cfg().epochs < TextileReportCfg().epochs
