import os
import re

import h5py
import numpy as np
import pytest

from clothlab.errors import ConfigError, RecordingError
from clothlab.platform import recording as rec_mod
from clothlab.platform.recording import Event, Recording, read_recording, write_recording


def _full_recording() -> Recording:
    rng = np.random.default_rng(7)
    rec = Recording(meta={"seed": 7, "config": {"cloth": "towel", "size_m": [0.5, 0.3]}})
    for i in range(50):  # 50 × 3 × 8 bytes + more: exercises both compressed and plain datasets
        rec.add_sample(
            0.01 * i,
            wrench_n=rng.normal(size=6),
            gripper_closed=i > 10,
            phase=np.int32(i // 20),
            ee_pos_m=rng.normal(size=3).astype(np.float32),
        )
    rec.add_event(0.1, "grasp", gripper="left", vertex=np.int64(12))
    rec.add_event(0.3, "phase", name="lift", height_m=0.25)
    positions = rng.normal(size=(4, 400, 3)).astype(np.float32)
    for k in range(4):
        rec.add_snapshot(0.1 * k, positions[k])
    rec.final = {
        "positions": positions[-1],
        "velocities": rng.normal(size=(400, 3)),
        "faces": rng.integers(0, 400, size=(700, 3), dtype=np.int32),
        "rest_uv": rng.random((400, 2)),
    }
    return rec


def _assert_same_arrays(a: dict, b: dict) -> None:
    assert list(a) == list(b)
    for key in a:
        assert a[key].dtype == b[key].dtype, key
        np.testing.assert_array_equal(a[key], b[key], err_msg=key)


def test_round_trip_every_field(tmp_path):
    rec = _full_recording()
    path = write_recording(tmp_path / "trial_000" / "recording.h5", rec)
    assert path == tmp_path / "trial_000" / "recording.h5"
    back = read_recording(path)
    assert back.meta == {"seed": 7, "config": {"cloth": "towel", "size_m": [0.5, 0.3]}}
    _assert_same_arrays(back.series, rec.series)
    assert back.series["ee_pos_m"].shape == (50, 3)
    assert back.series["wrench_n"].shape == (50, 6)
    assert back.series["gripper_closed"].dtype == np.bool_
    assert back.events == [
        Event(0.1, "grasp", {"gripper": "left", "vertex": 12}),
        Event(0.3, "phase", {"name": "lift", "height_m": 0.25}),
    ]
    assert back.events == rec.events
    np.testing.assert_array_equal(back.snapshots_time_s, [0.0, 0.1, 0.2, 0.30000000000000004])
    assert back.snapshots_positions.dtype == np.float32
    np.testing.assert_array_equal(back.snapshots_positions, rec.snapshots_positions)
    _assert_same_arrays(back.final, rec.final)


def test_file_layout(tmp_path):
    path = write_recording(tmp_path / "recording.h5", _full_recording())
    with h5py.File(path, "r") as f:
        assert f.attrs["format"] == "clothlab-recording"
        assert int(f.attrs["format_version"]) == 1
        assert set(f) == {"meta", "events", "series", "snapshots", "final"}
        assert set(f["snapshots"]) == {"time_s", "positions"}
        assert f["snapshots/positions"].compression == "gzip"  # 4 × 400 × 3 × 4 bytes
        assert f["series/phase"].compression is None  # 200 bytes stay plain
    assert [p.name for p in tmp_path.iterdir()] == ["recording.h5"]


def test_empty_recording_round_trips(tmp_path):
    back = read_recording(write_recording(tmp_path / "recording.h5", Recording()))
    assert back.meta == {} and back.series == {} and back.events == [] and back.final == {}
    assert back.snapshots_time_s.shape == (0,)
    assert back.snapshots_positions.shape == (0, 0, 3)


def test_add_sample_accumulates_and_copies():
    rec = Recording()
    buffer = np.zeros(3)
    for i in range(3):
        buffer[:] = i  # the simulation reuses its buffers
        rec.add_sample(float(i), force_n=buffer, count=i)
    rec.finish()
    np.testing.assert_array_equal(rec.series["time_s"], [0.0, 1.0, 2.0])
    np.testing.assert_array_equal(rec.series["force_n"], [[0, 0, 0], [1, 1, 1], [2, 2, 2]])
    np.testing.assert_array_equal(rec.series["count"], [0, 1, 2])
    rec.add_sample(3.0, force_n=np.ones(3), count=3)  # after finish: appended, not replaced
    rec.finish()
    assert rec.series["force_n"].shape == (4, 3)
    np.testing.assert_array_equal(rec.series["time_s"], [0.0, 1.0, 2.0, 3.0])


def test_add_sample_refuses_inconsistent_samples():
    rec = Recording()
    rec.add_sample(0.0, a=1.0, b=np.zeros(3))
    with pytest.raises(ConfigError, match="'b'"):
        rec.add_sample(0.1, a=1.0)
    with pytest.raises(ConfigError, match=r"'b'.*\(4,\)"):
        rec.add_sample(0.1, a=1.0, b=np.zeros(4))
    with pytest.raises(ConfigError, match="increase"):
        rec.add_sample(0.0, a=1.0, b=np.zeros(3))
    with pytest.raises(ConfigError, match=r"'c'.*dtype"):
        Recording().add_sample(0.0, c=object())


def test_inconsistent_series_length_refused(tmp_path):
    rec = Recording(series={"time_s": np.arange(5.0), "force_n": np.zeros((4, 3))})
    with pytest.raises(ConfigError, match="'force_n'"):
        write_recording(tmp_path / "recording.h5", rec)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("rec", "match"),
    [
        (Recording(series={"force_n": np.zeros(3)}), "time_s"),
        (Recording(series={"time_s": np.array([0.0, 0.0])}), "increasing"),
        (Recording(final={"a/b": np.zeros(3)}), "'/'"),
        (Recording(final={"names": np.array(["x"])}), "'names'"),
        (Recording(meta={"x": object()}), "meta"),
        (Recording(snapshots_time_s=np.zeros(2)), "snapshots"),
    ],
)
def test_invalid_contents_refused_before_any_file(tmp_path, rec, match):
    with pytest.raises(ConfigError, match=match):
        write_recording(tmp_path / "recording.h5", rec)
    assert list(tmp_path.iterdir()) == []


def test_snapshot_shape_checked():
    rec = Recording()
    with pytest.raises(ConfigError, match=r"\(N, 3\)"):
        rec.add_snapshot(0.0, np.zeros((5, 2)))
    rec.add_snapshot(0.0, np.zeros((5, 3)))
    with pytest.raises(ConfigError, match="shape"):
        rec.add_snapshot(0.1, np.zeros((6, 3)))


def test_wrong_suffix_refused(tmp_path):
    with pytest.raises(ConfigError, match=r"\.h5"):
        write_recording(tmp_path / "recording.hdf", Recording())


def test_interrupted_write_leaves_old_file_and_no_temporary(tmp_path, monkeypatch):
    path = write_recording(tmp_path / "recording.h5", Recording(meta={"run": "old"}))
    old_bytes = path.read_bytes()
    real_write_group = rec_mod._write_group
    calls = []

    def failing_write_group(f, name, arrays):
        calls.append(name)
        if name == "final":  # series and snapshots are already in the temporary
            raise KeyboardInterrupt("interrupted mid-write")
        real_write_group(f, name, arrays)

    monkeypatch.setattr(rec_mod, "_write_group", failing_write_group)
    with pytest.raises(KeyboardInterrupt):
        write_recording(path, _full_recording())
    assert calls == ["series", "snapshots", "final"]
    assert sorted(os.listdir(tmp_path)) == ["recording.h5"]
    assert path.read_bytes() == old_bytes
    assert read_recording(path).meta == {"run": "old"}


def test_interrupted_first_write_leaves_nothing(tmp_path, monkeypatch):
    def boom(*args):
        raise RuntimeError("disk full")

    monkeypatch.setattr(rec_mod, "_write_group", boom)
    with pytest.raises(RuntimeError, match="disk full"):
        write_recording(tmp_path / "new" / "recording.h5", _full_recording())
    assert list((tmp_path / "new").iterdir()) == []


def test_read_missing_file(tmp_path):
    path = tmp_path / "nope" / "recording.h5"
    with pytest.raises(RecordingError, match=re.escape(str(path))) as info:
        read_recording(path)
    assert isinstance(info.value, OSError)


def test_read_non_hdf5_file(tmp_path):
    path = tmp_path / "recording.h5"
    path.write_text("not hdf5 at all")
    with pytest.raises(RecordingError, match=f"{re.escape(str(path))}.*not an HDF5"):
        read_recording(path)


def test_read_truncated_file(tmp_path):
    path = write_recording(tmp_path / "recording.h5", _full_recording())
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(RecordingError, match=re.escape(str(path))):
        read_recording(path)


def test_read_foreign_hdf5_file(tmp_path):
    path = tmp_path / "other.h5"
    with h5py.File(path, "w") as f:
        f["x"] = np.zeros(3)
    with pytest.raises(RecordingError, match=f"{re.escape(str(path))}.*not a clothlab recording"):
        read_recording(path)


@pytest.mark.parametrize(("version", "match"), [(2, "newer.*upgrade"), (0, "unknown")])
def test_read_wrong_version(tmp_path, version, match):
    path = write_recording(tmp_path / "recording.h5", Recording())
    with h5py.File(path, "r+") as f:
        f.attrs["format_version"] = version
    with pytest.raises(RecordingError, match=f"{re.escape(str(path))}.*{match}"):
        read_recording(path)


def test_read_file_missing_a_group(tmp_path):
    path = write_recording(tmp_path / "recording.h5", Recording())
    with h5py.File(path, "r+") as f:
        del f["final"]
    with pytest.raises(RecordingError, match=f"{re.escape(str(path))}.*corrupt"):
        read_recording(path)
