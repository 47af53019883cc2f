import pytest

from clothlab.analysis.paper_d import (
    CNN_TABLE,
    SIGNALS,
    SVM_TABLE,
    TRENDS,
    PaperAccuracy,
    accuracy_table,
    check_trends,
    paper_accuracy,
)
from clothlab.errors import ConfigError
from clothlab.textile.datasets import DATASETS

# SPEC §8, typed in again from the spec (material %, construction %).
SPEC_SVM = {
    "active-pull": {
        "Fx": (30, 82),
        "Fy": (32, 63),
        "Fz": (70, 100),
        "Tx": (42, 75),
        "Ty": (44, 83),
        "Tz": (40, 53),
        "all": (80, 100),
    },
    "active-twist": {
        "Fx": (45, 57),
        "Fy": (38, 52),
        "Fz": (53, 73),
        "Tx": (38, 63),
        "Ty": (38, 63),
        "Tz": (45, 59),
        "all": (70, 87),
    },
}
SPEC_CNN = {
    "active-pull": (87.5, 100),
    "passive-pull": (85.8, 96.7),
    "active-twist": (76.7, 95.0),
    "passive-twist": (78.3, 89.2),
    "pull": (95.0, 100),
    "twist": (79.0, 91.7),
}


def test_svm_table_holds_the_spec_numbers_for_every_signal():
    assert set(SVM_TABLE) == {"active-pull", "active-twist"}
    for ds, rows in SPEC_SVM.items():
        assert tuple(SVM_TABLE[ds]) == SIGNALS == ("Fx", "Fy", "Fz", "Tx", "Ty", "Tz", "all")
        for signal, (mat, con) in rows.items():
            assert SVM_TABLE[ds][signal] == PaperAccuracy(mat, con), (ds, signal)


def test_svm_spot_checks():
    assert SVM_TABLE["active-pull"]["Fz"].construction == 100
    assert SVM_TABLE["active-pull"]["Fx"].material == 30
    assert SVM_TABLE["active-twist"]["all"].construction == 87
    assert SVM_TABLE["active-twist"]["Fy"].construction == 52
    assert paper_accuracy("svm", "active-pull", "material", "Ty") == 44
    assert paper_accuracy("svm", "passive-pull", "material", "Ty") is None  # not in the paper


def test_cnn_table_covers_every_dataset_with_the_spec_numbers():
    assert set(CNN_TABLE) == set(DATASETS)
    for ds, (mat, con) in SPEC_CNN.items():
        assert CNN_TABLE[ds] == PaperAccuracy(mat, con), ds
    assert paper_accuracy("cnn", "passive-twist", "construction") == 89.2
    assert paper_accuracy("cnn", "pull", "material") == 95.0


def test_paper_accuracy_refuses_unknown_names():
    with pytest.raises(ConfigError, match="svm or cnn"):
        paper_accuracy("rf", "pull", "material")
    with pytest.raises(ConfigError, match="material or construction"):
        CNN_TABLE["pull"].of("colour")


def _cnn(acc: dict[str, tuple[float, float]]) -> list[dict]:
    return [
        {"dataset": ds, "target": t, "mean": v / 100 if v > 1 else v}
        for ds, pair in acc.items()
        for t, v in zip(("material", "construction"), pair, strict=True)
    ]


def test_the_papers_own_numbers_reproduce_its_trends():
    checks = check_trends(_cnn(SPEC_CNN))
    assert {c.trend for c in checks} == set(TRENDS)
    assert len(checks) == 6 + 3 * 2  # per dataset; per arm set and target
    assert all(c.reproduced for c in checks)
    assert all(c.paper_pct is not None for c in checks)


def test_construction_trend_flips_when_material_wins():
    acc = dict(SPEC_CNN)
    acc["passive-twist"] = (0.80, 0.70)  # material above construction
    checks = check_trends(_cnn(acc))
    bad = [c for c in checks if not c.reproduced]
    assert len(bad) == 1
    (c,) = bad
    assert (c.trend, c.classifier, c.subject) == ("construction-easier", "cnn", "passive-twist")
    assert c.simulated_pct == pytest.approx((70.0, 80.0))
    assert c.paper_pct == (89.2, 78.3)
    assert "NOT reproduced" in c.sentence and "70.0 %" in c.sentence and "89.2 %" in c.sentence


def test_pull_trend_flips_when_twist_wins_and_ties_do_not_count():
    acc = {k: (v[0] / 100, v[1] / 100) for k, v in SPEC_CNN.items()}
    acc["twist"] = (0.99, 0.60)  # twist material above pull material (0.95)
    acc["active-twist"] = (acc["active-twist"][0], 1.0)  # construction ties active-pull's 1.0
    checks = check_trends(_cnn(acc))
    bad = {(c.trend, c.subject, c.higher) for c in checks if not c.reproduced}
    assert bad == {
        ("pull-beats-twist", "pull vs twist, material", "pull"),
        ("pull-beats-twist", "pull vs twist, construction", "active-pull"),
        ("construction-easier", "twist", "construction"),  # 0.60 < 0.99
    }


def test_svm_trends_use_the_all_row():
    def cell(mean):
        return {"mean": mean, "std": 0.0}

    def table(ds, all_mat, all_con):
        rows = [
            {"signal": "Fx", "material": cell(0.9), "construction": cell(0.1)},
            {"signal": "all", "material": cell(all_mat), "construction": cell(all_con)},
        ]
        return {"dataset": ds, "rows": rows}

    twist = table("active-twist", 0.7, 0.8)
    twist["rows"] = {r["signal"]: r for r in twist["rows"]}  # svm_table's {signal: cells} form
    checks = check_trends([table("active-pull", 0.6, 0.9), twist])
    by = {(c.trend, c.subject): c for c in checks}
    assert by[("construction-easier", "active-pull")].reproduced  # Fx row ignored
    assert by[("construction-easier", "active-pull")].paper_pct == (100, 80)
    assert not by[("pull-beats-twist", "pull vs twist, material")].reproduced  # 0.6 < 0.7
    assert by[("pull-beats-twist", "pull vs twist, construction")].reproduced
    assert all(c.classifier == "svm" for c in checks)


def test_malformed_results_are_refused_clearly():
    with pytest.raises(ConfigError, match="not a fraction"):
        check_trends([{"dataset": "pull", "target": "material", "mean": 87.5}])
    only_fz = [{"signal": "Fz", "material": {"mean": 0.9}, "construction": {"mean": 0.1}}]
    assert check_trends([{"dataset": "pull", "rows": only_fz}]) == []  # no 'all' row: skipped
    with pytest.raises(ConfigError, match="neither an SVM table"):
        accuracy_table([{"dataset": "pull"}])
    assert check_trends([]) == []
