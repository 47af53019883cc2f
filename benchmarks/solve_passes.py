"""How the wrist-force solves of a coarse trial converge: passes, steps, factorisations.

A profile of a coarse towel pg2 trial puts 54 % of its wall time in the equilibrium solves
(docs/performance.md). This benchmark runs that trial for a fixed wall-time budget with the
solver's inner methods wrapped, and counts:

- passes of ``_converge_residual`` that closed before the step cap, and those that hit it;
- Newton steps by what they did with the factorisation: reused it, refactored after a rejected
  step, refactored because the damping changed, or made the first one;
- the wall time of the passes.

Usage: ``python benchmarks/solve_passes.py [--seconds 150] [--out FILE]``. Writes
``benchmarks/results/solve_passes-<host>.json`` and prints the counts. The trial is stopped when
the budget is spent (its output folder is temporary), so compare runs of the same budget.
"""

from __future__ import annotations

import argparse
import collections
import contextlib
import json
import socket
import tempfile
import time
from pathlib import Path

import numpy as np

RESULTS = Path(__file__).parent / "results"


class _Budget(Exception):
    """Raised inside the trial when the wall-time budget is spent."""


def _wrap(counts: collections.Counter, passes: list, deadline: float) -> None:
    from clothlab.platform import equilibrium as eq

    step, conv = eq.EquilibriumSolver._newton_step, eq.EquilibriumSolver._converge_residual

    def newton_step(self, x, r, free, refactor, damping, radius):
        if self._lu is None:
            counts["step_first_factorisation"] += 1
        elif refactor:
            counts["step_refactor_after_rejection"] += 1
        elif self._lu_damping != damping:
            counts["step_refactor_damping_changed"] += 1
        else:
            counts["step_reused_factorisation"] += 1
        return step(self, x, r, free, refactor, damping, radius)

    def converge(self, x, fixed, external, reuse):
        if time.perf_counter() > deadline:
            raise _Budget
        t0 = time.perf_counter()
        out = conv(self, x, fixed, external, reuse)
        capped = out[2] == self.cfg.iterations
        passes.append((out[2], time.perf_counter() - t0, capped))
        return out

    eq.EquilibriumSolver._newton_step = newton_step
    eq.EquilibriumSolver._converge_residual = converge


def run(seconds: float) -> dict:
    """Run the trial for ``seconds`` of wall time and return the counts."""
    from clothlab.protocols.runner import RunCfg, run_subtask

    counts: collections.Counter = collections.Counter()
    passes: list = []
    t0 = time.perf_counter()
    _wrap(counts, passes, t0 + seconds)
    cfg = RunCfg("towel", "pg2", "towel-big", "towel-fold", trials=1, preset="coarse")
    with tempfile.TemporaryDirectory() as tmp, contextlib.suppress(_Budget):
        run_subtask(cfg, Path(tmp) / "run")
    wall = time.perf_counter() - t0
    its = np.array([p[0] for p in passes]) if passes else np.zeros(0)
    times = np.array([p[1] for p in passes]) if passes else np.zeros(0)
    capped = sum(p[2] for p in passes)
    return {
        "benchmark": "solve_passes",
        "wall_s": wall,
        "passes": len(passes),
        "passes_at_cap": int(capped),
        "passes_closed": len(passes) - int(capped),
        "steps_per_pass_mean": float(its.mean()) if len(its) else 0.0,
        "pass_wall_s_mean": float(times.mean()) if len(times) else 0.0,
        "pass_wall_s_total": float(times.sum()),
        "steps": dict(counts),
    }


def main() -> None:
    """Parse, run, write the JSON, print."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=150.0, help="wall-time budget (150)")
    ap.add_argument("--out", type=Path, help="results file")
    a = ap.parse_args()
    from clothlab.platform.provenance import provenance

    row = run(a.seconds) | {"provenance": provenance()}
    out = a.out or RESULTS / f"solve_passes-{socket.gethostname()}.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(row, indent=2) + "\n")
    print(f"{row['passes']} passes in {row['wall_s']:.0f} s: {row['passes_at_cap']} at the step "
          f"cap, {row['passes_closed']} closed; {row['steps_per_pass_mean']:.1f} steps and "
          f"{row['pass_wall_s_mean'] * 1e3:.0f} ms per pass; steps: {row['steps']}")  # fmt: skip
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
