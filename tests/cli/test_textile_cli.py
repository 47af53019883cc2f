"""``clothlab textile``: every subcommand runs."""

import json

import pytest

from clothlab.cli.main import main


def test_taxonomy_prints_both_trees(capsys):
    assert main(["textile", "taxonomy"]) == 0
    out = capsys.readouterr().out
    assert "fibre-material" in out and "production-method" in out and "jersey" in out


def test_taxonomy_json(capsys):
    import json

    assert main(["textile", "taxonomy", "--json"]) == 0
    assert "studied_classes" in json.loads(capsys.readouterr().out)


@pytest.fixture(scope="module")
def collected(tmp_path_factory):
    out = tmp_path_factory.mktemp("tq") / "c"
    assert main(["textile", "collect", "--quick", "--samples", "cotton-knitted", "--reps", "1",
                 "--out", str(out)]) == 0  # fmt: skip
    return out


def test_collect_quick_export_and_plot(collected, tmp_path, capsys):
    assert (collected / "samples" / "cotton-knitted-01.npz").is_file()
    for fmt, name in (("parquet", "t.parquet"), ("hdf5", "t.h5")):
        assert main(["textile", "export", str(collected), "--format", fmt,
                     "--out", str(tmp_path / name)]) == 0  # fmt: skip
        assert (tmp_path / name).stat().st_size > 0
    assert main(["textile", "plot", str(collected), "--out", str(tmp_path / "plots")]) == 0
    assert (tmp_path / "plots" / "twist-passive.png").is_file()


def test_collect_refuses_an_unknown_class(tmp_path, capsys):
    assert main(["textile", "collect", "--samples", "silk-satin", "--out", str(tmp_path)]) == 2
    assert "cotton-woven" in capsys.readouterr().err


def test_coarse_collects_the_chosen_samples_on_the_quick_strip(tmp_path):
    out = tmp_path / "pilot"
    assert main(["textile", "collect", "--coarse", "--samples", "wool-knitted-03", "--reps", "1",
                 "--no-can", "--out", str(out)]) == 0  # fmt: skip
    meta = json.loads((out / "collection.json").read_text())
    assert meta["experiment"]["cell_m"] == 0.04 and meta["experiment"]["solve_rate_hz"] == 20.0
    assert meta["experiment"]["regrasp_every"] == 5  # the protocol's, not --quick's
    assert [p.name for p in (out / "samples").iterdir()] == ["wool-knitted-03.npz"]
