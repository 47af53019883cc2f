"""Where a protocol trial's wall time goes, second by simulated second: physics and force solves.

Runs one trial (default: the coarse big towel from pg2 with the fold baseline, the trial the
solver benchmarks use) with the world's frame step and the equilibrium solve timed, and prints,
per simulated second, the frames and their physics time, the solves, their time and how many
converged. The last line splits the whole wall time into physics, solves and the rest (control,
IK, sensors, recording, pictures); then each segment's outcome (phases, measurements, the
wrist forces and their converged fraction). Writes the timings and the outcome to JSON.

Usage: ``python benchmarks/trial_phases.py [--task towel --start pg2 --object towel-big
--strategy towel-fold --preset coarse] [--head sh|bh] [--out FILE]``; the dressing trial:
``--task dressing --object hm-s --strategy dressing --head sh``. Run it on an idle core: the
figures are wall times.
"""

from __future__ import annotations

import argparse
import json
import socket
import tempfile
import time
from pathlib import Path

import numpy as np

RESULTS = Path(__file__).parent / "results"


def timed_trial(
    task: str, start: str, obj: str, strategy: str, preset: str, head: str | None = None
) -> dict:
    """Run the trial with its frames and solves timed; the timings and the whole wall time."""
    from clothlab.platform import equilibrium, world
    from clothlab.protocols.runner import RunCfg, run_subtask

    frames, solves = [], []
    step, solve = world.ClothWorld.step_frame, equilibrium.EquilibriumSolver.solve

    def timed_step(self):
        t0 = time.perf_counter()
        step(self)
        frames.append((self.time_s, time.perf_counter() - t0))

    def timed_solve(self, *args, **kwargs):
        t0 = time.perf_counter()
        out = solve(self, *args, **kwargs)
        solves.append((self.world.time_s, time.perf_counter() - t0, bool(out.converged)))
        return out

    world.ClothWorld.step_frame = timed_step
    equilibrium.EquilibriumSolver.solve = timed_solve
    try:
        cfg = RunCfg(task, start, obj, strategy, trials=1, preset=preset, head=head)
        t0 = time.perf_counter()
        with tempfile.TemporaryDirectory() as tmp:
            run_subtask(cfg, Path(tmp) / "run")
            wall = time.perf_counter() - t0
            result = json.loads((Path(tmp) / "run/trials/trial_01/result.json").read_text())
    finally:
        world.ClothWorld.step_frame, equilibrium.EquilibriumSolver.solve = step, solve
    trial = {"task": task, "start": start, "object": obj, "strategy": strategy, "preset": preset,
             "head": head}  # fmt: skip
    outcome = [{k: seg[k] for k in ("phases", "success", "measurements", "forces", "notes")}
               for seg in result["segments"]]  # fmt: skip
    return {"trial": trial, "wall_s": wall, "outcome": outcome, "frames": frames,
            "solves": solves}  # fmt: skip


def table(row: dict) -> list[str]:
    """Per simulated second: frames, physics, solves (converged), solve time; then the totals."""
    f = np.array(row["frames"]).reshape(-1, 2)
    s = np.array(row["solves"], dtype=float).reshape(-1, 3)
    lines = ["sim s | frames | physics s (ms/frame) | solves (converged) | solve s"]
    for a in range(int(np.ceil(f[:, 0].max())) if len(f) else 0):
        m, ms = (f[:, 0] >= a) & (f[:, 0] < a + 1), (s[:, 0] >= a) & (s[:, 0] < a + 1)
        per = 1e3 * f[m, 1].mean() if m.any() else 0.0
        ok = int(s[ms, 2].sum())
        lines.append(f"{a:2d}-{a + 1:<2d} | {m.sum():5d} | {f[m, 1].sum():7.1f} ({per:5.1f}) | "
                     f"{ms.sum():4d} ({ok:3d}) | {s[ms, 1].sum():6.1f}")  # fmt: skip
    phys, sol = float(f[:, 1].sum()), float(s[:, 1].sum())
    lines.append(f"wall {row['wall_s']:.1f} s = physics {phys:.1f} + solves {sol:.1f} + rest "
                 f"{row['wall_s'] - phys - sol:.1f}; {len(s)} solves, {int(s[:, 2].sum())} "
                 f"converged")  # fmt: skip
    return lines


def main() -> None:
    """Parse, run, print the table, write the JSON."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--task", default="towel")
    ap.add_argument("--start", default="pg2")
    ap.add_argument("--object", default="towel-big")
    ap.add_argument("--strategy", default="towel-fold")
    ap.add_argument("--preset", default="coarse")
    ap.add_argument("--head", choices=("sh", "bh"), help="Task 3: the head size")
    ap.add_argument("--out", type=Path, help="results file")
    a = ap.parse_args()
    from clothlab.platform.provenance import provenance

    row = timed_trial(a.task, a.start, a.object, a.strategy, a.preset, a.head)
    row["provenance"] = provenance()
    print("\n".join(table(row)))
    for k, seg in enumerate(row["outcome"]):
        forces = {m: f"{f['avg_N']:.2f} N avg, {f['converged_fraction']:.0%} converged"
                  for m, f in seg["forces"].items()}  # fmt: skip
        print(f"segment {k + 1}: phases {seg['phases']}, success {seg['success']}, "
              f"{seg['measurements']}, {forces}")  # fmt: skip
    out = a.out or RESULTS / f"trial_phases-{socket.gethostname()}.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(row) + "\n")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
