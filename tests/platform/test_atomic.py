import json
import math
from dataclasses import dataclass
from enum import Enum
from pathlib import Path

import numpy as np
import pytest

from clothlab.platform import atomic
from clothlab.platform.atomic import (
    atomic_path,
    atomic_write,
    dumps_json,
    to_jsonable,
    write_bytes_atomic,
    write_json_atomic,
)


class Colour(Enum):
    RED = "red"


@dataclass(frozen=True)
class Cfg:
    width_m: float
    counts: tuple[int, ...]


def test_numpy_values_become_python():
    obj = {
        "i": np.int64(3),
        "f": np.float32(0.5),
        "b": np.bool_(True),
        "a": np.arange(6, dtype=np.int32).reshape(2, 3),
        "t": (1, 2),
        "cfg": Cfg(0.7, (1, 2)),
        "colour": Colour.RED,
        "path": Path("/x/y"),
        7: "int key",
    }
    plain = to_jsonable(obj)
    assert plain == {
        "i": 3,
        "f": 0.5,
        "b": True,
        "a": [[0, 1, 2], [3, 4, 5]],
        "t": [1, 2],
        "cfg": {"width_m": 0.7, "counts": [1, 2]},
        "colour": "red",
        "path": "/x/y",
        "7": "int key",
    }
    assert type(plain["i"]) is int and type(plain["f"]) is float and type(plain["b"]) is bool


def test_non_finite_floats_become_null():
    obj = {"nan": math.nan, "inf": np.float64(np.inf), "arr": np.array([1.0, -np.inf, np.nan])}
    assert to_jsonable(obj) == {"nan": None, "inf": None, "arr": [1.0, None, None]}
    assert json.loads(dumps_json(obj)) == {"nan": None, "inf": None, "arr": [1.0, None, None]}


def test_unserialisable_value_names_its_location():
    with pytest.raises(TypeError, match=r"value\['a'\]\[1\].*object"):
        to_jsonable({"a": [1, object()]})
    with pytest.raises(TypeError, match="mapping key"):
        to_jsonable({(1, 2): 3})


def test_write_json_atomic_layout(tmp_path):
    path = write_json_atomic(tmp_path / "deep" / "metrics.json", {"b": 1, "a": np.float64(2.5)})
    text = path.read_text()
    assert path == tmp_path / "deep" / "metrics.json"
    assert text == '{\n  "b": 1,\n  "a": 2.5\n}\n'  # indent 2, insertion order kept
    assert sorted(p.name for p in path.parent.iterdir()) == ["metrics.json"]


def test_bad_json_leaves_old_file_and_no_temporary(tmp_path):
    path = tmp_path / "metrics.json"
    path.write_text("old")
    with pytest.raises(TypeError):
        write_json_atomic(path, {"x": object()})
    assert path.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["metrics.json"]


def test_write_bytes_atomic_replaces(tmp_path):
    path = tmp_path / "img.png"
    path.write_bytes(b"old")
    write_bytes_atomic(path, b"\x89PNG new")
    assert path.read_bytes() == b"\x89PNG new"
    assert [p.name for p in tmp_path.iterdir()] == ["img.png"]


@pytest.mark.parametrize("error", [RuntimeError, KeyboardInterrupt])
def test_failing_writer_leaves_nothing_partial(tmp_path, error):
    path = tmp_path / "out.bin"
    path.write_bytes(b"previous")
    seen = []

    def writer(tmp: Path) -> None:
        seen.append(tmp)
        tmp.write_bytes(b"half")
        raise error("interrupted")

    with pytest.raises(error):
        atomic_write(path, writer)
    assert path.read_bytes() == b"previous"
    assert [p.name for p in tmp_path.iterdir()] == ["out.bin"]
    assert seen[0].parent == tmp_path and seen[0].name.startswith(".out.bin.")
    assert seen[0].name.endswith(".tmp")


def test_failing_rename_removes_temporary(tmp_path, monkeypatch):
    def broken_replace(src, dst):
        raise OSError("disk gone")

    monkeypatch.setattr(atomic.os, "replace", broken_replace)
    with pytest.raises(OSError, match="disk gone"):
        write_bytes_atomic(tmp_path / "a.txt", b"x")
    assert list(tmp_path.iterdir()) == []


def test_atomic_path_nothing_at_final_path_until_done(tmp_path):
    final = tmp_path / "sub" / "f.txt"
    with atomic_path(final) as tmp:
        tmp.write_text("data")
        assert not final.exists()
        assert tmp.exists()
    assert final.read_text() == "data"
    assert not tmp.exists()
