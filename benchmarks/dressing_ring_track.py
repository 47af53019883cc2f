"""Where a dressing trial's neck ring went: its place about the head at every stored snapshot.

Reads a trial's ``recording.h5`` made with ``--snapshot-every S`` (``protocol run`` or
``benchmarks/dressing_sweep.py``) and prints, per snapshot, the ring's area centroid off the
head's axis (``ring_offset``), whether the ring encloses the axis (its winding number about it),
the ring's lowest and highest point and the shirt's highest point against the head's crown and
cut plane, and the MAN events (centring, opening found, descent, sweep, pull, release) between
snapshots. It answers at which step of the baseline the collar leaves the head.

Usage: ``python benchmarks/dressing_ring_track.py RUN/trials/trial_03/recording.h5``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

_EVENTS = ("opening_found", "descent", "floor_sweep", "floor_pull", "floor_twist", "open",
           "dressing_restart", "dressing_attempt", "head_contact", "head_collision")  # fmt: skip


def main() -> None:
    """Parse, read, print."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("recording", type=Path, help="a dressing trial's recording.h5")
    a = ap.parse_args()
    from clothlab.platform.head_scene import HeadPlacementCfg
    from clothlab.platform.recording import read_recording
    from clothlab.protocols.baselines.dressing import ring_offset
    from clothlab.protocols.dressed import dressing_state

    if not a.recording.is_file():
        ap.error(f"{a.recording} does not exist")
    rec = read_recording(a.recording)
    if rec.meta.get("task") != "dressing":
        ap.error(f"{a.recording} is not a dressing trial")
    times, snaps = rec.snapshots_time_s, rec.snapshots_positions
    if times is None or len(times) < 3:
        ap.error("the recording holds no periodic snapshots: rerun with --snapshot-every S")
    place = HeadPlacementCfg.from_dict(rec.meta["head"])
    planes = place.planes(rec.meta["table"]["height_m"])
    ring_idx = np.asarray(rec.meta["neck_ring"], dtype=int)
    events = [e for e in rec.events if e.kind in _EVENTS]
    print(f"{a.recording}: crown {planes['crown']:.3f} m, cut {planes['cut']:.3f} m; heights "
          "below are above the cut [cm]")  # fmt: skip
    print(" t [s] | ring centroid off axis x, y [cm] | encloses | ring z min–max | shirt top")
    k = 0
    for t, pos in zip(times, snaps, strict=True):
        while k < len(events) and events[k].time_s <= t + 1e-9:
            e = events[k]
            print(f"   {e.time_s:6.2f} {e.kind} {e.detail}")
            k += 1
        off = 100 * ring_offset(pos, ring_idx, place.xy_m)
        st = dressing_state(pos, ring_idx, place.xy_m, planes["cut"])
        ring_z = 100 * (pos[ring_idx, 2] - planes["cut"])
        print(f"{t:6.2f} | {off[0]:+6.1f} {off[1]:+6.1f} | {'yes' if st.encloses else 'no ':>3} "
              f"| {ring_z.min():+6.1f} {ring_z.max():+6.1f} | "
              f"{100 * st.highest_above_cut_m:+6.1f}")  # fmt: skip


if __name__ == "__main__":
    main()
