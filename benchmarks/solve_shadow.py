"""Two equilibrium solvers on the same inputs: a solver change's cost and how far readings move.

The coarse towel-big pg2 trial runs as usual (its own solver drives the trial: slips, back-off).
From simulated time ``--from`` on, every solve of the trial is repeated by two shadow solvers of
the same settings (``--precision``, default float64), each warm-started from its own previous
answer:

- ``base``: the solver module as it was at git revision ``--base`` (default ``HEAD``);
- ``work``: the solver module of the working tree.

For ``--solves`` solves it prints both solvers' wall time, iterations and convergence, and the
largest difference of a hand's force between them; at the end the totals. With identical code
the two agree exactly; a change of round-off only (a different factorisation) shows how much
the readings depend on the solver's path (docs/forces.md, Limits).

Usage: ``python benchmarks/solve_shadow.py [--from 1.0] [--solves 15] [--base REV]
[--precision float64] [--reaction-tolerance N]``. Writes
``benchmarks/results/solve_shadow-<host>.json``.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import importlib.util
import json
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

RESULTS = Path(__file__).parent / "results"
MODULE = "src/clothlab/platform/equilibrium.py"


class _Done(Exception):
    """Raised inside the trial once the shadow solves are counted."""


def _module_at(rev: str, tmp: Path):
    """The solver module as it was at git revision ``rev``."""
    root = Path(__file__).resolve().parents[1]
    text = subprocess.run(
        ["git", "show", f"{rev}:{MODULE}"], cwd=root, check=True, capture_output=True, text=True
    ).stdout
    path = tmp / "equilibrium_base.py"
    path.write_text(text)
    spec = importlib.util.spec_from_file_location("equilibrium_base", path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod  # dataclasses look their module up
    spec.loader.exec_module(mod)
    return mod


def run(t_from: float, solves: int, base: str, precision: str, tol: float | None) -> dict:
    """Run the trial until ``solves`` shadow solves are done; return the rows and totals."""
    from clothlab.platform import equilibrium as work
    from clothlab.protocols.runner import run_subtask
    from solve_passes import profiled_trial

    rows: list[dict] = []
    shadows: dict = {}
    solve = work.EquilibriumSolver.solve

    def shadowed(self, held, *args, **kwargs):
        result = solve(self, held, *args, **kwargs)
        if self.world.time_s < t_from:
            return result
        if not shadows:
            cfg = dataclasses.replace(self.cfg, precision=precision, reaction_tolerance_n=tol)
            shadows["base"] = base_mod.EquilibriumSolver(self.world, cfg)
            shadows["work"] = work.EquilibriumSolver(self.world, cfg)
        row = {"t_sim_s": round(self.world.time_s, 4)}
        out = {}
        for name, s in shadows.items():
            t0 = time.perf_counter()
            # the working tree's solve unwrapped (the class now carries this wrapper)
            fn = solve if name == "work" else type(s).solve
            out[name] = r = fn(s, held, *args, **kwargs)
            row[name] = {
                "wall_s": time.perf_counter() - t0,
                "iterations": int(r.iterations),
                "converged": bool(r.converged),
                "residual_max_N": float(r.residual_max_N),
            }
        hands = [g for g in out["base"].forces_N if g != "support" and g in out["work"].forces_N]
        diff = [np.abs(out["base"].forces_N[g] - out["work"].forces_N[g]).max() for g in hands]
        row["force_diff_max_N"] = float(max(diff, default=0.0))
        rows.append(row)
        b, w = row["base"], row["work"]
        print(
            f"t={row['t_sim_s']:.3f}  base {b['wall_s']:.2f} s it {b['iterations']} "
            f"conv {b['converged']}  work {w['wall_s']:.2f} s it {w['iterations']} "
            f"conv {w['converged']}  |dF| {row['force_diff_max_N']:.3g} N",
            flush=True,
        )
        if len(rows) >= solves:
            raise _Done
        return result

    cfg = profiled_trial()
    with tempfile.TemporaryDirectory() as tmp:
        base_mod = _module_at(base, Path(tmp))
        work.EquilibriumSolver.solve = shadowed
        try:
            with contextlib.suppress(_Done):
                run_subtask(cfg, Path(tmp) / "run")
        finally:
            work.EquilibriumSolver.solve = solve
    diffs = np.array([r["force_diff_max_N"] for r in rows])
    both = [r for r in rows if r["base"]["converged"] and r["work"]["converged"]]
    return {
        "benchmark": "solve_shadow",
        "from_s": t_from,
        "base": base,
        "precision": precision,
        "reaction_tolerance_n": tol,
        "solves": len(rows),
        "wall_s": {k: float(sum(r[k]["wall_s"] for r in rows)) for k in ("base", "work")},
        "converged": {k: int(sum(r[k]["converged"] for r in rows)) for k in ("base", "work")},
        "force_diff_N": {
            "median": float(np.median(diffs)) if len(diffs) else None,
            "max": float(diffs.max()) if len(diffs) else None,
            "median_both_converged": (
                float(np.median([r["force_diff_max_N"] for r in both])) if both else None
            ),
        },
        "rows": rows,
    }


def main() -> None:
    """Parse, run, write the JSON, print the totals."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--from",
        dest="t_from",
        type=float,
        default=1.0,
        help="simulated time of the first shadowed solve [s] (1.0: the carry)",
    )
    ap.add_argument("--solves", type=int, default=15, help="shadowed solves (15)")
    ap.add_argument("--base", default="HEAD", help="git revision of the base solver (HEAD)")
    ap.add_argument("--precision", choices=("float32", "float64"), default="float64")
    ap.add_argument("--reaction-tolerance", type=float, help="reaction_tolerance_n [N] (float64)")
    ap.add_argument("--out", type=Path, help="results file")
    a = ap.parse_args()
    from clothlab.platform.provenance import provenance

    row = run(a.t_from, a.solves, a.base, a.precision, a.reaction_tolerance)
    row["provenance"] = provenance()
    out = a.out or RESULTS / f"solve_shadow-{socket.gethostname()}.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(row, indent=2) + "\n")
    print(f"{row['solves']} solves: wall {row['wall_s']}, converged {row['converged']}, "
          f"force differences {row['force_diff_N']}")  # fmt: skip
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
