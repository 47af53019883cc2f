"""The committed team models in assets/robots are what the code generates now."""

import json
from pathlib import Path

from clothlab.robots.export import export_all

ROOT = Path(__file__).resolve().parents[2] / "assets" / "robots"


def test_committed_team_models_are_current_and_load(tmp_path):
    import mujoco

    fresh = export_all(tmp_path)["files"]
    committed = json.loads((ROOT / "MANIFEST.json").read_text())["files"]
    assert fresh == committed, "assets/robots is stale: run python -m clothlab.robots.export"
    for name in {f.split("/")[0] for f in committed}:
        model = mujoco.MjModel.from_xml_path(str(ROOT / name / f"{name}.xml"))
        assert model.nq > 14  # two robots' joints
    assert (ROOT / "README.md").exists()
