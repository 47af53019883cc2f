"""The ``lsr`` job functions end to end on a tiny stacking run (32 px, 3 epochs, CPU)."""

import json

import numpy as np
import pytest

from clothlab.analysis.lsr.jobs import (
    TASK_DEFAULTS,
    dataset_stacking_job,
    format_state,
    parse_state,
    render_job,
    task_defaults,
    train_job,
)
from clothlab.analysis.lsr.jobs_build import build_job
from clothlab.analysis.lsr.jobs_eval import eval_job
from clothlab.analysis.lsr.jobs_plan import draw_strip, plan_job
from clothlab.analysis.lsr.jobs_run import open_run, read_image
from clothlab.analysis.lsr.roadmap import LatentRoadmap
from clothlab.analysis.lsr.stacking import all_states
from clothlab.errors import ConfigError

TINY = {"epochs": 3, "width": 4, "batch_size": 16, "progress": False}
BUILD = {"c_max": 15, "tau_range": (0.0, 50.0), "strategy": "exhaustive", "apn_epochs": 20}


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    root = tmp_path_factory.mktemp("lsrjobs")
    dataset_stacking_job(root / "data", n_pairs=60, image_size=32, seed=3)
    train_job(root / "data", root / "run", **TINY)
    build_job(root / "run", **BUILD)
    return root


def test_dataset_train_build_write_their_files(run):
    assert {p.name for p in (run / "data").iterdir()} == {"manifest.json", "pairs.jsonl", "images"}
    names = {p.name for p in (run / "run").iterdir()}
    assert names >= {"model.json", "model.pt", "last.pt", "roadmap.json", "apn", "build.json"}
    assert {p.name for p in (run / "run" / "apn").iterdir()} == {"apn.json", "apn.pt"}
    build = json.loads((run / "run" / "build.json").read_text())
    assert build["tau_source"] == "Algorithm 3" and build["search"]["c_max"] == 15
    assert build["evaluations"] and build["n_components"] <= 15
    assert build["roadmap_cfg"]["directed"] is False  # stacking default
    assert build["n_nodes"] >= 1 and build["apn"]["n_action_pairs"] > 0


def test_open_run_skips_the_images_unless_needed(run):
    light = open_run(run / "run")
    assert light.data.images.shape == (0, 32, 32, 3) and len(light.data) == 60
    assert open_run(run / "run", images=True).data.images.shape == (120, 32, 32, 3)


def test_train_scales_paper_bs_weights_to_the_image_size(run):
    cfg = json.loads((run / "run" / "model.json").read_text())["cfg"]
    assert (cfg["beta_max"], cfg["gamma"]) == (2.0 / 64, 100.0 / 64)  # 32 px: (32/256)^2


def test_train_again_resumes_the_finished_run(run):
    before = json.loads((run / "run" / "model.json").read_text())["history"]
    summary = train_job(run / "data", run / "run", **TINY)
    assert json.loads((run / "run" / "model.json").read_text())["history"] == before
    assert "3 epochs" in summary.text


def test_plan_writes_strips_and_plan_json(run):
    render_job("01|2|3", run / "s.png", image_size=32)
    render_job("0|12|3", run / "g.png", image_size=32, seed=1)
    summary = plan_job(run / "run", run / "s.png", run / "g.png", run / "plan")
    rec = json.loads((run / "plan" / "plan.json").read_text())
    assert summary.ok and rec["found"] and rec["n_paths"] == rec["n_drawn"] >= 1
    assert rec["start"]["state"] == "01|2|3" and rec["goal"]["state"] == "0|12|3"
    for path in rec["paths"]:
        assert (run / "plan" / path["image"]).is_file()
        assert len(path["actions"]) == len(path["nodes"]) - 1 == len(path["steps"])
        assert all(0 <= v <= 2 for u in path["actions"] for v in u)
        assert len(path["states"]) == len(path["nodes"])


def test_eval_writes_json_and_markdown_beside_the_paper(run):
    summary = eval_job(run / "run", n_pairs=20, holdout_pairs=10, n_ood=5)
    rec = json.loads((run / "run" / "eval.json").read_text())
    paths = rec["report"]["paths"]
    assert paths["n_pairs"] == 20 and 0 <= paths["pct_all"] <= paths["pct_any"] <= 100
    assert rec["holdout"] == {"source": "rendered", "n_pairs": 10, "seed": 4, "n_images": 20}
    assert (
        rec["report"]["n_nodes"] == json.loads((run / "run" / "build.json").read_text())["n_nodes"]
    )
    assert 0 <= rec["report"]["covered_in"] <= 1 and 0 <= rec["report"]["covered_out"] <= 1
    md = (run / "run" / "eval.md").read_text()
    assert "100.0 ± 0" in md and "% any" in md and "% any" in summary.text


def test_eval_uses_a_given_holdout_folder(run):
    dataset_stacking_job(run / "hold", n_pairs=8, image_size=32, seed=9)
    eval_job(run / "run", holdout=run / "hold", n_pairs=5, n_ood=0)
    rec = json.loads((run / "run" / "eval.json").read_text())
    assert rec["holdout"]["source"] == str(run / "hold") and rec["report"]["covered_out"] is None
    dataset_stacking_job(run / "hold64", n_pairs=2, image_size=64)
    with pytest.raises(ConfigError, match="64 px"):
        eval_job(run / "run", holdout=run / "hold64", n_pairs=5, n_ood=0)


def test_build_refuses_tau_with_search_settings(run):
    with pytest.raises(ConfigError, match="either --tau"):
        build_job(run / "run", tau=1.0, c_max=3)


def test_siamese_run_plans_with_training_images(run, tmp_path):
    train_job(run / "data", tmp_path / "siam", kind="siamese", **TINY)
    build_job(tmp_path / "siam", tau=0.0, apn_epochs=5)
    opened = open_run(tmp_path / "siam")
    assert not opened.has_decoder
    render_job("01|2|3", tmp_path / "s.png", image_size=32)  # its own: no other test's file
    render_job("0|12|3", tmp_path / "g.png", image_size=32)
    plan_job(tmp_path / "siam", tmp_path / "s.png", tmp_path / "g.png", tmp_path / "plan")
    rec = json.loads((tmp_path / "plan" / "plan.json").read_text())
    assert rec["paths"] == [] or (tmp_path / "plan" / rec["paths"][0]["image"]).is_file()
    # the representative of node 0 is a training point, so its "decoded" image is that image
    rm = LatentRoadmap.from_json((tmp_path / "siam" / "roadmap.json").read_text())
    rep = rm.representatives[0]
    shown = opened.decoder(rm)(rm.node_z[:1])[0]
    assert np.array_equal(shown, opened.point_images(np.array([rep]))[0])


def test_state_text_round_trips_and_refuses_bad_states():
    for s in all_states()[::17]:
        assert parse_state(format_state(s)) == s
    assert parse_state("012/-/3") == ((0, 1, 2), (), (3,))
    with pytest.raises(ConfigError, match="three columns"):
        parse_state("01|23")
    with pytest.raises(ConfigError, match="exactly once"):
        parse_state("00|1|2")


def test_read_image_resizes_and_refuses(tmp_path):
    render_job("0|1|23", tmp_path / "a.png", image_size=64)
    assert read_image(tmp_path / "a.png", 32).shape == (32, 32, 3)
    with pytest.raises(ConfigError, match="cannot read"):
        read_image(tmp_path / "missing.png", 32)


def test_strip_draws_the_stacking_action():
    tile = np.full((32, 32, 3), 200, np.uint8)
    strip = draw_strip(
        [(tile, "a", ""), (tile, "b", "")], [(np.array([0, 0, 0, 2]), "1: move")], stacking=True
    )
    red = (strip[..., 0] > 180) & (strip[..., 1] < 80) & (strip[..., 2] < 80)
    assert strip.shape[1] == 2 * 128 + 3 * 8 and red[:, : 8 + 128].sum() > 50
    assert red[:, 8 + 128 :].sum() == 0


def test_task_defaults_train_the_folding_apn_longer_than_paper_b_stacking():
    for task, defaults in TASK_DEFAULTS.items():
        assert set(defaults) == {"c_max", "tau_range", "directed", "apn_epochs"}, task
    assert task_defaults("stacking-normal")["apn_epochs"] == 500  # Paper B
    assert task_defaults("folding-towel-corners")["apn_epochs"] == 2000  # measured, docs/lsr.md
    assert task_defaults("something-else")["apn_epochs"] == 500


def test_the_eval_report_names_how_the_mapping_was_trained():
    from clothlab.analysis.lsr.jobs_eval import _objective

    assert _objective({"objective": "ntxent", "temperature": 0.2}, True).startswith(
        "trained with the NT-Xent loss"
    )
    assert _objective({"objective": "pairwise"}, True) == "action term on"
    assert _objective({}, False) == "action term off"  # a record from before the objectives
