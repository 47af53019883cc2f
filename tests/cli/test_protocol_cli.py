"""``clothlab protocol``: list, run (the cheap idle strategy), errors."""

import argparse
import json

import pytest

from clothlab.cli.main import main


def test_protocol_list_names_tasks_and_strategies(capsys):
    assert main(["protocol", "list", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out["tasks"]) == {"tablecloth", "towel", "dressing"}
    assert {"towel-fold", "dressing", "idle"} <= set(out["strategies"])
    assert main(["protocol", "list"]) == 0
    assert "towel-fold" in capsys.readouterr().out


def test_protocol_run_writes_the_score_sheets(tmp_path, capsys):
    args = ["protocol", "run", "towel", "--start", "pg1", "--object", "towel-small",
            "--strategy", "idle", "--trials", "1", "--quiet", "--out", str(tmp_path)]  # fmt: skip
    assert main(args) == 0
    out = capsys.readouterr().out
    assert "score_sheet.html" in out and "GR2 0 %" in out
    sheet = json.loads((tmp_path / "score_sheet.json").read_text())
    assert sheet["start"] == "pg1" and sheet["trials"][0]["segments"][0]["phases"]["GR1"] is None
    # the run beside Paper C's rows: printed, then written as CSV
    assert main(["protocol", "compare", str(tmp_path)]) == 0
    table = capsys.readouterr().out.splitlines()
    assert table[0].startswith("| run | task | object | start |")
    assert f"| {tmp_path.name} | 2 | [st] | pg1 | idle | 1 | 1 |" in table[2]
    assert "0 of 1" in table[2]
    csv = tmp_path.parent / f"{tmp_path.name}.csv"
    assert main(["protocol", "compare", str(tmp_path), "--out", str(csv)]) == 0
    assert (
        csv.read_text().startswith("run,task,") and "3 rows from 1 run:" in capsys.readouterr().out
    )
    assert main(["protocol", "compare", str(tmp_path / "trials")]) == 2
    assert "has no score_sheet.json" in capsys.readouterr().err


def test_protocol_run_refuses_a_start_the_task_lacks(tmp_path, capsys):
    assert main(["protocol", "run", "towel", "--start", "fd", "--out", str(tmp_path)]) == 2
    assert "pg2, pg1, ft, cr" in capsys.readouterr().err
    assert not any(tmp_path.iterdir())  # nothing written


def test_protocol_run_dressing_refuses_bad_heads_and_shirts(tmp_path, capsys):
    base = ["protocol", "run", "dressing", "--start", "pg2", "--quiet", "--out", str(tmp_path)]
    assert main(base) == 2  # no head size
    assert "sh, bh" in capsys.readouterr().err
    assert main([*base, "--head", "sh", "--A", "0.30", "--B", "0.5", "--C", "0.03",
                 "--D", "0.1"]) == 2  # fmt: skip
    assert "A" in capsys.readouterr().err
    assert main([*base, "--head", "sh", "--A", "0.19"]) == 2  # incomplete measures
    assert "--A --B --C --D" in capsys.readouterr().err
    assert main([*base, "--head", "sh", "--tshirt", "poncho"]) == 2
    assert "hm-s" in capsys.readouterr().err
    assert main([*base, "--head", "sh", "--start", "pg3"]) == 2  # no such start
    assert "pg2, pg1, cr, ft, fd" in capsys.readouterr().err
    assert main([*base, "--head", "sh", "--collar-stretch", "1"]) == 2
    assert "collar stretch stiffness" in capsys.readouterr().err
    towel = ["protocol", "run", "towel", "--start", "pg2", "--head", "sh", "--out", str(tmp_path)]
    assert main(towel) == 2
    assert "dressing task" in capsys.readouterr().err
    assert main(["protocol", "run", "towel", "--start", "pg2", "--collar-stretch", "300",
                 "--out", str(tmp_path)]) == 2  # fmt: skip
    assert "dressing task" in capsys.readouterr().err
    assert main(["protocol", "run", "towel", "--start", "pg2", "--layout", "table",
                 "--out", str(tmp_path)]) == 2  # fmt: skip
    assert "dressing task" in capsys.readouterr().err
    with pytest.raises((SystemExit, argparse.ArgumentError), match=r"pedestals|2"):
        main([*base, "--head", "sh", "--layout", "floor"])  # argparse's choices
    assert not any(tmp_path.iterdir())  # nothing written


def test_protocol_run_takes_the_force_precision(tmp_path, capsys, monkeypatch):
    from clothlab.protocols import runner

    base = ["protocol", "run", "towel", "--start", "pg2", "--object", "towel-small",
            "--strategy", "idle", "--trials", "1", "--quiet", "--out", str(tmp_path)]  # fmt: skip
    assert main([*base, "--force-precision", "float16"]) == 2
    assert "one of float32, float64, got 'float16'" in capsys.readouterr().err
    assert not any(tmp_path.iterdir())

    class Ran(Exception):
        """Stands in for the run: only its settings matter here."""

    def run_subtask(cfg, *args, **kwargs):
        raise Ran(cfg.force_precision)

    monkeypatch.setattr(runner, "run_subtask", run_subtask)
    for extra, precision in ((["--force-precision", "float64"], "float64"), ([], "float32")):
        with pytest.raises(Ran, match=precision):
            main([*base, *extra])
