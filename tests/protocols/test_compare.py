"""``clothlab protocol compare``: many runs' score sheets in one table beside Paper C."""

from __future__ import annotations

import json

import pytest


def _sheet(task: str, start: str, segments: list[list[dict]], head: str | None = None) -> dict:
    """A score sheet of synthetic trials: ``segments[k]`` holds trial k's segments."""
    from clothlab.protocols.results import ForceStats, SegmentResult, TrialResult
    from clothlab.protocols.sheet import build_sheet
    from clothlab.protocols.tasks import get_protocol

    trials = []
    for k, segs in enumerate(segments, start=1):
        results = tuple(
            SegmentResult(
                phases=s["phases"],
                measurements=s.get("measurements", {}),
                time_s=s.get("time_s"),
                forces={"left": ForceStats(*s["force"])} if "force" in s else {},
            )
            for s in segs
        )
        trials.append(TrialResult(task=task, object_name="hm-s" if head else "towel-big",
                                  start=start, strategy="x", trial=k, seed=k, segments=results,
                                  wall_time_s=60.0 * k))  # fmt: skip
    return build_sheet(
        get_protocol(task), object_name="hm-s" if head else "towel-big",
        object_size_m=(0.5, 0.48), table_size_m=(1.4, 1.2, 0.6), start=start, strategy="x",
        team="t", assumptions=frozenset(), new_assumptions=(), trials=trials, config={},
        provenance={}, variant=head,
    )  # fmt: skip


def _write(folder, sheet):
    folder.mkdir()
    (folder / "score_sheet.json").write_text(json.dumps(sheet))
    return folder


@pytest.fixture
def runs(tmp_path):
    head = "head_force_max_N"
    dressed = {"phases": {"GR1": None, "GR2": 1, "MAN": 1}, "time_s": 60.0,
               "force": (1.0, 3.0, 9.0, 0.5), "measurements": {head: 7.0}}  # fmt: skip
    beside = {"phases": {"GR1": None, "GR2": 1, "MAN": 0}, "force": (0.5, 2.0, 30.0, 0.1),
              "measurements": {head: 40.0}}  # fmt: skip
    missed = {"phases": {"GR1": None, "GR2": 0, "MAN": 0}}
    bh_pg1 = _sheet("dressing", "pg1", [[dressed], [beside], [missed]], head="bh")
    sh_pg2 = _sheet("dressing", "pg2", [[{"phases": {"MAN": 0}}]], head="sh")
    fold = {"phases": {"GR1": 1, "GR2": 1, "MAN": 1}, "time_s": 20.0}
    towel = _sheet("towel", "pg2", [[fold, {"phases": {"GR1": 0, "GR2": 0, "MAN": 0}}]])
    return [_write(tmp_path / "b", bh_pg1), _write(tmp_path / "a", sh_pg2),
            _write(tmp_path / "c", towel)]  # fmt: skip


def test_each_run_and_segment_is_a_row_with_counts_and_the_published_row(runs):
    from clothlab.protocols.compare import compare_rows

    rows = compare_rows(runs)
    assert [(r.task_number, r.object_code, r.start, r.segment) for r in rows] == [
        (2, "[bt]", "pg2", 1), (2, "[bt]", "pg2", 2), (3, "[sh]", "pg2", 1), (3, "[bh]", "pg1", 1),
    ]  # Table C.2's order: [sh] before [bh]  # fmt: skip
    fold1, fold2, sh, bh = rows
    assert fold1.phases == {"GR1": (1, 1), "GR2": (1, 1), "MAN": (1, 1)}
    assert fold1.published_rates["MAN"] == pytest.approx(0.8)  # Paper C's first fold
    assert fold2.published_rates is None  # the paper reports the first fold only
    assert bh.phases == {"GR2": (2, 3), "MAN": (1, 3)}  # no GR1 from pg1
    assert bh.published_rates == {"MAN": 0.8, "GR2": None, "GR1": None}
    assert bh.time_s == pytest.approx(60.0) and bh.published_time_s == pytest.approx(66.98)
    assert bh.force_N == pytest.approx((1.0, 3.0, 9.0))  # the dressed trial only
    assert bh.published_force_N == pytest.approx((0.94, 4.76, 9.88))
    assert bh.valid_fraction == pytest.approx(0.3)  # (0.5 + 0.1) / 2, every trial with forces
    assert bh.head_force_max_N == pytest.approx(40.0)  # the largest of any trial
    assert bh.wall_time_s == pytest.approx((60.0, 180.0))
    assert sh.phases == {"MAN": (0, 1)} and sh.force_N == (None, None, None)


def test_the_table_renders_as_markdown_csv_and_json(runs):
    import csv
    import io

    from clothlab.protocols.compare import compare_rows, to_csv, to_json, to_markdown

    rows = compare_rows(runs)
    md = to_markdown(rows).splitlines()
    assert len(md) == 2 + len(rows) + 2  # header, rule, rows, blank line, footnote
    assert "| b | 3 | [bh] | pg1 |" in md[5] and "1 of 3" in md[5] and "— / — / 80 %" in md[5]
    assert "1.00 / 3.00 / 9.00" in md[5] and "0.94 / 4.76 / 9.88" in md[5] and "30%" in md[5]
    table = list(csv.DictReader(io.StringIO(to_csv(rows))))
    assert [t["run"] for t in table] == ["c", "c", "a", "b"]
    assert table[3]["wall per trial [min]"] == "1.0–3.0"
    data = json.loads(to_json(rows))
    assert data[3]["phases"]["GR2"] == [2, 3] and data[2]["time_s"] is None


def test_a_folder_without_a_sheet_is_refused_before_anything_is_read(runs, tmp_path):
    from clothlab.errors import ConfigError
    from clothlab.protocols.compare import compare_rows

    (tmp_path / "empty").mkdir()
    with pytest.raises(ConfigError, match=r"has no score_sheet\.json"):
        compare_rows([*runs, tmp_path / "empty"])
    with pytest.raises(ConfigError, match="is not a folder"):
        compare_rows([tmp_path / "nowhere"])
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "score_sheet.json").write_text('{"format": "something"}')
    with pytest.raises(ConfigError, match="not a clothlab score sheet"):
        compare_rows([tmp_path / "other"])
    with pytest.raises(ConfigError, match="at least one"):
        compare_rows([])
