"""Idle towel trials one after another and as one batch, every frame timed by its stepping.

Runs ``--trials`` idle small-towel pg2 trials (coarse; the towel held up by two corners) through
the runner twice, sequentially and as one ``--batch``, with ``ClothWorld.step_frame`` timed.
Prints both wall times and, per kind of world (single or batch) and self-contact state, the
frames and their mean time: where a CPU batch's frame goes, and whether its gate let it step
without self-contact (docs/performance.md, "Self-contact gating in a batch"). To compare code
revisions, run it with ``PYTHONPATH`` pointing at each one's ``src``, one process at a time.

Usage: ``python benchmarks/batch_gate_frames.py [--trials 4] [--out FILE]``.
"""

from __future__ import annotations

import argparse
import collections
import json
import tempfile
import time
from pathlib import Path


def main() -> None:
    """Run, time, print."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=4, help="idle trials (default 4)")
    ap.add_argument("--out", type=Path, default=None, help="also write the figures as JSON")
    a = ap.parse_args()
    if a.trials < 1:
        ap.error(f"--trials must be at least 1, got {a.trials}")
    from clothlab.platform import world
    from clothlab.platform.provenance import provenance
    from clothlab.protocols.runner import RunCfg, run_subtask

    frames, spent = collections.Counter(), collections.Counter()
    step = world.ClothWorld.step_frame

    def timed(self):
        t = time.perf_counter()
        step(self)
        key = f"{type(self).__name__}, self-contact {'on' if self.self_contact_active else 'off'}"
        frames[key] += 1
        spent[key] += time.perf_counter() - t

    world.ClothWorld.step_frame = timed
    cfg = RunCfg("towel", "pg2", "towel-small", "idle", trials=a.trials, preset="coarse")
    try:
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            run_subtask(cfg, Path(tmp) / "sequential")
            sequential = time.perf_counter() - t0
            t0 = time.perf_counter()
            run_subtask(cfg, Path(tmp) / "batch", batch=a.trials)
            batched = time.perf_counter() - t0
    finally:
        world.ClothWorld.step_frame = step
    rows = [{"world": k, "frames": frames[k], "ms_per_frame": 1000.0 * spent[k] / frames[k]}
            for k in frames]  # fmt: skip
    print(f"{a.trials} trials: {sequential:.1f} s one after another, {batched:.1f} s as a batch "
          f"({sequential / batched:.2f}×)")  # fmt: skip
    for r in rows:
        print(f"  {r['world']}: {r['frames']} frames, {r['ms_per_frame']:.2f} ms each")
    if a.out:
        out = {"trials": a.trials, "sequential_wall_s": sequential, "batched_wall_s": batched,
               "frames": rows, "provenance": provenance()}  # fmt: skip
        a.out.write_text(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
