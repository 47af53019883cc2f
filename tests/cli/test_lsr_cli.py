"""``clothlab lsr …`` on a tiny stacking run (32 px, 40 tuples, 2 epochs): every command runs."""

import json

import pytest

from clothlab.cli.main import main


@pytest.fixture(scope="module")
def root(tmp_path_factory):
    return tmp_path_factory.mktemp("lsrcli")


@pytest.fixture(scope="module")
def data(root):
    argv = ["lsr", "dataset", "stacking", "--variant", "hard", "--pairs", "40",
            "--image-size", "32", "--seed", "1", "--out", str(root / "data")]  # fmt: skip
    assert main(argv) == 0
    return root / "data"


@pytest.fixture(scope="module")
def run(root, data):
    out = root / "run"
    argv = ["lsr", "train", str(data), "--model", "vae", "--latent", "8", "--epochs", "2",
            "--width", "4", "--batch-size", "16", "--quiet", "--out", str(out)]  # fmt: skip
    assert main(argv) == 0
    argv = ["lsr", "build", str(out), "--c-max", "12", "--tau-range", "0,50",
            "--strategy", "exhaustive", "--apn-epochs", "10"]  # fmt: skip
    assert main(argv) == 0
    return out


@pytest.fixture(scope="module")
def images(root):
    for name, state in (("s", "012|3|-"), ("g", "0|1|23")):
        argv = ["lsr", "render", state, "--variant", "hard", "--image-size", "32",
                "--out", str(root / f"{name}.png")]  # fmt: skip
        assert main(argv) == 0
    return root / "s.png", root / "g.png"


def test_dataset_writes_the_folder(data, capsys):
    manifest = json.loads((data / "manifest.json").read_text())
    assert manifest["task"] == "stacking-hard" and manifest["n_pairs"] == 40
    assert manifest["image_shape"] == [32, 32, 3] and manifest["n_no_action"] == 14


def test_train_and_build_write_the_run(run, capsys):
    info = json.loads((run / "model.json").read_text())
    assert info["finished"] and info["cfg"]["model"]["latent_dim"] == 8
    build = json.loads((run / "build.json").read_text())
    assert build["search"]["c_max"] == 12 and build["search"]["upper"] == 50.0
    assert (run / "roadmap.json").is_file() and (run / "apn" / "apn.pt").is_file()
    assert build["roadmap_cfg"]["directed"] is False


def test_build_with_a_given_tau_and_directed(run, tmp_path, capsys):
    assert main(["lsr", "build", str(run), "--tau", "0", "--directed", "--apn-epochs", "2"]) == 0
    build = json.loads((run / "build.json").read_text())
    assert build["tau"] == 0.0 and build["tau_source"] == "given" and build["evaluations"] == []
    assert build["roadmap_cfg"]["directed"] is True
    assert "τ = 0" in capsys.readouterr().out
    argv = ["lsr", "build", str(run), "--c-max", "12", "--tau-range", "0,50",
            "--strategy", "exhaustive", "--apn-epochs", "10"]  # fmt: skip
    assert main(argv) == 0  # back to the fixture's roadmap


def test_plan_writes_strips(run, images, root, capsys):
    argv = ["lsr", "plan", str(run), "--start", str(images[0]), "--goal", str(images[1]),
            "--out", str(root / "plan")]  # fmt: skip
    rc = main(argv)
    rec = json.loads((root / "plan" / "plan.json").read_text())
    assert rc == (0 if rec["found"] else 1)
    assert all((root / "plan" / p["image"]).is_file() for p in rec["paths"])
    assert rec["start"]["state"] == "012|3|-"


def test_eval_writes_json_and_markdown(run, capsys):
    argv = ["lsr", "eval", str(run), "--pairs", "15", "--holdout-pairs", "8", "--ood", "4"]
    assert main(argv) == 0
    rec = json.loads((run / "eval.json").read_text())
    assert rec["task"] == "stacking-hard" and rec["report"]["paths"]["n_pairs"] == 15
    assert "92.1 ± 2.9" in (run / "eval.md").read_text()
    assert "% any" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["lsr", "fold", "RUN", "--goals", "TL+XX", "--out", "o"], "a folding state is"),
        (["lsr", "dataset", "folding", "--pairs", "1", "--out", "d"], "n_pairs must be >= 2"),
        (["lsr", "dataset", "folding", "--steps", "0", "--out", "d"], "steps per episode"),
        (["lsr", "train", "no-such-dir", "--out", "x"], "no manifest.json"),
        (["lsr", "render", "0123|-|-", "--out", "x.png"], "at most 3"),
        (["lsr", "build", "no-such-run"], "model.json"),
    ],
)
def test_bad_input_exits_2_with_a_message(argv, needle, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    assert needle in capsys.readouterr().err


def test_fold_refuses_a_stacking_run(run, tmp_path, capsys):
    assert main(["lsr", "fold", str(run), "--goals", "TL", "--out", str(tmp_path / "f")]) == 2
    assert "lsr dataset folding" in capsys.readouterr().err


def test_bad_tau_range_and_unbuilt_plan_exit_2(run, root, images, tmp_path, capsys):
    assert main(["lsr", "build", str(run), "--tau-range", "3"]) == 2
    assert "LO,HI" in capsys.readouterr().err
    assert main(["lsr", "build", str(run), "--tau", "1", "--c-max", "2"]) == 2
    assert "either --tau" in capsys.readouterr().err
    argv = ["lsr", "train", str(root / "data"), "--epochs", "1", "--width", "4", "--quiet",
            "--beta", "0.125", "--gamma", "6.25", "--out", str(tmp_path / "r")]  # fmt: skip
    assert main(argv) == 0
    cfg = json.loads((tmp_path / "r" / "model.json").read_text())["cfg"]
    assert (cfg["beta_max"], cfg["gamma"]) == (0.125, 6.25)  # the weights reach the training
    argv = ["lsr", "plan", str(tmp_path / "r"), "--start", str(images[0]),
            "--goal", str(images[1]), "--out", str(tmp_path / "p")]  # fmt: skip
    assert main(argv) == 2
    assert "lsr build" in capsys.readouterr().err


def test_dataset_lighting_settings_reach_the_hard_renderer(tmp_path, capsys):
    import numpy as np

    from clothlab.analysis.lsr.data import load_pair_dataset

    base = ["lsr", "dataset", "stacking", "--variant", "hard", "--pairs", "6", "--image-size",
            "32", "--seed", "4"]  # fmt: skip
    assert main([*base, "--out", str(tmp_path / "d")]) == 0
    argv = [*base, "--light-gain", "1,1", "--light-gradient", "0", "--light-tint", "0",
            "--out", str(tmp_path / "flat")]  # fmt: skip
    assert main(argv) == 0
    meta = json.loads((tmp_path / "flat" / "manifest.json").read_text())["meta"]["cfg"]["render"]
    assert (meta["gain_range"], meta["gradient_max"], meta["tint"]) == ([1.0, 1.0], 0.0, 0.0)
    lit, flat = (load_pair_dataset(tmp_path / n).images for n in ("d", "flat"))
    assert lit.shape == flat.shape and not np.array_equal(lit, flat)  # the light changed them
    bad = ["lsr", "dataset", "stacking", "--pairs", "6", "--light-tint", "0", "--out",
           str(tmp_path / "n")]  # fmt: skip
    assert main(bad) == 2
    assert "hard variant only" in capsys.readouterr().err
    assert main([*base, "--light-gain", "1", "--out", str(tmp_path / "b")]) == 2
    assert "--light-gain takes LO,HI" in capsys.readouterr().err


def test_train_offers_exactly_the_registered_recipes_and_presets():
    import argparse

    from clothlab.analysis.lsr.losses import RECIPE_PRESETS, TRAIN_RECIPES
    from clothlab.analysis.lsr.models import PRESETS
    from clothlab.cli.lsr import _register_train

    group = argparse.ArgumentParser().add_subparsers()
    _register_train(group)
    train = group.choices["train"]
    choices = {a.dest: a.choices for a in train._actions if a.choices}
    assert set(choices["recipe"]) == set(TRAIN_RECIPES) == set(RECIPE_PRESETS)
    assert set(choices["preset"]) == set(PRESETS)


def test_train_with_the_authors_recipe(run, root, tmp_path, capsys):
    argv = ["lsr", "train", str(root / "data"), "--recipe", "authors", "--epochs", "1",
            "--quiet", "--out", str(tmp_path / "bad")]  # fmt: skip
    assert main(argv) == 2  # the 32 px set is too small for the authors' network
    assert "multiple of 128" in capsys.readouterr().err
    argv = ["lsr", "train", str(root / "data"), "--recipe", "authors", "--width", "8",
            "--quiet", "--out", str(tmp_path / "w")]  # fmt: skip
    assert main(argv) == 2  # their network has no width to set
    assert "fixed" in capsys.readouterr().err
    data = tmp_path / "d128"
    assert main(["lsr", "dataset", "stacking", "--pairs", "4", "--image-size", "128",
                 "--out", str(data)]) == 0  # fmt: skip
    argv = ["lsr", "train", str(data), "--recipe", "authors", "--epochs", "1", "--batch-size",
            "4", "--quiet", "--out", str(tmp_path / "r")]  # fmt: skip
    assert main(argv) == 0
    assert "authors recipe, authors preset" in capsys.readouterr().out
    cfg = json.loads((tmp_path / "r" / "model.json").read_text())["cfg"]
    assert cfg["model"]["arch"] == "tiny" and cfg["action_latent"] == "sample"
    assert cfg["recon_weight"] == 0.5 and cfg["lr_steps"] == [[20, 1e-4], [300, 1e-5]]
    argv = ["lsr", "train", str(data), "--recipe", "authors", "--action-latent", "mean",
            "--epochs", "1", "--batch-size", "4", "--quiet",
            "--out", str(tmp_path / "m")]  # fmt: skip
    assert main(argv) == 0
    cfg = json.loads((tmp_path / "m" / "model.json").read_text())["cfg"]
    assert cfg["action_latent"] == "mean" and cfg["recon_weight"] == 0.5  # one choice changed


@pytest.mark.parametrize(
    "cmd", ["dataset stacking", "dataset folding", "train", "build", "plan", "eval", "fold"]
)
def test_help_lists_defaults(cmd, capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["lsr", *cmd.split(), "--help"])
    assert exit_.value.code == 0
    out = capsys.readouterr().out
    assert "usage: clothlab lsr" in out
    if cmd in ("dataset stacking", "dataset folding", "train", "eval", "fold"):
        assert "default" in out


def test_train_paper_e_siamese_models(data, tmp_path, capsys):
    data = str(data)
    argv = ["lsr", "train", data, "--model", "siamese", "--preset", "shallow", "--objective",
            "ntxent", "--temperature", "0.2", "--epochs", "1", "--quiet",
            "--out", str(tmp_path / "ce")]  # fmt: skip
    assert main(argv) == 0
    assert "siamese (clothlab recipe, shallow preset" in capsys.readouterr().out
    cfg = json.loads((tmp_path / "ce" / "model.json").read_text())["cfg"]
    assert (cfg["objective"], cfg["temperature"], cfg["model"]["arch"]) == ("ntxent", 0.2,
                                                                            "shallow")  # fmt: skip
    argv = ["lsr", "train", data, "--model", "siamese", "--preset", "shallow", "--dm-fixed",
            "0.5", "--epochs", "1", "--quiet", "--out", str(tmp_path / "pc")]  # fmt: skip
    assert main(argv) == 0
    hist = json.loads((tmp_path / "pc" / "model.json").read_text())["history"]
    assert [h["dm"] for h in hist] == [0.5]  # held, not grown from 0
    for bad, needle in ((["--objective", "ntxent"], "encoder alone"),  # a VAE
                        (["--model", "vae", "--preset", "shallow"], "no decoder"),
                        (["--dm-fixed", "0"], "fixed d_m must be > 0")):  # fmt: skip
        assert main(["lsr", "train", data, *bad, "--quiet", "--out", str(tmp_path / "x")]) == 2
        assert needle in capsys.readouterr().err
