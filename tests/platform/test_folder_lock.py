"""One process per output folder."""

import os
import subprocess
import sys

import pytest

from clothlab.platform.folder_lock import LOCK_FILE, FolderBusyError, folder_lock


def test_a_held_folder_is_refused_with_the_holder_and_free_again_after(tmp_path):
    with folder_lock(tmp_path / "run", "run folder") as folder:
        assert folder.is_dir()
        busy = pytest.raises(FolderBusyError, match=rf"pid {os.getpid()}.* run folder ")
        with busy, folder_lock(folder, "run folder"):
            pass
    with folder_lock(tmp_path / "run"):  # released at the end of the with
        pass


def test_a_killed_holder_leaves_no_stale_lock(tmp_path):
    code = (
        "import sys, time\n"
        "from clothlab.platform.folder_lock import folder_lock\n"
        "with folder_lock(sys.argv[1]):\n"
        "    print('held', flush=True); time.sleep(60)\n"
    )
    proc = subprocess.Popen([sys.executable, "-c", code, str(tmp_path)], stdout=subprocess.PIPE,
                            text=True)  # fmt: skip
    try:
        assert proc.stdout.readline().strip() == "held"
        with pytest.raises(FolderBusyError, match=f"pid {proc.pid}"), folder_lock(tmp_path):
            pass
    finally:
        proc.kill()
        proc.wait()
    with folder_lock(tmp_path):
        assert (tmp_path / LOCK_FILE).read_text().strip() == str(os.getpid())


def test_a_run_folder_in_use_is_refused_before_anything_is_written(tmp_path):
    from clothlab.protocols.runner import RunCfg, run_subtask

    cfg = RunCfg(task="towel", start="pg2", object_name="towel-small", strategy="idle", trials=1)
    busy = pytest.raises(FolderBusyError, match="another clothlab process")
    with folder_lock(tmp_path), busy:
        run_subtask(cfg, tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == [LOCK_FILE]


def test_a_collection_folder_in_use_is_refused(tmp_path):
    from clothlab.textile.collect import collect
    from clothlab.textile.experiment import ExperimentCfg

    with folder_lock(tmp_path), pytest.raises(FolderBusyError):
        collect(tmp_path, [], ExperimentCfg(), show_progress=False)
    assert sorted(p.name for p in tmp_path.iterdir()) == [LOCK_FILE]
