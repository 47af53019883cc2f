"""``clothlab assets heads``: STL files and heads.json; the committed assets/heads/ are current."""

import argparse
import json
from pathlib import Path

import numpy as np
import pytest

from clothlab import __version__
from clothlab.cli import assets
from clothlab.errors import ConfigError
from clothlab.platform.head import HeadCfg, head_mesh, mesh_volume, read_stl

COMMITTED = Path(__file__).resolve().parents[2] / "assets" / "heads"
STALE = "assets/heads/ is stale: rerun `clothlab assets heads --out assets/heads --overwrite`"


def _run(*argv):
    parser = argparse.ArgumentParser(prog="clothlab")
    sub = parser.add_subparsers(dest="command", required=True)
    assets.register(sub)
    args = parser.parse_args(["assets", *argv])
    return args.run(args)


def _closed_and_outward(vertices, faces):
    edges = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    directed = {tuple(e) for e in edges.tolist()}
    return len(directed) == len(edges) and all((b, a) in directed for a, b in directed)


def test_heads_writes_both_sizes_and_json(tmp_path, capsys):
    out = tmp_path / "heads"
    assert _run("heads", "--out", str(out)) == 0
    assert sorted(p.name for p in out.iterdir()) == ["head_bh.stl", "head_sh.stl", "heads.json"]
    text = capsys.readouterr().out
    assert "sh: d_h 90.76 mm" in text and "bh: d_h 139.92 mm" in text
    info = json.loads((out / "heads.json").read_text())
    assert info["neck_length_m"] == 0.396 and info["units"] == "m"
    assert info["provenance"]["clothlab_version"] == __version__
    assert list(info["heads"]) == ["sh", "bh"]
    for size, head in info["heads"].items():
        cfg = HeadCfg(size)
        assert head["file"] == f"head_{size}.stl"
        assert head["diameter_m"] == pytest.approx(cfg.diameter_m, abs=1e-11)
        assert head["height_m"] == pytest.approx(cfg.diameter_m + 0.065, abs=1e-11)
        assert head["section_z_m"] == pytest.approx(cfg.section_heights_m(), abs=1e-11)
        mesh = read_stl(out / head["file"])
        assert (len(mesh.vertices), len(mesh.faces)) == (head["vertices"], head["faces"])
        assert _closed_and_outward(mesh.vertices, mesh.faces)
        assert mesh_volume(mesh.vertices, mesh.faces) == pytest.approx(
            head["mesh_volume_m3"], rel=1e-5
        )
        assert head["mesh_volume_m3"] == pytest.approx(head["volume_m3"], rel=0.02)
        assert mesh.vertices[:, 2].min() == 0.0
        assert mesh.vertices[:, 2].max() == pytest.approx(head["height_m"], abs=1e-7)
        assert mesh.name.startswith(f"clothlab head {size}")
    assert info["heads"]["sh"]["diameter_m"] == pytest.approx(0.09076, abs=1e-5)
    assert info["heads"]["bh"]["diameter_m"] == pytest.approx(0.13991, abs=1e-5)


def test_heads_one_size_and_another_neck_length(tmp_path):
    out = tmp_path / "big"
    assert _run("heads", "--neck-length", "0.509", "--sizes", "bh", "--out", str(out)) == 0
    assert sorted(p.name for p in out.iterdir()) == ["head_bh.stl", "heads.json"]
    info = json.loads((out / "heads.json").read_text())
    assert info["neck_length_m"] == 0.509
    assert list(info["heads"]) == ["bh"]
    assert info["heads"]["bh"]["diameter_m"] == pytest.approx(1.11 * 0.509 / np.pi, abs=1e-11)
    short = tmp_path / "short"  # the spelling of the option, --Ln
    assert _run("heads", "--Ln", "0.509", "--sizes", "bh", "--out", str(short)) == 0
    assert (short / "head_bh.stl").read_bytes() == (out / "head_bh.stl").read_bytes()


def test_heads_refuses_to_overwrite_unless_asked(tmp_path):
    out = tmp_path / "heads"
    assert _run("heads", "--sizes", "sh", "--out", str(out)) == 0
    before = (out / "head_sh.stl").read_bytes()
    with pytest.raises(ConfigError, match="--overwrite"):
        _run("heads", "--sizes", "sh", "--neck-length", "0.5", "--out", str(out))
    assert (out / "head_sh.stl").read_bytes() == before
    argv = ("heads", "--sizes", "sh", "--neck-length", "0.5", "--out", str(out), "--overwrite")
    assert _run(*argv) == 0
    assert (out / "head_sh.stl").read_bytes() != before
    assert json.loads((out / "heads.json").read_text())["neck_length_m"] == 0.5


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--sizes", "sh,xl"], "unknown head size 'xl'; choose one of: bh, sh"),
        (["--sizes", ","], "one or more of sh, bh"),
        (["--neck-length", "1.5"], r"L_n must lie in \[0.2, 0.8\] m"),
    ],
)
def test_heads_refuses_bad_input_and_writes_nothing(tmp_path, argv, message):
    out = tmp_path / "never"
    with pytest.raises(ConfigError, match=message):
        _run("heads", *argv, "--out", str(out))
    assert not out.exists()


def test_help_explains(capsys):
    with pytest.raises(SystemExit):
        _run("heads", "--help")
    text = capsys.readouterr().out
    for word in ("--neck-length", "--sizes", "--out", "alpha_h", "head_sh.stl", "heads.json"):
        assert word in text


def test_committed_assets_are_current(tmp_path):
    """assets/heads/ holds exactly what the generator makes now (rerun README's command)."""
    fresh = tmp_path / "heads"
    assert _run("heads", "--out", str(fresh)) == 0
    committed = sorted(p.name for p in COMMITTED.iterdir() if p.name != "README.md")
    assert committed == sorted(p.name for p in fresh.iterdir()), STALE
    # numbers are rounded to 1e-12 (m, m³); allow a last-digit flip from another libm
    assert _json_close(COMMITTED / "heads.json", fresh / "heads.json"), STALE
    for size in ("sh", "bh"):
        old, new = read_stl(COMMITTED / f"head_{size}.stl"), read_stl(fresh / f"head_{size}.stl")
        assert old.name == new.name, STALE
        assert np.array_equal(old.faces, new.faces), STALE
        # float32 coordinates: equal up to one rounding step of a last-bit difference in libm
        assert np.allclose(old.vertices, new.vertices, rtol=0, atol=1e-8), STALE
        assert np.allclose(old.normals, new.normals, rtol=0, atol=1e-6), STALE
        assert len(old.faces) == len(head_mesh(HeadCfg(size))[1])


def _json_close(a, b):
    def close(x, y):
        if isinstance(x, dict):
            return (
                isinstance(y, dict) and x.keys() == y.keys() and all(close(x[k], y[k]) for k in x)
            )
        if isinstance(x, list):
            return isinstance(y, list) and len(x) == len(y) and all(map(close, x, y))
        if isinstance(x, float) and isinstance(y, float):
            return abs(x - y) <= 1e-11
        return x == y

    return close(json.loads(Path(a).read_text()), json.loads(Path(b).read_text()))
