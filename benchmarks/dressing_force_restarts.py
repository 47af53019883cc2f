"""Did each force restart of a dressing trial act on a measurement? Reads ``recording.h5`` files.

The baseline restarts an attempt when an end-effector force exceeds its limit, and it must act
on measurements only (a converged solve's reading, or one with nothing held; docs/forces.md).
For every ``dressing_restart`` event on force this prints the larger hand force of the last
sample before it, whether that sample was a measurement, and the larger hand force of the last
measurement in MAN before it. A restart whose last measurement is under the limit acted on an
unconverged reading (the fault mended on 2026-12-24 night).

Usage: ``python benchmarks/dressing_force_restarts.py REC [REC ...] [--limit 15]``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np


def force_restarts(path: Path, limit_n: float) -> list[str]:
    """One line per restart of the trial: its reason and, for force, what it acted on."""
    from clothlab.platform.recording import read_recording

    rec = read_recording(path)
    s = rec.series
    t, valid = s["time_s"], s["force_converged"].astype(bool)
    hands = [k.removeprefix("ee_force_estimate_world_") for k in s
             if k.startswith("ee_force_estimate_world_")]  # fmt: skip
    f = np.max([np.linalg.norm(s[f"ee_force_estimate_world_{h}"], axis=1) for h in hands], 0)
    man = [e.time_s for e in rec.events
           if e.kind == "phase_start" and e.detail.get("phase") == "MAN"]  # fmt: skip
    lines = []
    for e in rec.events:
        if e.kind != "dressing_restart":
            continue
        if e.detail.get("reason") != "force":
            lines.append(f"{e.time_s:7.2f} s  {e.detail.get('reason')}")
            continue
        k = max(1, int(np.searchsorted(t, e.time_s)))
        before = np.flatnonzero(valid[:k] & (t[:k] >= (man[0] if man else 0.0)))
        last = f"{f[before[-1]]:.1f} N at {t[before[-1]]:.2f} s" if before.size else "none"
        flag = (
            "  <- not a measurement over the limit"
            if not before.size or f[before[-1]] <= limit_n
            else ""
        )
        now = "measured" if valid[k - 1] else "unconverged"
        lines.append(f"{e.time_s:7.2f} s  force: now {f[k - 1]:.1f} N ({now}), "
                     f"last measurement {last}{flag}")  # fmt: skip
    return lines


def main() -> None:
    """Parse, read, print."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("recordings", type=Path, nargs="+", help="dressing trials' recording.h5")
    ap.add_argument("--limit", type=float, default=15.0, help="the restart limit [N] (15)")
    a = ap.parse_args()
    for p in a.recordings:
        if not p.is_file():
            ap.error(f"{p} does not exist")
        lines = force_restarts(p, a.limit)
        print(f"{p}: {len(lines)} restart(s)")
        for line in lines:
            print("  " + line)


if __name__ == "__main__":
    main()
