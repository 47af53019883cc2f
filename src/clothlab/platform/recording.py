"""The recording of one trial: time series, events, cloth snapshots and the final state.

A :class:`Recording` is filled during a trial (:meth:`Recording.add_sample`,
:meth:`Recording.add_event`, :meth:`Recording.add_snapshot`) and written once, atomically, to one
HDF5 file by :func:`write_recording`. Layout of the file (``format_version`` 1)::

    /                 attrs: format="clothlab-recording", format_version=1, clothlab_version
    /meta             scalar UTF-8 string: JSON of Recording.meta
    /events           scalar UTF-8 string: JSON list of {"time_s", "kind", "detail"}
    /series/<name>    one dataset per series; "time_s" (T,) float64 is the clock, others (T, ...)
    /snapshots/time_s (K,) float64;  /snapshots/positions (K, N, 3) float32 [m]
    /final/<name>     final-state arrays (e.g. positions, velocities, faces, rest_uv)

Arrays above a few kilobytes are gzip-compressed (lossless). Groups keep insertion order.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from clothlab.errors import ConfigError, RecordingError
from clothlab.platform.atomic import atomic_write, dumps_json, to_jsonable

FORMAT_NAME = "clothlab-recording"
FORMAT_VERSION = 1
RECORDING_FILENAME = "recording.h5"
TIME_KEY = "time_s"
COMPRESS_ABOVE_BYTES = 4096
_STORABLE_KINDS = "biufcS"  # bool, ints, floats, complex, byte strings


@dataclass(frozen=True)
class Event:
    """Something that happened at one instant of a trial (grasp, release, phase change)."""

    time_s: float
    """Simulation time of the event [s]."""
    kind: str
    """What happened, a short name such as ``"grasp"`` or ``"phase"``."""
    detail: dict[str, Any] = field(default_factory=dict)
    """JSON-serialisable particulars (which gripper, which phase, ...)."""


def _empty_positions() -> np.ndarray:
    return np.zeros((0, 0, 3), dtype=np.float32)


@dataclass(eq=False)
class Recording:
    """Everything recorded in one trial; a mutable builder while the trial runs.

    Samples and snapshots added through the ``add_*`` methods are buffered and stacked into
    :attr:`series` and the snapshot arrays by :meth:`finish` (called by :func:`write_recording`).
    """

    meta: dict[str, Any] = field(default_factory=dict)
    """JSON-serialisable description: resolved config, seed, provenance, anything else."""
    series: dict[str, np.ndarray] = field(default_factory=dict)
    """Series on a common clock: ``"time_s"`` (T,) [s], every other entry (T, ...)."""
    events: list[Event] = field(default_factory=list)
    """Events in the order they were added."""
    snapshots_time_s: np.ndarray = field(default_factory=lambda: np.zeros(0))
    """Times of the cloth snapshots (K,) [s]."""
    snapshots_positions: np.ndarray = field(default_factory=_empty_positions)
    """Cloth vertex positions at the snapshot times (K, N, 3) float32 [m]."""
    final: dict[str, np.ndarray] = field(default_factory=dict)
    """Final-state arrays by name (positions [m], velocities [m/s], faces, rest_uv [m])."""
    _samples: dict[str, list[np.ndarray]] = field(default_factory=dict, init=False, repr=False)
    _snapshots: list[tuple[float, np.ndarray]] = field(default_factory=list, init=False, repr=False)

    def add_sample(self, time_s: float, **values: Any) -> None:
        """Append one sample of every series at ``time_s`` [s] (values are copied).

        Every call must name the same series with the same per-sample shapes, and times must
        increase strictly.
        """
        time_s = float(time_s)
        new = {TIME_KEY: np.array(time_s)} | {k: np.array(v) for k, v in values.items()}
        _check_next_sample(self._samples, new, time_s)
        for key, value in new.items():
            self._samples.setdefault(key, []).append(value)

    def add_event(self, time_s: float, kind: str, **detail: Any) -> Event:
        """Record an event at ``time_s`` [s]; ``detail`` is converted to JSON types now."""
        if not isinstance(kind, str) or not kind:
            raise ConfigError(f"event kind must be a non-empty string, got {kind!r}")
        try:
            plain = to_jsonable(detail, f"event {kind!r} detail")
        except TypeError as exc:
            raise ConfigError(str(exc)) from exc
        event = Event(time_s=float(time_s), kind=kind, detail=plain)
        self.events.append(event)
        return event

    def add_snapshot(self, time_s: float, positions: Any) -> None:
        """Record cloth vertex positions (N, 3) [m] at ``time_s`` [s] (copied as float32)."""
        pos = np.array(positions, dtype=np.float32)
        if pos.ndim != 2 or pos.shape[1] != 3:
            raise ConfigError(f"snapshot positions must have shape (N, 3), got {pos.shape}")
        if self._snapshots and pos.shape != self._snapshots[0][1].shape:
            first = self._snapshots[0][1].shape
            raise ConfigError(f"snapshot at {time_s} s has shape {pos.shape}, first had {first}")
        self._snapshots.append((float(time_s), pos))

    def finish(self) -> Recording:
        """Stack buffered samples and snapshots onto the arrays; safe to call repeatedly."""
        for key, values in self._samples.items():
            stacked = np.stack(values)
            old = self.series.get(key)
            self.series[key] = stacked if old is None else _concat(f"series {key!r}", old, stacked)
        self._samples.clear()
        if self._snapshots:
            times = np.array([t for t, _ in self._snapshots], dtype=np.float64)
            pos = np.stack([p for _, p in self._snapshots])
            if len(self.snapshots_time_s) == 0:
                self.snapshots_time_s, self.snapshots_positions = times, pos
            else:
                old_t, old_p = self.snapshots_time_s, self.snapshots_positions
                self.snapshots_time_s = np.concatenate([old_t, times])
                self.snapshots_positions = _concat("snapshot positions", old_p, pos)
            self._snapshots.clear()
        return self

    def validate(self) -> None:
        """Refuse inconsistent contents with a :class:`ConfigError` naming the offending key.

        Buffers are stacked first (:meth:`finish`); snapshot positions are cast to float32.
        """
        self.finish()
        for group, arrays in (("series", self.series), ("final", self.final)):
            for key, value in arrays.items():
                _check_array(f"{group} {key!r}", key, value)
        if self.series:
            _check_clock(self.series)
        times, pos = self.snapshots_time_s, self.snapshots_positions
        _check_array("snapshots time_s", TIME_KEY, times)
        _check_array("snapshots positions", "positions", pos)
        if times.ndim != 1 or pos.ndim != 3 or pos.shape[2] != 3 or len(pos) != len(times):
            raise ConfigError(
                f"snapshots: time_s {times.shape} and positions {pos.shape} must be (K,) and "
                "(K, N, 3)"
            )
        self.snapshots_time_s = times.astype(np.float64, copy=False)
        self.snapshots_positions = pos.astype(np.float32, copy=False)


def _check_next_sample(
    buffer: dict[str, list[np.ndarray]], new: dict[str, np.ndarray], time_s: float
) -> None:
    """Refuse a sample whose names, shapes or time do not continue the buffered ones."""
    if not buffer:
        for key, value in new.items():
            _check_array(f"series {key!r}", key, value)
        return
    if set(new) != set(buffer):
        missing, extra = sorted(set(buffer) - set(new)), sorted(set(new) - set(buffer))
        raise ConfigError(f"sample at {time_s} s: missing series {missing}, new {extra}")
    last_time = float(buffer[TIME_KEY][-1])
    if not time_s > last_time:
        raise ConfigError(f"sample times must increase: {time_s} s after {last_time} s")
    for key, value in new.items():
        if value.shape != buffer[key][0].shape:
            raise ConfigError(
                f"series {key!r}: sample shape {value.shape} at {time_s} s differs from the "
                f"first sample's {buffer[key][0].shape}"
            )


def _concat(what: str, old: np.ndarray, new: np.ndarray) -> np.ndarray:
    if old.shape[1:] != new.shape[1:]:
        raise ConfigError(f"{what}: cannot append samples of shape {new.shape[1:]} to {old.shape}")
    return np.concatenate([old, new])


def _check_array(what: str, key: str, value: Any) -> None:
    if not isinstance(key, str) or not key or "/" in key or key == ".":
        raise ConfigError(f"{what}: names must be non-empty strings without '/'")
    if not isinstance(value, np.ndarray):
        raise ConfigError(f"{what} must be a numpy array, got {type(value).__name__}")
    if value.dtype.kind not in _STORABLE_KINDS:
        raise ConfigError(f"{what}: dtype {value.dtype} cannot be stored (numbers or bytes only)")


def _check_clock(series: dict[str, np.ndarray]) -> None:
    if TIME_KEY not in series:
        raise ConfigError(f"series need a {TIME_KEY!r} clock; got only {sorted(series)}")
    time = series[TIME_KEY]
    if time.ndim != 1 or not np.all(np.isfinite(time)) or np.any(np.diff(time) <= 0):
        raise ConfigError(f"series {TIME_KEY!r} must be 1-D, finite and strictly increasing [s]")
    for key, value in series.items():
        if value.ndim == 0 or len(value) != len(time):
            raise ConfigError(
                f"series {key!r} has shape {value.shape}; its first dimension must equal the "
                f"{len(time)} samples of {TIME_KEY!r}"
            )


def write_recording(path: str | os.PathLike[str], recording: Recording) -> Path:
    """Write ``recording`` atomically to the HDF5 file ``path`` (suffix ``.h5``).

    Buffered samples are stacked first (:meth:`Recording.finish`) and the contents validated
    before any file is created. Missing parent folders are created.

    Returns:
        The final path.

    Raises:
        ConfigError: The path does not end in ``.h5`` or the contents are inconsistent.
    """
    final = Path(path)
    if final.suffix != ".h5":
        raise ConfigError(f"recording path {final} must end in '.h5' (e.g. {RECORDING_FILENAME})")
    recording.validate()
    meta_json = _json("meta", recording.meta)
    events = [{"time_s": e.time_s, "kind": e.kind, "detail": e.detail} for e in recording.events]
    events_json = _json("events", events)
    return atomic_write(final, lambda tmp: _write_h5(tmp, recording, meta_json, events_json))


def _json(what: str, obj: Any) -> str:
    try:
        return dumps_json(obj, indent=None)
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"recording {what} is not JSON-serialisable: {exc}") from exc


def _write_h5(tmp: Path, rec: Recording, meta_json: str, events_json: str) -> None:
    import h5py

    import clothlab

    text = h5py.string_dtype("utf-8")
    with h5py.File(tmp, "w", track_order=True) as f:
        f.attrs["format"] = FORMAT_NAME
        f.attrs["format_version"] = FORMAT_VERSION
        f.attrs["clothlab_version"] = clothlab.__version__
        f.create_dataset("meta", data=meta_json, dtype=text)
        f.create_dataset("events", data=events_json, dtype=text)
        snapshots = {TIME_KEY: rec.snapshots_time_s, "positions": rec.snapshots_positions}
        _write_group(f, "series", rec.series)
        _write_group(f, "snapshots", snapshots)
        _write_group(f, "final", rec.final)


def _write_group(f: Any, name: str, arrays: dict[str, np.ndarray]) -> None:
    group = f.create_group(name, track_order=True)
    for key, value in arrays.items():
        big = value.nbytes > COMPRESS_ABOVE_BYTES
        options = {"compression": "gzip", "compression_opts": 4, "shuffle": True} if big else {}
        group.create_dataset(key, data=value, **options)


def read_recording(path: str | os.PathLike[str]) -> Recording:
    """Load a recording written by :func:`write_recording` entirely into memory.

    Raises:
        RecordingError: The file is missing, not HDF5, not a clothlab recording, of a newer
            format version, or corrupt; the message names the path.
    """
    import h5py

    src = Path(path)
    if not src.is_file():
        raise RecordingError(f"recording {src} does not exist (or is not a file)")
    if not h5py.is_hdf5(src):
        raise RecordingError(f"{src} is not an HDF5 file, so not a clothlab recording")
    try:
        with h5py.File(src, "r") as f:
            _check_format(src, f)
            return _read_h5(f)
    except RecordingError:
        raise
    except (OSError, KeyError, ValueError, TypeError) as exc:
        raise RecordingError(f"recording {src} is corrupt or incomplete: {exc}") from exc


def _check_format(src: Path, f: Any) -> None:
    fmt = f.attrs.get("format")
    if fmt != FORMAT_NAME:
        raise RecordingError(f"{src} is not a clothlab recording (format attribute {fmt!r})")
    version = f.attrs.get("format_version")
    if version is None or int(version) < 1:
        raise RecordingError(f"{src} has an unknown recording format_version {version!r}")
    if int(version) > FORMAT_VERSION:
        raise RecordingError(
            f"{src} has recording format_version {int(version)}, newer than the "
            f"{FORMAT_VERSION} this clothlab reads; upgrade clothlab to read it"
        )


def _read_h5(f: Any) -> Recording:
    events = [
        Event(time_s=float(e["time_s"]), kind=str(e["kind"]), detail=dict(e["detail"]))
        for e in json.loads(f["events"].asstr()[()])
    ]
    snapshots = _read_group(f["snapshots"])
    return Recording(
        meta=json.loads(f["meta"].asstr()[()]),
        series=_read_group(f["series"]),
        events=events,
        snapshots_time_s=snapshots[TIME_KEY],
        snapshots_positions=snapshots["positions"],
        final=_read_group(f["final"]),
    )


def _read_group(group: Any) -> dict[str, np.ndarray]:
    return {key: np.asarray(ds[()]) for key, ds in group.items()}
