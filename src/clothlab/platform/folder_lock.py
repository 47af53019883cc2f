"""One process per output folder: an advisory lock on ``FOLDER/.clothlab.lock``.

Run folders (``protocol run``) and collection folders (``textile collect``) resume from what
they hold, so two processes writing one folder would each run the same unfinished trials and
overwrite each other's files. :func:`folder_lock` takes an exclusive ``flock`` on a lock file in
the folder for as long as the work lasts. The operating system releases it when the process
ends, so a killed run leaves no stale lock behind. The file itself stays (it holds the pid of
the last holder, for the error message) and is ignored by everything that reads the folder.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator
from pathlib import Path

from clothlab.errors import ClothlabError

LOCK_FILE = ".clothlab.lock"


class FolderBusyError(ClothlabError):
    """Another process is writing the output folder."""


@contextlib.contextmanager
def folder_lock(folder: str | os.PathLike[str], what: str = "folder") -> Iterator[Path]:
    """Hold the folder's lock (creating the folder) for the body of a ``with``.

    Args:
        folder: The output folder.
        what: The folder's kind in words, for the error message ("run folder").

    Yields:
        The folder.

    Raises:
        FolderBusyError: Another process holds the lock.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    try:
        import fcntl
    except ImportError:  # not POSIX: no lock (documented)
        yield folder
        return
    fd = os.open(folder / LOCK_FILE, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 32, 0).decode(errors="replace").strip() or "unknown"
            raise FolderBusyError(
                f"another clothlab process (pid {holder}) is writing the {what} {folder}; wait "
                "for it to end (it resumes the same trials), or give this run another --out"
            ) from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        yield folder
    finally:
        os.close(fd)  # releases the lock
