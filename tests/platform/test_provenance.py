import json
import re
import shutil
import subprocess
from datetime import datetime, timedelta

import pytest

from clothlab.platform import provenance as prov

needs_git = pytest.mark.skipif(shutil.which("git") is None, reason="git is not installed")


def _git(repo, *args):
    cmd = ["git", "-C", str(repo), "-c", "user.name=t", "-c", "user.email=t@example.org", *args]
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.strip()


@pytest.fixture
def isolated(tmp_path, monkeypatch):
    """A folder git cannot climb out of, even if the temp folder lies inside a repository."""
    monkeypatch.setenv("GIT_CEILING_DIRECTORIES", str(tmp_path.parent))
    return tmp_path


def test_provenance_has_all_keys_and_is_json():
    record = prov.provenance()
    expected = {
        "clothlab_version",
        "git_revision",
        "git_dirty",
        "python_version",
        "python_implementation",
        "platform",
        "hostname",
        "timestamp_utc",
        "packages",
    }
    assert set(record) == expected
    json.dumps(record, allow_nan=False)
    assert re.fullmatch(r"3\.11\.\d+", record["python_version"])
    assert set(record["packages"]) == set(prov.DEFAULT_PACKAGES)
    stamp = datetime.fromisoformat(record["timestamp_utc"])
    assert stamp.utcoffset() == timedelta(0)


def test_package_versions_installed_and_absent():
    import numpy

    versions = prov.package_versions(["numpy", "h5py", "no-such-distribution-clothlab-xyz"])
    assert list(versions) == ["numpy", "h5py", "no-such-distribution-clothlab-xyz"]
    assert versions["numpy"] == numpy.__version__
    assert isinstance(versions["h5py"], str) and versions["h5py"]
    assert versions["no-such-distribution-clothlab-xyz"] is None


def test_default_packages_include_clothlab():
    assert prov.package_versions()["clothlab"] == "0.1.0"


@needs_git
def test_outside_a_repository_gives_none(isolated):
    assert prov.git_revision(isolated) is None
    assert prov.git_dirty(isolated) is None


def test_git_missing_gives_none(tmp_path, monkeypatch):
    monkeypatch.setenv("PATH", str(tmp_path))  # no git executable on the path
    assert prov.git_revision(tmp_path) is None
    assert prov.git_dirty(tmp_path) is None
    assert prov.provenance(tmp_path)["git_revision"] is None


@needs_git
def test_repository_without_commits_gives_none(isolated):
    _git(isolated, "init", "-q")
    assert prov.git_revision(isolated) is None
    assert prov.git_dirty(isolated) is False


@needs_git
def test_revision_and_dirty_flag_of_a_repository(isolated):
    _git(isolated, "init", "-q")
    (isolated / "a.txt").write_text("one\n")
    _git(isolated, "add", "a.txt")
    _git(isolated, "commit", "-q", "-m", "first")
    sub = isolated / "sub"
    sub.mkdir()
    head = _git(isolated, "rev-parse", "HEAD")
    assert prov.git_revision(sub) == head
    assert prov.git_dirty(isolated) is False
    (isolated / "untracked.txt").write_text("ignored by the dirty flag\n")
    assert prov.git_dirty(isolated) is False
    (isolated / "a.txt").write_text("two\n")
    assert prov.git_dirty(isolated) is True


def test_default_lookup_never_raises():
    revision = prov.git_revision()
    assert revision is None or re.fullmatch(r"[0-9a-f]{40}([0-9a-f]{24})?", revision)
    assert prov.git_dirty() in (None, True, False)
