"""Atomic file output: write under a temporary name in the same folder, then rename.

Every file clothlab produces (recordings, ``metrics.json``, score sheets, PNGs) goes through
:func:`atomic_path`, so a reader never sees a half-written file at the final path: either the
old file (or nothing) is there, or the complete new one. On any exception — including
``KeyboardInterrupt`` — the temporary is removed and the exception propagates. Only a hard kill
(``SIGKILL``, power loss) can leave a temporary behind; it is hidden (leading dot), ends in
``.tmp`` and carries the writer's process id, and never sits at the final path.

JSON rule: :func:`to_jsonable` turns numpy scalars and arrays into Python numbers and lists, and
turns every non-finite float (NaN, +inf, -inf) into ``None`` (JSON ``null``), because JSON has no
spelling for them; :func:`dumps_json` then serialises with ``allow_nan=False`` as a safety net.
"""

from __future__ import annotations

import dataclasses
import enum
import json
import math
import os
import secrets
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path, PurePath
from typing import Any

import numpy as np

__all__ = [
    "atomic_path",
    "atomic_write",
    "dumps_json",
    "to_jsonable",
    "write_bytes_atomic",
    "write_json_atomic",
    "write_text_atomic",
]


def _temporary_name(final: Path) -> Path:
    """A fresh hidden name next to ``final``: ``.<name>.<pid>.<random>.tmp``."""
    return final.with_name(f".{final.name}.{os.getpid()}.{secrets.token_hex(4)}.tmp")


def _create_temporary(final: Path) -> Path:
    """Create an empty temporary next to ``final`` (exclusive, usual umask permissions)."""
    while True:
        tmp = _temporary_name(final)
        try:
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        except FileExistsError:  # pragma: no cover - 32 random bits collided
            continue
        os.close(fd)
        return tmp


def _fsync_file(path: Path) -> None:
    fd = os.open(path, os.O_RDWR)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _fsync_directory(directory: Path) -> None:
    """Make the rename durable; silently skipped where directories cannot be opened."""
    try:
        fd = os.open(directory, os.O_RDONLY)
    except OSError:  # pragma: no cover - e.g. Windows
        return
    try:
        os.fsync(fd)
    except OSError:  # pragma: no cover - some file systems refuse
        pass
    finally:
        os.close(fd)


@contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path that replaces ``path`` when the ``with`` block succeeds.

    The parent folder is created if needed. The temporary exists (empty) when yielded; write it
    completely and close it inside the block. On success it is fsynced and renamed onto ``path``
    with :func:`os.replace`; on any exception it is removed and the exception re-raised, leaving
    whatever was at ``path`` before untouched.

    Args:
        path: Final path of the file.

    Yields:
        The temporary path to write to (same folder, so the rename is atomic).
    """
    final = Path(path)
    final.parent.mkdir(parents=True, exist_ok=True)
    tmp = _create_temporary(final)
    try:
        yield tmp
        _fsync_file(tmp)
        os.replace(tmp, final)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    _fsync_directory(final.parent)


def atomic_write(path: str | os.PathLike[str], writer: Callable[[Path], None]) -> Path:
    """Call ``writer(temporary_path)`` and atomically move the result to ``path``.

    Args:
        path: Final path of the file.
        writer: Writes the complete file to the path it is given and closes it.

    Returns:
        The final path.
    """
    final = Path(path)
    with atomic_path(final) as tmp:
        writer(tmp)
    return final


def write_bytes_atomic(path: str | os.PathLike[str], data: bytes) -> Path:
    """Atomically write ``data`` to ``path`` (e.g. an encoded PNG); returns the final path."""
    return atomic_write(path, lambda tmp: tmp.write_bytes(data))


def write_text_atomic(path: str | os.PathLike[str], text: str, encoding: str = "utf-8") -> Path:
    """Atomically write ``text`` to ``path`` (newlines untranslated); returns the final path."""
    return write_bytes_atomic(path, text.encode(encoding))


def write_json_atomic(path: str | os.PathLike[str], obj: Any) -> Path:
    """Atomically write ``obj`` as indented JSON (see :func:`to_jsonable` for conversions).

    Args:
        path: Final path of the file, conventionally ending in ``.json``.
        obj: Anything :func:`to_jsonable` accepts.

    Returns:
        The final path.

    Raises:
        TypeError: ``obj`` holds a value that has no JSON form; the message names where.
    """
    text = dumps_json(obj) + "\n"  # serialise first: a bad value must not create a temporary
    return write_text_atomic(path, text)


def dumps_json(obj: Any, *, indent: int | None = 2) -> str:
    """Serialise ``obj`` to JSON after :func:`to_jsonable`, keys in insertion order."""
    return json.dumps(to_jsonable(obj), indent=indent, sort_keys=False, allow_nan=False)


def to_jsonable(obj: Any, where: str = "value") -> Any:
    """Convert ``obj`` into plain JSON types (dict, list, str, int, float, bool, None).

    Conversions: numpy scalars to Python numbers; arrays and tuples to (nested) lists; non-finite
    floats (NaN, ±inf) to ``None``; dataclass instances to dicts of their fields; enums to their
    values; paths to strings; integer mapping keys to strings.

    Args:
        obj: The value to convert.
        where: How to name ``obj`` in error messages (nested locations are appended).

    Returns:
        A value ``json.dumps(..., allow_nan=False)`` accepts.

    Raises:
        TypeError: Some value has no JSON form; the message gives its location and type.
    """
    if obj is None or isinstance(obj, bool | str):
        return obj
    if isinstance(obj, int):
        return int(obj)
    if isinstance(obj, float):
        return float(obj) if math.isfinite(obj) else None
    if isinstance(obj, np.generic | np.ndarray):
        return to_jsonable(obj.tolist(), where)
    if isinstance(obj, Mapping):
        return {_json_key(k, where): to_jsonable(v, f"{where}[{k!r}]") for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [to_jsonable(v, f"{where}[{i}]") for i, v in enumerate(obj)]
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        fields = dataclasses.fields(obj)
        return {f.name: to_jsonable(getattr(obj, f.name), f"{where}.{f.name}") for f in fields}
    if isinstance(obj, enum.Enum):
        return to_jsonable(obj.value, where)
    if isinstance(obj, PurePath):
        return str(obj)
    raise TypeError(f"{where}: value of type {type(obj).__name__} has no JSON form")


def _json_key(key: Any, where: str) -> str:
    if isinstance(key, str):
        return key
    if isinstance(key, int | np.integer) and not isinstance(key, bool | np.bool_):
        return str(int(key))
    raise TypeError(f"{where}: mapping key {key!r} must be a string or an integer")
