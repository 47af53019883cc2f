"""A folder as bytes: what a remote job returns, and how the driver puts it in place atomically.

A job that makes a folder of files (a protocol trial: recording, pictures, video, result) on
another process or machine packs it with :func:`pack_folder` into ``{relative path: bytes}``;
the driver writes it with :func:`unpack_folder`: every file into a hidden temporary sibling
folder, the file that marks the folder finished last, then one rename into place. A reader
(or a resumed run) therefore sees either no folder, an old unfinished one, or the complete new
one — never a folder that looks finished but is not.
"""

from __future__ import annotations

import os
import secrets
import shutil
from pathlib import Path, PurePosixPath

from clothlab.errors import ConfigError

__all__ = ["pack_folder", "unpack_folder"]


def pack_folder(folder: Path) -> dict[str, bytes]:
    """Every file under ``folder`` as ``{posix relative path: contents}`` (sorted by path)."""
    folder = Path(folder)
    files = sorted(p for p in folder.rglob("*") if p.is_file())
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in files}


def _checked(rel: str) -> PurePosixPath:
    path = PurePosixPath(rel)
    if path.is_absolute() or ".." in path.parts or not path.parts:
        raise ConfigError(f"packed file {rel!r} must be a relative path inside the folder")
    return path


def unpack_folder(files: dict[str, bytes], folder: Path, last: str | None = None) -> Path:
    """Write ``files`` as ``folder`` atomically, replacing whatever folder is there.

    Args:
        files: ``{relative path: contents}``, as :func:`pack_folder` returns.
        folder: The final folder.
        last: The file written last (the one that marks the folder finished), if any.

    Returns:
        The final folder.

    Raises:
        ConfigError: A path is absolute or leaves the folder; nothing is written.
    """
    folder = Path(folder)
    order = sorted(files, key=lambda rel: (rel == last, rel))
    paths = {rel: _checked(rel) for rel in order}
    folder.parent.mkdir(parents=True, exist_ok=True)
    tmp = folder.with_name(f".{folder.name}.{os.getpid()}.{secrets.token_hex(4)}.tmp")
    try:
        for rel in order:
            target = tmp.joinpath(*paths[rel].parts)
            target.parent.mkdir(parents=True, exist_ok=True)
            with open(target, "wb") as fh:
                fh.write(files[rel])
                fh.flush()
                os.fsync(fh.fileno())
        if folder.exists():  # a leftover of an interrupted job: replaced, never merged
            shutil.rmtree(folder)
        os.replace(tmp, folder)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return folder
