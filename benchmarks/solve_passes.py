"""How the wrist-force solves of a coarse trial converge: passes, steps, factorisations.

A profile of a coarse towel pg2 trial puts 54 % of its wall time in the equilibrium solves
(docs/performance.md). This benchmark runs that trial for a fixed wall-time budget with the
solver's inner methods wrapped, and counts:

- passes of ``_converge_residual`` that closed before the step cap, and those that hit it;
- Newton steps by what they did with the factorisation: reused it, refactored after a rejected
  step, refactored because the damping changed, or made the first one;
- the wall time of the passes.

With ``--precision float64`` the trial's solver takes the float64 path (exact Hessians,
Levenberg–Marquardt on the potential energy) instead of the default float32 one. With
``--trace FILE`` every solve is appended to a JSON-lines file as it finishes: the simulated time,
its wall time, whether it converged, its friction passes and Newton steps, and the balance error
against the weight, and how far the equilibrium lies from the simulated cloth — so a slow phase
shows while the run goes on. ``--solve-rate`` sets the episode's solve rate (default 100 Hz);
``--keep DIR`` keeps the trial's output (score sheet, recording), for a budget long enough to
finish it. With a trace, the results also count the solves by what the cloth touched (the
hands only, also the head, also the table or support: ``by_contacts``).

Usage: ``python benchmarks/solve_passes.py [--seconds 150] [--precision float32|float64]
[--solve-rate HZ] [--trace FILE] [--keep DIR] [--task T --start S --object O --strategy X
[--head sh|bh]] [--out FILE]``. Writes
``benchmarks/results/solve_passes-<host>.json`` and prints the counts. The trial is stopped when
the budget is spent (its output folder is temporary unless kept), so compare runs of the same
budget.
"""

from __future__ import annotations

import argparse
import collections
import contextlib
import dataclasses
import json
import socket
import tempfile
import time
from pathlib import Path

import numpy as np

RESULTS = Path(__file__).parent / "results"


class _Budget(Exception):
    """Raised inside the trial when the wall-time budget is spent."""


def profiled_trial(task="towel", start="pg2", obj="towel-big", strategy="towel-fold", head=None):
    """The trial the solver benchmarks run: by default the coarse big towel from pg2, the fold
    baseline; the tablecloth's is ``("tablecloth", "pg2", "tablecloth", "tablecloth-spread")``,
    a dressing one ``("dressing", "pg2", "hm-s", "dressing", "sh")``."""
    from clothlab.protocols.runner import RunCfg

    return RunCfg(task, start, obj, strategy, trials=1, preset="coarse", head=head)


def _wrap(
    counts: collections.Counter, passes: list, deadline: float, precision: str, trace,
    solve_rate_hz: float,
) -> None:  # fmt: skip
    from clothlab.platform import equilibrium as eq
    from clothlab.robots import episode

    step, conv = eq.EquilibriumSolver._newton_step, eq.EquilibriumSolver._converge
    solve, cfg_for = eq.EquilibriumSolver.solve, episode.equilibrium_cfg_for
    init = episode.Episode.__init__

    def newton_step(self, x, r, free, refactor, damping, radius):
        if self._lu is None:
            counts["step_first_factorisation"] += 1
        elif not np.array_equal(self._lu_free, free):
            counts["step_refactor_free_set_changed"] += 1
        elif refactor:  # float32 path only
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

    def traced_solve(self, held, *args, **kwargs):
        n0, t0 = len(passes), time.perf_counter()
        result = solve(self, held, *args, **kwargs)
        if trace is not None:
            row = {
                "t_sim_s": round(self.world.time_s, 4),
                "wall_s": round(time.perf_counter() - t0, 4),
                "converged": bool(result.converged),
                "passes": len(passes) - n0,
                "steps": int(sum(p[0] for p in passes[n0:])),
                "balance_over_weight": result.balance_error_N / result.weight_N,
                "groups": sorted(result.forces_N),
                "support": len(self._groups_now.get("support", ())),
                "displacement_m": result.displacement_max_m,
            }
            trace.write(json.dumps(row) + "\n")
            trace.flush()
        return result

    def cfg_with_precision(world, *_):
        return dataclasses.replace(cfg_for(world), precision=precision)

    def init_at_rate(self, *args, **kwargs):
        init(self, *args, **(kwargs | {"solve_rate_hz": solve_rate_hz}))

    eq.EquilibriumSolver._newton_step = newton_step
    eq.EquilibriumSolver._converge = converge
    eq.EquilibriumSolver.solve = traced_solve
    episode.equilibrium_cfg_for = cfg_with_precision
    episode.Episode.__init__ = init_at_rate


def run(
    seconds: float,
    precision: str = "float32",
    trace: Path | None = None,
    solve_rate_hz: float = 100.0,
    keep: Path | None = None,
    trial: tuple = ("towel", "pg2", "towel-big", "towel-fold"),
) -> dict:
    """Run the trial (task, start, object, strategy[, head]) for ``seconds`` of wall time; the
    counts."""
    from clothlab.protocols.runner import run_subtask

    counts: collections.Counter = collections.Counter()
    passes: list = []
    t0 = time.perf_counter()
    finished = False
    with contextlib.ExitStack() as stack:
        out = stack.enter_context(trace.open("w")) if trace else None
        _wrap(counts, passes, t0 + seconds, precision, out, solve_rate_hz)
        folder = keep or Path(stack.enter_context(tempfile.TemporaryDirectory())) / "run"
        with contextlib.suppress(_Budget):
            run_subtask(profiled_trial(*trial), folder)
            finished = True
    wall = time.perf_counter() - t0
    its = np.array([p[0] for p in passes]) if passes else np.zeros(0)
    times = np.array([p[1] for p in passes]) if passes else np.zeros(0)
    capped = sum(p[2] for p in passes)
    return {
        "benchmark": "solve_passes",
        "precision": precision,
        "solve_rate_hz": solve_rate_hz,
        "trial_finished": finished,
        "wall_s": wall,
        "passes": len(passes),
        "passes_at_cap": int(capped),
        "passes_closed": len(passes) - int(capped),
        "steps_per_pass_mean": float(its.mean()) if len(its) else 0.0,
        "pass_wall_s_mean": float(times.mean()) if len(times) else 0.0,
        "pass_wall_s_total": float(times.sum()),
        "steps": dict(counts),
    }


def by_contacts(trace: Path) -> dict:
    """A trace's solves by what the cloth touched: the hands only, also the head, also the
    table or support; for each, how many converged and their mean wall time."""
    rows = [json.loads(line) for line in trace.read_text().splitlines() if line.strip()]
    out: dict = {}
    for r in rows:
        kind = ("support" if "support" in r["groups"] else "head" if "head" in r["groups"]
                else "hands only")  # fmt: skip
        k = out.setdefault(kind, {"solves": 0, "converged": 0, "wall_s": 0.0, "from_s": None})
        k["solves"] += 1
        k["converged"] += int(r["converged"])
        k["wall_s"] += r["wall_s"]
        k["from_s"] = r["t_sim_s"] if k["from_s"] is None else k["from_s"]
    for k in out.values():
        k["wall_s_mean"] = k.pop("wall_s") / k["solves"]
    return out


def main() -> None:
    """Parse, run, write the JSON, print."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=150.0, help="wall-time budget (150)")
    ap.add_argument("--precision", choices=("float32", "float64"), default="float32",
                    help="the equilibrium solver's path (float32, the default)")  # fmt: skip
    ap.add_argument("--solve-rate", type=float, default=100.0, metavar="HZ",
                    help="the episode's equilibrium solve rate (100 Hz, the default)")  # fmt: skip
    ap.add_argument("--trace", type=Path, help="JSON-lines file of every solve, as it finishes")
    ap.add_argument("--keep", type=Path, metavar="DIR", help="keep the trial's output folder here")
    ap.add_argument("--task", default="towel", help="the trial's task (towel)")
    ap.add_argument("--start", default="pg2", help="its start configuration (pg2)")
    ap.add_argument("--object", default="towel-big", help="its cloth (towel-big)")
    ap.add_argument("--strategy", default="towel-fold", help="its strategy (towel-fold)")
    ap.add_argument("--head", choices=("sh", "bh"), help="Task 3: the head size")
    ap.add_argument("--out", type=Path, help="results file")
    a = ap.parse_args()
    from clothlab.platform.provenance import provenance

    if a.solve_rate <= 0:
        ap.error(f"--solve-rate must be positive, got {a.solve_rate}")
    trial = (a.task, a.start, a.object, a.strategy, a.head)
    row = run(a.seconds, a.precision, a.trace, a.solve_rate, a.keep, trial)
    row |= {"trial": list(trial), "provenance": provenance()}
    if a.trace:
        row["by_contacts"] = by_contacts(a.trace)
    out = a.out or RESULTS / f"solve_passes-{socket.gethostname()}.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(row, indent=2) + "\n")
    print(f"{row['passes']} passes in {row['wall_s']:.0f} s: {row['passes_at_cap']} at the step "
          f"cap, {row['passes_closed']} closed; {row['steps_per_pass_mean']:.1f} steps and "
          f"{row['pass_wall_s_mean'] * 1e3:.0f} ms per pass; steps: {row['steps']}")  # fmt: skip
    for kind, k in row.get("by_contacts", {}).items():
        print(f"  {kind} (from {k['from_s']:.1f} s): {k['converged']} of {k['solves']} solves "
              f"converged, {k['wall_s_mean']:.2f} s each")  # fmt: skip
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
