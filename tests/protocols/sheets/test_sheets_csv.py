import csv

import pytest

from clothlab.protocols.sheets.table_csv import write_csv


def read(path):
    with path.open(newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def test_towel_csv_one_row_per_trial_and_fold(tmp_path, towel_sheet):
    rows = read(write_csv(towel_sheet, tmp_path / "score_sheet.csv"))
    assert len(rows) == 15  # 5 trials × 3 folds
    assert list(rows[0])[:11] == [
        "task",
        "object",
        "object_code",
        "start",
        "strategy",
        "trial",
        "seed",
        "segment",
        "GR1",
        "GR2",
        "MAN",
    ]
    first = rows[0]
    assert (first["task"], first["object"], first["object_code"], first["start"]) == (
        "towel",
        "towel-big",
        "[bt]",
        "pg2",
    )
    assert (first["trial"], first["seed"], first["segment"]) == ("1", "1001", "1")
    assert (first["GR1"], first["GR2"], first["MAN"]) == ("", "", "1")  # pg2: MAN only
    assert float(first["area_before_m2"]) == 0.5 and float(first["area_after_m2"]) == 0.262
    assert float(first["quality_fold_error_percent"]) == pytest.approx(4.8)
    assert float(first["time_s"]) == 21.0
    assert float(first["force_left_max_N"]) == pytest.approx(7.7)
    assert float(first["force_max_N"]) == pytest.approx(8.25)  # max over both robots
    t2f2 = next(r for r in rows if r["trial"] == "2" and r["segment"] == "2")
    assert (t2f2["GR1"], t2f2["GR2"], t2f2["MAN"]) == ("1", "0", "0")
    assert t2f2["time_s"] == "" and t2f2["quality_fold_error_percent"] == ""
    assert t2f2["notes"] == "MAN failed: fold not flat"
    t3f2 = next(r for r in rows if r["trial"] == "3" and r["segment"] == "2")
    assert t3f2["area_before_m2"] == ""  # never reached: not measured


def test_tablecloth_csv_columns(tmp_path, tablecloth_sheet):
    rows = read(write_csv(tablecloth_sheet, tmp_path / "t.csv"))
    assert len(rows) == 5
    cols = list(rows[0])
    assert cols[11:17] == ["h1", "h2", "h3", "h4", "h5", "h6"]
    assert cols[17:20] == ["quality_rotation", "quality_length", "quality_width"]
    assert cols[-1] == "notes"
    assert float(rows[0]["h1"]) == pytest.approx(0.43)
    assert rows[2]["quality_rotation"] == ""  # trial 3 failed
    assert not list(tmp_path.glob(".*.tmp"))
