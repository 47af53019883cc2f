import re
from pathlib import Path

import mujoco

from clothlab.robots import assets
from clothlab.robots.mjcf import robot_mjcf_xml


def _mesh_files(xml: str) -> list[Path]:
    return [Path(f) for f in re.findall(r'file="([^"]+\.stl)"', xml)]


def test_a_cache_entry_of_another_install_is_not_reused(tmp_path, monkeypatch):
    """A cache shared by two installs: the entry of a deleted one must not reach the other.

    The prepared files name meshes by absolute path. Keyed by the URDF text alone, a cache made
    by a clone's virtual environment that was later deleted handed every other install paths
    into the deleted folder (CI failed so on 2026-12-24).
    """
    monkeypatch.setenv("CLOTHLAB_CACHE", str(tmp_path / "cache"))
    real = assets.robots_dir()
    other = tmp_path / "gone" / "robots"  # another install of the same package
    other.parent.mkdir()
    other.symlink_to(real, target_is_directory=True)
    monkeypatch.setattr(assets, "robots_dir", lambda: other)
    theirs = robot_mjcf_xml("tiago")
    # the STL meshes it ships are named in that install (converted ones live in the cache)
    assert any(str(f).startswith(str(other)) for f in _mesh_files(theirs))
    other.unlink()  # that install is deleted
    monkeypatch.setattr(assets, "robots_dir", lambda: real)
    ours = robot_mjcf_xml("tiago")
    meshes = _mesh_files(ours)
    assert meshes and all(f.is_file() for f in meshes), "a mesh path of the deleted install"
    mujoco.MjModel.from_xml_string(ours)  # loads
