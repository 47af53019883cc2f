"""Every CLI command runs; bad input is refused with the valid choices and nothing written."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from clothlab.cli.main import main


def test_console_script_help():
    exe = Path(sys.executable).parent / "clothlab"  # installed next to the venv's interpreter
    assert exe.exists(), "the console script is installed by `make install`"
    out = subprocess.run([str(exe), "--help"], capture_output=True, text=True, check=True)
    for command in ("info", "cloth", "demo"):
        assert command in out.stdout


def test_info_json(capsys):
    assert main(["info", "--json"]) == 0
    facts = json.loads(capsys.readouterr().out)
    assert "cpu" in facts["warp_devices"]
    assert facts["packages"]["newton"] and facts["packages"]["warp-lang"]
    assert facts["warp_kernel_cache"]


def test_info_text(capsys):
    assert main(["info"]) == 0
    assert "warp devices:" in capsys.readouterr().out


def test_cloth_list(capsys):
    assert main(["cloth", "list"]) == 0
    text = capsys.readouterr().out
    for word in ("tablecloth", "towel-big-alt", "pg2", "coarse", "cotton-terry"):
        assert word in text
    assert main(["cloth", "list", "--json"]) == 0
    assert "towel-small" in json.loads(capsys.readouterr().out)["objects"]


def test_settle_writes_recording_picture_and_metrics(tmp_path, capsys):
    out = tmp_path / "ft"
    argv = ["cloth", "settle", "--object", "towel-small", "--start", "ft", "--out", str(out)]
    assert main([*argv, "--quiet"]) == 0
    assert "outputs:" in capsys.readouterr().out
    m = json.loads((out / "metrics.json").read_text())
    assert m["area_top_m2"] == pytest.approx(0.15, rel=0.02)
    assert 0.0 < m["table_coverage"] < 0.25 and set(m["corners_m"]) == {
        "-u-v",
        "+u-v",
        "+u+v",
        "-u+v",
    }
    assert m["end_reason"] == "settled" and "drop_lengths_m" not in m
    assert (out / "top.png").read_bytes()[:4] == b"\x89PNG"
    from clothlab.platform.recording import read_recording

    rec = read_recording(out / "recording.h5")
    assert rec.meta["seed"] == 0 and rec.meta["config"]["cloth"]["name"] == "towel-small"
    assert rec.final["positions"].shape == (m["particle_count"], 3)
    # a second run into the same folder is refused, and leaves the outputs untouched
    before = (out / "metrics.json").read_bytes()
    assert main([*argv, "--quiet"]) == 2
    assert "--overwrite" in capsys.readouterr().err
    assert (out / "metrics.json").read_bytes() == before


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--object", "napkin", "--start", "ft"], "towel-big"),
        (["--start", "zz"], "pg1"),
        (["--start", "ft", "--preset", "ultra"], "coarse"),
        (["--start", "ft", "--table", "3x0.7x0.73"], "table length"),
        (["--start", "ft", "--table", "big"], "LxWxH"),
        (["--start", "ft", "--device", "tpu"], "cuda"),
        (["--start", "ft", "--seed", "-1"], "seed"),
    ],
)
def test_settle_refuses_bad_input_and_writes_nothing(tmp_path, capsys, args, message):
    out = tmp_path / "never"
    assert main(["cloth", "settle", *args, "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert message in err and "error" in err
    assert not out.exists()


def test_demo_subset_and_resume(tmp_path, capsys):
    argv = ["demo", "--out", str(tmp_path), "--starts", "ft", "--no-protocol"]
    assert main(argv) == 0
    assert (tmp_path / "towel-big-ft" / "metrics.json").exists()
    assert main(argv) == 0
    assert "skipped" in capsys.readouterr().out


@pytest.mark.slow
def test_demo_runs_the_protocol_suite_and_points_at_its_score_sheet(tmp_path, capsys):
    assert main(["demo", "--out", str(tmp_path), "--starts", "ft"]) == 0
    out = capsys.readouterr().out
    for folder in ("protocol-towel-pg2-towel-small", "protocol-tablecloth-pg2-tablecloth"):
        sheet = tmp_path / folder / "score_sheet.html"
        assert sheet.exists() and f"score sheet: {sheet.resolve()}" in out
