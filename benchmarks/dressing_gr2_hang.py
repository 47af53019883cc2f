"""Where does the other neck point hang when GR2 pinches? Offsets from the held neck point.

GR2's blind pinch (``dressing.gr2_pinch``) goes to a fixed offset from the left hand, in units
of the neck width A, per start. After GR1's carry (cr, ft,
fd) the shirt hangs from a patch caught lying on the table, so it may hang otherwise. This reads
dressing trials' ``recording.h5`` files made with ``--snapshot-every S`` and prints, for every
snapshot from GR2's start to its close, the other neck point's offset from the held one (the
one GR1 pinched; pg1: the setup's left neck point; x, y, z in A), the offset's azimuth and the
distance from it of the start's blind pinch [A].

Usage: ``python benchmarks/dressing_gr2_hang.py REC [REC ...] [--json FILE]``.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np


def gr2_hang(path: Path) -> dict:
    """The snapshots of one trial's GR2: times and the other neck point's offsets from the held one
    [A]."""
    from clothlab.cloth.resolution import get_resolution
    from clothlab.cloth.tshirt import get_tshirt, tshirt_mesh_for
    from clothlab.platform.recording import read_recording
    from clothlab.protocols.baselines.dressing import gr2_pinch

    rec = read_recording(path)
    meta = rec.meta
    if meta.get("task") != "dressing":
        raise SystemExit(f"{path} is not a dressing trial")
    shirt = get_tshirt(meta["object"])
    mesh = tshirt_mesh_for(shirt, get_resolution(meta["preset"]))
    held, other = mesh.vertex("neck_left"), mesh.vertex("neck_right")  # pg1's setup hold
    gr1 = [e for e in rec.events if e.kind == "grasp_target" and e.detail.get("phase") == "GR1"]
    if gr1:  # a lying start: the neck point GR1 pinched (its −x one, the mesh's left or right)
        aim = np.asarray(gr1[0].detail["position_m"], dtype=float)
        closes = [e.time_s for e in rec.events if e.kind == "close"]
        k = int(np.argmin(np.abs(rec.snapshots_time_s - (closes[0] if closes else 0.0))))
        p = rec.snapshots_positions[k]
        if np.linalg.norm(p[other] - aim) < np.linalg.norm(p[held] - aim):
            held, other = other, held
    starts = [
        e.time_s for e in rec.events if e.kind == "phase_start" and e.detail.get("phase") == "GR2"
    ]
    if not starts:
        return {"recording": str(path), "start": meta.get("start"), "gr2": False}
    t0 = starts[0]
    closes = [e.time_s for e in rec.events if e.kind == "close" and e.time_s >= t0
              and e.detail.get("member") == "right"]  # fmt: skip
    t1 = closes[0] if closes else t0 + 10.0
    pinch = np.asarray(gr2_pinch(meta["start"]).offset_a)
    rows = []
    for t, pos in zip(rec.snapshots_time_s, rec.snapshots_positions, strict=True):
        if t0 - 1e-6 <= t <= t1 + 1e-6:
            d = (pos[other].astype(float) - pos[held]) / shirt.neck_width_m
            rows.append({"time_s": float(t), "offset_A": d.round(3).tolist(),
                         "azimuth_deg": float(np.degrees(np.arctan2(d[1], d[0]))),
                         "target_miss_A": float(np.linalg.norm(d - pinch))})  # fmt: skip
    return {"recording": str(path), "start": meta.get("start"), "gr2": True,
            "gr2_start_s": t0, "right_close_s": closes[0] if closes else None,
            "target_A": pinch.tolist(), "snapshots": rows}  # fmt: skip


def main() -> None:
    """Parse, read, print."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("recordings", type=Path, nargs="+", help="dressing trials' recording.h5")
    ap.add_argument("--json", type=Path, help="write the offsets here")
    a = ap.parse_args()
    out = []
    for p in a.recordings:
        if not p.is_file():
            ap.error(f"{p} does not exist")
        h = gr2_hang(p)
        out.append(h)
        if not h["gr2"]:
            print(f"{p} [{h['start']}]: no GR2")
            continue
        print(f"{p} [{h['start']}]: GR2 from {h['gr2_start_s']:.2f} s, right close at "
              f"{h['right_close_s']}; target {np.round(h['target_A'], 2).tolist()} A")  # fmt: skip
        for r in h["snapshots"]:
            print(f"  {r['time_s']:7.2f} s  offset {r['offset_A']} A  azimuth "
                  f"{r['azimuth_deg']:+6.1f}°  miss {r['target_miss_A']:.2f} A")  # fmt: skip
    if a.json:
        a.json.write_text(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
