"""Packed folders: the bytes round-trip, and a failed unpack never looks finished."""

import pytest

from clothlab.errors import ConfigError
from clothlab.platform.packed import pack_folder, unpack_folder
from clothlab.protocols.runner import RESULT_FILE, trial_dir, unpack_trial

FILES = {"recording.h5": b"\x89HDF", "fold_1.png": b"png", "sub/x.bin": b"\x00" * 3,
         RESULT_FILE: b'{"trial": 3}\n'}  # fmt: skip


def _siblings(folder):
    return sorted(p.name for p in folder.parent.iterdir())


def test_a_packed_trial_unpacks_byte_for_byte(tmp_path):
    source = tmp_path / "src"
    for rel, data in FILES.items():
        (source / rel).parent.mkdir(parents=True, exist_ok=True)
        (source / rel).write_bytes(data)
    packed = pack_folder(source)
    assert packed == FILES and list(packed) == sorted(FILES)
    folder = unpack_trial(tmp_path / "run", 3, packed)
    assert folder == trial_dir(tmp_path / "run", 3)
    assert pack_folder(folder) == FILES
    assert _siblings(folder) == ["trial_03"]  # no temporary left


def test_an_unfinished_leftover_is_replaced_not_merged(tmp_path):
    folder = trial_dir(tmp_path, 1)
    folder.mkdir(parents=True)
    (folder / "video.mp4").write_bytes(b"half a video")
    unpack_trial(tmp_path, 1, FILES)
    assert pack_folder(folder) == FILES


def test_a_failed_unpack_leaves_no_finished_looking_folder(tmp_path):
    folder = trial_dir(tmp_path, 2)
    folder.mkdir(parents=True)
    (folder / "recording.h5").write_bytes(b"from an interrupted run")
    broken = {**FILES, RESULT_FILE: "not bytes"}  # the result file, written last, fails
    with pytest.raises(TypeError):
        unpack_trial(tmp_path, 2, broken)
    assert not (folder / RESULT_FILE).exists()
    assert pack_folder(folder) == {"recording.h5": b"from an interrupted run"}  # untouched
    assert _siblings(folder) == ["trial_02"]


def test_paths_outside_the_folder_are_refused_before_writing(tmp_path):
    for rel in ("../escape.txt", "/etc/passwd"):
        with pytest.raises(ConfigError, match="relative path inside"):
            unpack_folder({"ok.txt": b"", rel: b""}, tmp_path / "f")
        assert not (tmp_path / "f").exists()
    assert not (tmp_path / "escape.txt").exists()
