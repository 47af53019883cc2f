"""Where a result came from: git revision, package versions, interpreter and machine.

Everything here is cheap: git is asked through a subprocess with a short timeout, and package
versions come from installed metadata (:mod:`importlib.metadata`) without importing the packages.
"""

from __future__ import annotations

import importlib.metadata
import os
import platform as _stdlib_platform  # absolute import: the standard library, not clothlab.platform
import re
import socket
import subprocess
from collections.abc import Iterable
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

__all__ = ["DEFAULT_PACKAGES", "git_dirty", "git_revision", "package_versions", "provenance"]

#: Distributions whose versions go into every provenance record.
DEFAULT_PACKAGES = (
    "clothlab",
    "newton",
    "warp-lang",
    "mujoco",
    "mink",
    "pin",
    "ruckig",
    "dm-control",
    "numpy",
    "scipy",
    "opencv-python-headless",
    "torch",
    "scikit-learn",
    "example-robot-data",
    "h5py",
)

GIT_TIMEOUT_S = 10.0
"""Longest wait for one git command [s]; a slower git counts as unavailable."""

_REVISION = re.compile(r"[0-9a-f]{40}([0-9a-f]{24})?")  # SHA-1 or SHA-256 object names
# Variables that would point git at another repository than the folder we ask about.
_GIT_REDIRECTS = ("GIT_DIR", "GIT_WORK_TREE", "GIT_INDEX_FILE", "GIT_COMMON_DIR")


def _run_git(directory: Path, *args: str) -> str | None:
    """Stdout of ``git -C directory args``, or None if git is missing, fails or hangs."""
    env = {k: v for k, v in os.environ.items() if k not in _GIT_REDIRECTS}
    try:
        done = subprocess.run(
            ["git", "-C", str(directory), *args],
            capture_output=True,
            text=True,
            timeout=GIT_TIMEOUT_S,
            env=env,
            check=False,
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return done.stdout if done.returncode == 0 else None


def _work_tree(start: Path | None) -> Path | None:
    """Top folder of the git work tree holding ``start``, or None.

    Without ``start``: clothlab's source folder first, then the current working directory.
    """
    candidates = [Path(start)] if start is not None else [Path(__file__).parent, Path.cwd()]
    for directory in candidates:
        out = _run_git(directory, "rev-parse", "--show-toplevel")
        if out is not None and out.strip():
            return Path(out.strip())
    return None


def git_revision(start: Path | None = None) -> str | None:
    """The commit checked out in the git work tree holding ``start``.

    Args:
        start: A folder inside the work tree; by default clothlab's own source folder, then the
            current working directory.

    Returns:
        The full hexadecimal commit name, or None when git is not installed, the folder is not
        in a repository, or the repository has no commits yet.
    """
    tree = _work_tree(start)
    if tree is None:
        return None
    out = _run_git(tree, "rev-parse", "--verify", "--quiet", "HEAD^{commit}")
    if out is None or not _REVISION.fullmatch(out.strip()):
        return None
    return out.strip()


def git_dirty(start: Path | None = None) -> bool | None:
    """Whether tracked files differ from the checked-out commit (staged or not).

    Untracked files do not count (as with ``git describe --dirty``); in a repository without
    commits, staged files count. The work tree is found as in :func:`git_revision`.

    Returns:
        True if there are uncommitted changes to tracked files, False if none, None when git
        or a repository is not available.
    """
    tree = _work_tree(start)
    if tree is None:
        return None
    out = _run_git(tree, "status", "--porcelain", "--untracked-files=no")
    return None if out is None else bool(out.strip())


def package_versions(names: Iterable[str] = DEFAULT_PACKAGES) -> dict[str, str | None]:
    """Installed versions of the named distributions (None for those not installed).

    Args:
        names: Distribution names as on the package index (``"warp-lang"``, ``"pin"``).

    Returns:
        Version string (or None) per name, in the order given.
    """
    versions: dict[str, str | None] = {}
    for name in names:
        try:
            versions[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            versions[name] = None
    return versions


def provenance(start: Path | None = None) -> dict[str, Any]:
    """A JSON-ready record of the code, interpreter and machine that produced a result.

    Args:
        start: Folder whose git work tree is described (see :func:`git_revision`).

    Returns:
        A dict with ``clothlab_version``, ``git_revision``, ``git_dirty``, ``python_version``,
        ``python_implementation``, ``platform``, ``hostname``, ``timestamp_utc`` (ISO 8601 with
        ``+00:00``) and ``packages`` (name to version or None).
    """
    import clothlab

    return {
        "clothlab_version": clothlab.__version__,
        "git_revision": git_revision(start),
        "git_dirty": git_dirty(start),
        "python_version": _stdlib_platform.python_version(),
        "python_implementation": _stdlib_platform.python_implementation(),
        "platform": _stdlib_platform.platform(),
        "hostname": socket.gethostname(),
        "timestamp_utc": datetime.now(UTC).isoformat(timespec="seconds"),
        "packages": package_versions(),
    }
