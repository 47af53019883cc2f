import subprocess
import sys

HEAVY = ("warp", "newton", "torch", "mujoco", "pinocchio", "cv2", "h5py", "sklearn", "ray")


def test_import_clothlab_is_cheap():
    code = (
        "import sys, clothlab, clothlab.cli.main; clothlab.cli.main.build_parser();"
        f"print([m for m in {HEAVY!r} if m in sys.modules])"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
