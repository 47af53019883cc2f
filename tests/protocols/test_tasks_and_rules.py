"""Tasks as data and the benchmark's phase and summary rules (SPEC §2, §3, §5)."""

import pytest

from clothlab.errors import ConfigError, UnknownNameError
from clothlab.protocols.published import PUBLISHED, published_row
from clothlab.protocols.results import ForceStats, SegmentResult, TrialResult, resolve_phases
from clothlab.protocols.summary import segment_summary, summary
from clothlab.protocols.tasks import PROTOCOLS, get_protocol


@pytest.mark.parametrize("name", sorted(PROTOCOLS))
def test_every_task_is_complete(name):
    from clothlab.cloth.catalog import CUSTOM, resolve_cloth
    from clothlab.protocols.strategies import strategies

    spec = get_protocol(name)
    keys = [a.key for a in spec.assumptions]
    assert len(keys) == len(set(keys)) >= 6
    for start in spec.starts:  # the sheet counts six per start (Task 3: seven for ft and fd)
        assert len(spec.assumptions_for(start)) == (
            7 if name == "dressing" and start in ("ft", "fd") else 6
        )
    for obj in spec.objects:
        if obj != CUSTOM:
            resolve_cloth(obj)
    for start in spec.starts:
        assert spec.phases(start)[-1] == "MAN"
    from importlib import resources

    assert (resources.files("clothlab.protocols") / "templates" / spec.template).is_file()
    assert any(name in s.supports for s in strategies().values()) or name == "tablecloth"


def test_phases_follow_the_start_configuration():
    towel = get_protocol("towel")
    assert towel.phases("pg2") == ("MAN",)
    assert towel.phases("pg1") == ("GR2", "MAN")
    assert towel.phases("ft") == ("GR1", "GR2", "MAN")
    assert towel.phases("pg2", segment=1) == ("GR1", "GR2", "MAN")  # a new fold grasps again
    with pytest.raises(ConfigError, match="pg2, pg1, ft, cr"):
        towel.phases("fd")
    with pytest.raises(UnknownNameError, match="dressing, tablecloth, towel"):
        get_protocol("sofa")


def test_dressing_has_head_variants():
    spec = get_protocol("dressing")
    assert spec.sheet_code("hm-s", "sh") == "[sh]" and spec.sheet_code("hm-s", "bh") == "[bh]"
    with pytest.raises(ConfigError, match="sh, bh"):
        spec.check_variant(None)
    with pytest.raises(ConfigError, match="no variants"):
        get_protocol("towel").check_variant("sh")
    assert spec.phases("cr") == ("GR1", "GR2", "MAN") and spec.phases("pg1") == ("GR2", "MAN")


def test_a_failed_phase_fails_every_later_one_across_segments():
    towel = get_protocol("towel")
    existing = [towel.phases("ft", i) for i in range(3)]
    raw = [{"GR1": True, "GR2": False, "MAN": None}, {"GR1": True, "GR2": True, "MAN": True}, {}]
    rows = resolve_phases(existing, raw)
    assert rows[0] == {"GR1": 1, "GR2": 0, "MAN": 0}
    assert rows[1] == {"GR1": 0, "GR2": 0, "MAN": 0}  # fold 1 failed: fold 2 cannot count
    assert rows[2] == {"GR1": 0, "GR2": 0, "MAN": 0}


def test_a_successful_man_makes_its_grasp_phases_successes_and_blank_where_absent():
    towel = get_protocol("towel")
    rows = resolve_phases([towel.phases("pg1")], [{"GR2": None, "MAN": True}])
    assert rows == [{"GR1": None, "GR2": 1, "MAN": 1}]


def _trial(k, ok, time_s, forces=None, quality=1.0):
    seg = SegmentResult(phases={"GR1": None, "GR2": None, "MAN": int(ok)},
                        quality={"fold_error_percent": quality} if ok else None,
                        time_s=time_s if ok else None, forces=forces or {})  # fmt: skip
    return TrialResult("towel", "towel-big", "pg2", "x", k, k, (seg,))


def test_summary_averages_over_successful_trials_only():
    f = {"left": ForceStats(1.0, 2.0, 3.0), "right": ForceStats(0.5, 4.0, 9.0)}
    trials = [
        _trial(1, True, 10.0, f, 2.0), _trial(2, True, 14.0, f, 4.0), _trial(3, False, 99.0, f),
        _trial(4, False, 99.0), _trial(5, True, 12.0, f, 3.0),
    ]  # fmt: skip
    s = segment_summary(trials, 0)
    assert s["success_rate"] == {"GR1": None, "GR2": None, "MAN": 0.6}
    assert s["quality_mean"] == {"fold_error_percent": pytest.approx(3.0)}
    assert s["time_s"]["mean"] == pytest.approx(12.0) and s["time_s"]["var"] == pytest.approx(4.0)
    assert s["force_min_N"]["mean"] == 0.5 and s["force_max_N"]["mean"] == 9.0  # both robots
    assert s["force_avg_N"]["mean"] == pytest.approx(3.0) and s["force_avg_N"]["n"] == 3
    whole = summary(get_protocol("towel"), trials, frozenset({"table_color"}), ("x",))
    assert whole["assumptions_count"] == "1/6" and whole["new_assumptions"] == ["x"]


def test_summary_of_one_success_has_no_variance():
    s = segment_summary([_trial(1, True, 5.0)], 0)
    assert s["time_s"] == {"mean": 5.0, "var": None, "n": 1}


def test_trial_results_round_trip_through_plain_data():
    import json

    t = _trial(1, True, 5.0, {"left": ForceStats(1.0, 2.0, 3.0)})
    assert TrialResult.from_dict(json.loads(json.dumps(t.to_dict()))) == t


def test_published_rows_are_the_papers_table():
    assert published_row(1, "", "pg2")["success_rate"]["MAN"] == 0.8
    assert published_row(2, "[bt]", "pg2")["quality"] == {"fold_error_percent": 2.77}
    assert published_row(3, "[bh]", "pg1")["force_N"] == {"min": 0.94, "avg": 4.76, "max": 9.88}
    assert published_row(2, "[st]", "pg2") is None
    assert len(PUBLISHED) == 15
