"""``lsr dataset folding`` → train → build → ``lsr fold``, tiny (32 px, 2 epochs; ~1 min CPU).

The numbers of such a run mean nothing; the tests check that every file appears, that the
scores are computed from the simulator's true state, and that bad input is refused.
"""

import json

import numpy as np
import pytest

from clothlab.analysis.lsr.data import load_pair_dataset
from clothlab.analysis.lsr.folding import FoldTaskCfg, parse_fold_state
from clothlab.analysis.lsr.jobs import train_job
from clothlab.analysis.lsr.jobs_build import build_job
from clothlab.analysis.lsr.jobs_fold import (
    _no_plan,
    _one_step,
    dataset_folding_job,
    fold_job,
    node_states,
    read_action,
)
from clothlab.cli.main import main
from clothlab.errors import ConfigError


@pytest.fixture(scope="module")
def root(tmp_path_factory):
    root = tmp_path_factory.mktemp("lsrfold")
    argv = ["lsr", "dataset", "folding", "--pairs", "10", "--steps", "3", "--image-size", "32",
            "--quiet", "--out", str(root / "data")]  # fmt: skip
    assert main(argv) == 0
    train_job(root / "data", root / "run", latent=4, epochs=2, width=4, batch_size=16,
              progress=False)  # fmt: skip
    build_job(root / "run", c_max=10, tau_range=(0.0, 50.0), strategy="exhaustive",
              apn_epochs=10)  # fmt: skip
    return root


def test_the_dataset_holds_true_states_and_pixel_actions(root):
    data = load_pair_dataset(root / "data")
    m = data.manifest
    assert m["task"] == "folding-towel-corners" and m["n_pairs"] == 10
    assert m["n_no_action"] == round(10 * 0.37) and data.images.shape[1:] == (32, 32, 3)
    assert m["meta"]["counts"]["episodes"] >= 3
    for p in data.pairs:
        s1, s2 = parse_fold_state(p.s1), parse_fold_state(p.s2)
        if p.a:
            assert len(s1 ^ s2) == 1  # one corner changed
            assert len(p.u) == 5 and all(0 <= v <= 255 for v in p.u[:4]) and p.u[4] in (0, 1)
            assert p.u[4] == int(len(s2) < len(s1))  # unfolds pick the top layer
            # the pixels, read back through the camera, name the action the pair shows
            assert read_action(np.array(p.u, float), FoldTaskCfg()) == _one_step(p.s1, p.s2)
        else:
            assert s1 == s2 and p.u == ()


def test_an_existing_folder_is_kept(root):
    with pytest.raises(ConfigError, match="--overwrite"):
        dataset_folding_job(root / "data", n_pairs=4, quiet=True)


def test_fold_writes_scores_from_the_true_state(root, capsys):
    out = root / "fold"
    argv = ["lsr", "fold", str(root / "run"), "--goals", "TL", "--repeats", "1",
            "--max-actions", "2", "--quiet", "--out", str(out)]  # fmt: skip
    code = main(argv)
    rec = json.loads((out / "fold.json").read_text())
    run = rec["runs"][0]
    assert code == 0 and run["goal"] == "TL" and run["goal_picture_state"] == "TL"
    assert not run["skipped"] and run["goal_picture_attempts"] >= 1
    assert run["reason"] in ("goal", "no path", "max steps") and run["n_actions"] <= 2
    assert run["success"] == (run["final_state"] == "TL")
    for step in run["steps"]:
        assert step["correct"] == (step["after"] == step["planned_state"] != step["before"])
        assert step["area_ratio"] > 0
    t = rec["total"]
    assert t["runs"] == 1 and t["system_success_pct"] == 100.0 * run["success"]
    assert (out / run["image"]).is_file() and (out / "goal-TL-0.png").is_file()
    assert "system success" in (out / "fold.md").read_text()
    assert "system success" in capsys.readouterr().out


def test_node_labels_are_the_members_majority(root):
    from clothlab.analysis.lsr.jobs_build import load_built
    from clothlab.analysis.lsr.jobs_run import open_run

    roadmap, _ = load_built(root / "run")
    pairs = list(open_run(root / "run").data.pairs)
    labels = node_states(roadmap, pairs)
    assert len(labels) == roadmap.n_nodes
    point_states = [p.s1 for p in pairs] + [p.s2 for p in pairs]  # point i: z1 of pair i, N+i: z2
    for v, label in enumerate(labels):
        seen = [point_states[i] for i in roadmap.members(v)]
        assert seen.count(label) == max(seen.count(s) for s in set(seen))


def test_fold_refuses_bad_counts(root, tmp_path):
    with pytest.raises(ConfigError, match="at least 1"):
        fold_job(root / "run", tmp_path, repeats=0)


def test_task_cfg_round_trips_through_the_manifest(root):
    meta = load_pair_dataset(root / "data", verify=False, images=False).manifest["meta"]
    assert FoldTaskCfg(**meta["cfg"]["task"]) == FoldTaskCfg()
    assert np.isclose(meta["cfg"]["no_action_fraction"], 0.37)


def test_a_plan_never_made_is_right_only_in_the_goal_state():
    assert _no_plan("TL", "TL", "TL")["visual"] is True
    assert _no_plan("flat", "TL", "TL") == {"visual": False, "action": False, "path_states": ["TL"]}
    assert _no_plan("TL", "flat", "TL")["action"] is False


def test_goals_are_parsed_and_deduplicated(root, tmp_path):
    with pytest.raises(ConfigError, match="a folding state is"):
        fold_job(root / "run", tmp_path, goals="TL+QQ")
    out = tmp_path / "f"
    fold_job(root / "run", out, goals="tl,TL", repeats=1, max_actions=1, quiet=True)
    rec = json.loads((out / "fold.json").read_text())
    assert (
        list(rec["per_goal"]) == ["TL"] and rec["total"]["runs"] + rec["total"]["not_scored"] == 1
    )
