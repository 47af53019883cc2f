"""``clothlab train|explain|analyze|predict`` on a tiny synthetic collection: every command runs."""

import csv
import io
import json
import sys
from pathlib import Path

import pytest

from clothlab.cli.main import main

sys.path.insert(0, str(Path(__file__).parents[1] / "analysis"))
from synthetic_textile import synthetic_samples, write_collection


@pytest.fixture(scope="module")
def coll(tmp_path_factory):
    samples = synthetic_samples(per_class=2, reps=3)  # 8 samples × 3 reps, 150 samples a trace
    return write_collection(tmp_path_factory.mktemp("coll"), samples)


@pytest.fixture(scope="module")
def svm_model(coll, tmp_path_factory):
    out = tmp_path_factory.mktemp("svm") / "m"
    argv = ["train", "svm", str(coll), "--dataset", "D_active^pull", "--label", "material",
            "--signals", "Fz,Tz", "--splits", "2", "--out", str(out)]  # fmt: skip
    assert main(argv) == 0
    return out


@pytest.fixture(scope="module")
def cnn_model(coll, tmp_path_factory):
    out = tmp_path_factory.mktemp("cnn") / "m"
    argv = ["train", "cnn", str(coll), "--dataset", "active-pull", "--label", "construction",
            "--epochs", "2", "--splits", "1", "--out", str(out)]  # fmt: skip
    assert main(argv) == 0
    return out


def test_train_svm_writes_model_accuracy_and_confusion(svm_model, capsys):
    assert {p.name for p in svm_model.iterdir()} >= {
        "model.json", "svm.npz", "accuracy.json", "confusion.png"
    }  # fmt: skip
    acc = json.loads((svm_model / "accuracy.json").read_text())
    assert acc["classifier"] == "svm" and acc["signals"] == ["active.Fz", "active.Tz"]
    assert len(acc["accuracies"]) == 2 and acc["data"]["sample_count"] == 8
    assert json.loads((svm_model / "model.json").read_text())["training_samples"].__len__() == 8


def test_train_cnn_writes_model_accuracy_and_confusion(cnn_model, capsys):
    assert {p.name for p in cnn_model.iterdir()} >= {
        "model.json", "model.pt", "accuracy.json", "confusion.png"
    }  # fmt: skip
    acc = json.loads((cnn_model / "accuracy.json").read_text())
    assert acc["classifier"] == "cnn" and acc["classes"] == ["woven", "knitted"]


def test_explain_gradcam_caps_examples_and_spreads_them(cnn_model, coll, tmp_path, capsys):
    out = tmp_path / "gc"
    argv = ["explain", "gradcam", str(cnn_model), str(coll), "--max-examples", "3",
            "--out", str(out)]  # fmt: skip
    assert main(argv) == 0
    examples = sorted(p.name for p in (out / "examples").iterdir())
    assert len(examples) == 3 and {e.split("-")[0] for e in examples} == {"woven", "knitted"}
    assert (out / "class-woven.png").is_file() and (out / "class-knitted.png").is_file()
    imp = json.loads((out / "importance.json").read_text())
    assert imp["dataset"] == "active-pull" and imp["rows"] == 24 and len(imp["channels"]) == 6
    rows = list(csv.reader(io.StringIO((out / "importance.csv").read_text())))
    assert rows[0][:3] == ["class", "examples", "active.Fx"] and len(rows) == 3
    assert "Grad-CAM of 24 rows" in capsys.readouterr().out


def test_explain_gradcam_refuses_an_svm(svm_model, coll, tmp_path, capsys):
    assert main(["explain", "gradcam", str(svm_model), str(coll), "--out", str(tmp_path)]) == 2
    assert "train cnn" in capsys.readouterr().err


def test_analyze_tsne_on_an_export(coll, tmp_path, capsys):
    export = tmp_path / "t.parquet"
    assert main(["textile", "export", str(coll), "--out", str(export)]) == 0
    assert main(["analyze", "tsne", str(export), "--dataset", "twist", "--out", str(tmp_path)]) == 0
    for name in ("tsne-twist-construction.png", "tsne-twist-material.png", "tsne-twist.npz"):
        assert (tmp_path / name).is_file()


def test_predict_to_csv_stdout_and_on_one_sample(svm_model, cnn_model, coll, tmp_path, capsys):
    out = tmp_path / "p.csv"
    assert main(["predict", str(svm_model), str(coll), "--out", str(out)]) == 0
    rows = list(csv.DictReader(out.open()))
    assert len(rows) == 24 and rows[0]["true"] in ("wool", "polyester", "cotton")
    capsys.readouterr()
    sample = next((coll / "samples").glob("*.npz"))
    assert main(["predict", str(cnn_model), str(sample)]) == 0
    captured = capsys.readouterr()
    rows = list(csv.DictReader(io.StringIO(captured.out)))
    assert len(rows) == 3 and {"p_woven", "p_knitted"} <= set(rows[0])
    assert "3 rows of active-pull" in captured.err


def test_textile_report_quick(coll, tmp_path, capsys):
    out = tmp_path / "r"
    argv = ["analyze", "textile-report", str(coll), "--quick", "--datasets", "active-pull",
            "--splits", "1", "--epochs", "2", "--quiet", "--out", str(out)]  # fmt: skip
    assert main(argv) == 0
    for name in ("textile_report.md", "textile_report.html", "results.json"):
        assert (out / name).is_file()
    text = capsys.readouterr().out
    assert "trend construction-easier" in text and "textile_report.html" in text


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["train", "svm", "{coll}", "--dataset", "active-push", "--label", "material"],
         ["active-pull", "passive-twist"]),
        (["train", "cnn", "{missing}", "--dataset", "pull", "--label", "material"],
         ["does not exist"]),
        (["train", "svm", "{coll}", "--dataset", "pull", "--label", "material",
          "--signals", "Fq"], ["Fz"]),
        (["analyze", "tsne", "{coll}/samples", "--dataset", "pull"], ["collection.json"]),
        (["analyze", "textile-report", "{coll}", "--datasets", "pul", "--quick"], ["twist"]),
        (["predict", "{missing}", "{coll}"], ["model.json"]),
    ],
)  # fmt: skip
def test_bad_input_exits_2_with_a_clear_message(argv, words, coll, tmp_path, capsys):
    fill = {"coll": str(coll), "missing": str(tmp_path / "nowhere")}
    argv = [a.format(**fill) for a in argv] + ["--out", str(tmp_path / "o")]
    if argv[0] == "predict":
        argv = argv[:-2]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("clothlab: error:") and all(w in err for w in words), err
    assert not (tmp_path / "o").exists()
