"""Realistic score sheets for the renderer tests: a towel and a tablecloth sub-task."""

import csv
import shutil
import struct
import subprocess
import zlib

import pytest

from clothlab.protocols.quality import fold_error_percent, tablecloth_errors
from clothlab.protocols.results import (
    ForceStats,
    SegmentResult,
    TrialResult,
    only_successful,
    resolve_phases,
)
from clothlab.protocols.sheet import build_sheet
from clothlab.protocols.tasks import get_protocol

PROVENANCE = {
    "clothlab_version": "0.1.0",
    "git_revision": "0123456789abcdef0123456789abcdef01234567",
    "git_dirty": False,
    "python_version": "3.11.9",
    "python_implementation": "CPython",
    "platform": "Linux-x86_64",
    "timestamp_utc": "2025-01-01T00:00:00+00:00",
    "packages": {"newton": "0.1.0", "openpyxl": "3.1.5"},
}
TOWEL_AREAS = ((0.5, 0.26), (0.26, 0.135), (0.135, 0.07))  # m², per fold
# towel trial → per fold raw outcome; trial 2 drops the second grasp of fold 2, trial 3 fails fold 1
TOWEL_RAW = {
    1: [{"MAN": True}] * 3,
    2: [{"MAN": True}, {"GR1": True, "GR2": False}, {}],
    3: [{"MAN": False}, {}, {}],
    4: [{"MAN": True}] * 3,
    5: [{"MAN": True}, {"MAN": True}, {"GR1": True, "GR2": True, "MAN": False}],
}
DROPS_M = (0.42, 0.385, 0.35, 0.63, 0.37, 0.55)
TABLE = (1.20, 0.70, 0.75)
CLOTH = (2.40, 1.45)


def forces(scale: float) -> dict[str, ForceStats]:
    return {
        "left": ForceStats(0.4 * scale, 3.0 * scale, 7.0 * scale),
        "right": ForceStats(0.5 * scale, 3.2 * scale, 7.5 * scale),
    }


def towel_trial(start: str, trial: int, raw: list[dict]) -> TrialResult:
    spec = get_protocol("towel")
    existing = [spec.phases(start, i) for i in range(3)]
    segments = []
    for i, phases in enumerate(resolve_phases(existing, raw)):
        before, after = TOWEL_AREAS[i]
        after += 0.002 * trial
        seg = SegmentResult(
            phases=phases,
            measurements={"area_before_m2": before, "area_after_m2": after} if raw[i] else {},
            quality={"fold_error_percent": fold_error_percent(before, after)},
            time_s=20.0 + trial + 5 * i,
            forces=forces(1 + 0.1 * trial) if "MAN" in raw[i] else {},
            notes=() if phases["MAN"] else ("MAN failed: fold not flat",),
        )
        segments.append(only_successful(seg))
    return TrialResult(
        "towel",
        "towel-big",
        start,
        "towel-fold",
        trial,
        1000 + trial,
        tuple(segments),
        planned_grasps={"g1": [0.0, 0.0], "g2": [0.0, 0.5]},
    )


def make_towel_sheet(start: str = "pg2", new_assumptions: tuple[str, ...] = ()) -> dict:
    trials = [towel_trial(start, n, raw) for n, raw in TOWEL_RAW.items()]
    files = {
        "1": {
            "snapshots": ["trial1/snap_0.png", "trial1/snap_1.png"],
            "grasps": "trial1/grasps.png",
            "forces": "trial1/forces.png",
            "video": "trial1/video.mp4",
            "recording": "trial1/recording.h5",
            "final": "trial1/final.png",
        },
        "2": {"snapshots": ["trial2/snap_missing.png"]},
    }
    return build_sheet(
        get_protocol("towel"),
        object_name="towel-big",
        object_size_m=(1.0, 0.5),
        table_size_m=TABLE,
        start=start,
        strategy="towel-fold",
        team="panda-pair",
        assumptions=frozenset({"table_position", "cloth_dimensions"}),
        new_assumptions=new_assumptions,
        trials=trials,
        config={"preset": "fast", "trials": 5},
        provenance=PROVENANCE,
        files=files,
    )


def tablecloth_trial(start: str, trial: int) -> TrialResult:
    spec = get_protocol("tablecloth")
    raw = {3: {"GR1": True, "GR2": False}, 5: {"GR1": True, "GR2": True, "MAN": False}}
    (phases,) = resolve_phases([spec.phases(start)], [raw.get(trial, {"MAN": True})])
    h = {f"h{i + 1}": d + 0.01 * trial * (i == 0) for i, d in enumerate(DROPS_M)}
    e = tablecloth_errors(h, TABLE[0], TABLE[1], *CLOTH)
    seg = only_successful(
        SegmentResult(
            phases=phases,
            measurements=h,
            quality={"rotation": e.rotation, "length": e.length, "width": e.width},
            time_s=60.0 + trial,
            forces=forces(1.0) if trial != 3 else {},  # 3 never reached MAN
        )
    )
    return TrialResult(
        "tablecloth",
        "tablecloth",
        start,
        "tablecloth-spread",
        trial,
        2000 + trial,
        (seg,),
        planned_grasps={"c1": [0.0, 0.0]},
    )


def make_tablecloth_sheet(start: str = "pg1", n: int = 5) -> dict:
    return build_sheet(
        get_protocol("tablecloth"),
        object_name="tablecloth",
        object_size_m=CLOTH,
        table_size_m=TABLE,
        start=start,
        strategy="tablecloth-spread",
        team="tiago-pair",
        assumptions=frozenset({"table_position", "cloth_position", "illumination"}),
        new_assumptions=("cloth starts flat on the table",),
        trials=[tablecloth_trial(start, t) for t in range(1, n + 1)],
        config={"preset": "fast"},
        provenance=PROVENANCE,
    )


def png_bytes(w: int = 4, h: int = 3) -> bytes:
    """A valid grey RGB PNG, written by hand (no imaging library)."""

    def chunk(kind: bytes, data: bytes) -> bytes:
        return (
            struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
        )

    raw = b"".join(b"\x00" + b"\x80\x80\x80" * w for _ in range(h))
    return (
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
        + chunk(b"IDAT", zlib.compress(raw))
        + chunk(b"IEND", b"")
    )


@pytest.fixture
def towel_sheet() -> dict:
    return make_towel_sheet()


@pytest.fixture
def tablecloth_sheet() -> dict:
    return make_tablecloth_sheet()


@pytest.fixture
def png_data() -> bytes:
    return png_bytes()


@pytest.fixture
def towel_factory():
    return make_towel_sheet


@pytest.fixture
def tablecloth_factory():
    return make_tablecloth_sheet


@pytest.fixture
def run_dir(tmp_path):
    """A run folder holding trial 1's images and video (trial 2's snapshot is missing)."""
    (tmp_path / "trial1").mkdir()
    for name in ("snap_0.png", "snap_1.png", "grasps.png", "forces.png", "final.png"):
        (tmp_path / "trial1" / name).write_bytes(png_bytes())
    (tmp_path / "trial1" / "video.mp4").write_bytes(b"\x00\x00\x00\x18ftypmp42")
    return tmp_path


@pytest.fixture
def recompute(tmp_path):
    """``recompute(xlsx)``: the workbook as LibreOffice computes it (headless CSV export of its
    first sheet), as rows of strings. Needs ``soffice`` (``make test-all`` installs it)."""

    def run(xlsx) -> list[list[str]]:
        soffice = shutil.which("soffice")
        assert soffice, "LibreOffice is not installed (apt-get install libreoffice-calc)"
        subprocess.run(
            [soffice, "--headless", f"-env:UserInstallation=file://{tmp_path}/lo-profile",
             "--convert-to", "csv", "--outdir", str(tmp_path), str(xlsx)],
            check=True, capture_output=True, timeout=180,
        )  # fmt: skip
        with (tmp_path / f"{xlsx.stem}.csv").open() as f:
            return list(csv.reader(f))

    return run
