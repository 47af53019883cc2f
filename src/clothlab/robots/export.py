"""Export the teams' composed MuJoCo models (the IK models) into ``assets/robots/``.

``python -m clothlab.robots.export [DIR]`` writes, per team, ``<team>/<team>.xml`` and the mesh
files it names (simplified collision geometry: primitives for the Panda, convex STL proxies for
TIAGo), plus ``MANIFEST.json`` with the SHA-256 of every file and the package versions used. The
files are the exact input of ``mujoco.MjModel.from_xml_string``; a test regenerates them and
checks the committed copies are current, so they document the model the IK solves on.
"""

from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path

#: Where the committed export lives, relative to the repository root.
ASSETS_DIR = Path("assets") / "robots"


def export_team(name: str, out: Path) -> dict[str, str]:
    """Write one team's XML and meshes into ``out/<name>/``; returns file → SHA-256."""
    from clothlab.robots.mjcf import get_team, team_mjcf_xml

    xml, assets = team_mjcf_xml(get_team(name), "primitive")
    folder = Path(out) / name
    folder.mkdir(parents=True, exist_ok=True)
    files = {f"{name}.xml": xml.encode(), **assets}
    digests = {}
    for fname, data in sorted(files.items()):
        (folder / fname).write_bytes(data)
        digests[f"{name}/{fname}"] = hashlib.sha256(data).hexdigest()
    return digests


def export_all(out: Path = ASSETS_DIR) -> dict:
    """Export every registered team and write ``MANIFEST.json``; returns the manifest."""
    from clothlab.platform.provenance import package_versions
    from clothlab.robots.mjcf import TEAMS

    files: dict[str, str] = {}
    for name in TEAMS:
        files.update(export_team(name, out))
    versions = package_versions(("mujoco", "dm-control", "example-robot-data"))
    manifest = {"files": files, "versions": versions}
    (Path(out) / "MANIFEST.json").write_text(json.dumps(manifest, indent=2, sort_keys=True) + "\n")
    return manifest


if __name__ == "__main__":
    target = Path(sys.argv[1]) if len(sys.argv) > 1 else ASSETS_DIR
    print(f"exported {len(export_all(target)['files'])} files to {target}")
