import json

import pytest

from clothlab.cli.main import main


def test_robots_list(capsys):
    assert main(["robots", "list"]) == 0
    text = capsys.readouterr().out
    assert "panda-pair" in text and "tiago" in text
    assert main(["robots", "list", "--json"]) == 0
    assert set(json.loads(capsys.readouterr().out)["robots"]) == {"panda", "panda-flat", "tiago"}


def test_robots_check_passes_and_reports_numbers(capsys):
    assert main(["robots", "check", "--json"]) == 0
    results = json.loads(capsys.readouterr().out)
    names = {r["name"] for r in results}
    assert {"robot panda", "robot tiago", "team panda-pair", "team tiago-pair"} <= names
    for r in results:
        assert r["ok"], r
        if r["name"].startswith("robot"):
            assert r["detail"]["gravity_max_error_Nm"] < 1e-6


@pytest.mark.parametrize(
    ("args", "message"),
    [(["--team", "trio"], "panda-pair"), (["--scenario", "juggle"], "lift-towel")],
)
def test_robots_demo_refuses_bad_input_and_writes_nothing(tmp_path, capsys, args, message):
    out = tmp_path / "never"
    assert main(["robots", "demo", *args, "--out", str(out)]) == 2
    assert message in capsys.readouterr().err
    assert not out.exists()


@pytest.mark.slow
def test_lift_towel_wrist_forces_carry_the_towel(tmp_path, capsys):
    out = tmp_path / "lift"
    assert main(["robots", "demo", "--team", "panda-pair", "--out", str(out)]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["lowest_point_above_table_m"] > 0.0  # fully clear of the table
    assert s["vertical_force_sum_over_weight"] == pytest.approx(1.0, abs=0.10)
    left, right = s["arms"]["left"], s["arms"]["right"]
    assert left["slips"] == right["slips"] == 0
    # symmetric hold: equal vertical shares, horizontal pulls equal and opposite
    assert left["ft_force_world_mean_N"][2] == pytest.approx(
        right["ft_force_world_mean_N"][2], rel=0.1
    )
    assert left["ft_force_world_mean_N"][0] == pytest.approx(
        -right["ft_force_world_mean_N"][0], abs=0.05
    )
