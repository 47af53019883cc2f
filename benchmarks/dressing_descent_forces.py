"""What the force solves read from a dressing trial's descent to its release (docs/dressing.md).

For each ``recording.h5`` given: the time from the last ``descent`` event to the first ``open``,
the largest force each hand's solves read (``true_force_world_*``: the solve's wrench, valid or
not), the head's (``head_force_world``), the balance the solves left open (``balance_error_N``)
and the share of valid samples (``force_converged``). The baseline's force guard acts on valid
readings only.

Usage: ``python benchmarks/dressing_descent_forces.py RUN/trials/trial_*/recording.h5``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np


def main() -> None:
    """Parse, read, print one line a recording."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("recordings", type=Path, nargs="+", help="trial recording.h5 files")
    a = ap.parse_args()
    from clothlab.platform.recording import read_recording

    for path in a.recordings:
        rec = read_recording(path)
        s, t = rec.series, rec.series["time_s"]
        descents = [e.time_s for e in rec.events if e.kind == "descent"]
        opens = [e.time_s for e in rec.events if e.kind == "open"]
        if not descents or not opens:
            print(f"{path}: no descent")
            continue
        t0, t1 = descents[-1], opens[0]
        m = (t >= t0) & (t <= t1)
        hands = [np.linalg.norm(s[f"true_force_world_{arm}"][m], axis=1).max()
                 for arm in ("left", "right")]  # fmt: skip
        head = np.linalg.norm(s["head_force_world"][m], axis=1).max()
        balance = s["balance_error_N"][m]
        print(f"{path}: {t1 - t0:.2f} s, hands {hands[0]:.1f} / {hands[1]:.1f} N, head "
              f"{head:.1f} N, balance open {balance.min():.2f}–{balance.max():.2f} N, valid "
              f"{100 * s['force_converged'][m].mean():.0f} %")  # fmt: skip


if __name__ == "__main__":
    main()
