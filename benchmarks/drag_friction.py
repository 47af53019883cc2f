"""A physical truth for a dragged cloth's hold force: Coulomb friction, μ·m·g.

The wrist-force solves rarely converge while cloth is dragged over the table (docs/forces.md),
and where float64 solves do converge they read several times what float32 ones read
(docs/performance.md). This benchmark drags the small towel, lying flat on the table, by one
whole edge (all its vertices held, as a clamp would), straight away from the towel at a constant
slow speed, and compares the held edge's reaction along the pull with the friction the sliding
towel must feel: ``μ g (m − m_held)`` with Newton's mixed friction ``μ = sqrt(μ_cloth · μ_table)``
(the held vertices are off the table: the anchors carry their weight); air drag at this speed is
under 1 % of it. It reports, per solve precision, how many solves converged and what they read,
and the towel's mean speed along the pull (a towel still sticking in part would read less than
full sliding friction).

Usage: ``python benchmarks/drag_friction.py [--speed 0.05] [--seconds 1.5] [--rate 25]``.
Writes ``benchmarks/results/drag_friction-<host>.json`` and prints a table.
"""

from __future__ import annotations

import argparse
import json
import socket
from pathlib import Path

import numpy as np

RESULTS = Path(__file__).parent / "results"


def run(speed: float, seconds: float, rate_hz: float) -> dict:
    """Drag the towel and solve its hold force at ``rate_hz`` with both precisions."""
    from clothlab.cloth.objects import get_object
    from clothlab.cloth.settle import cloth_mesh
    from clothlab.cloth.start import StartCfg, flat_on_table
    from clothlab.platform.equilibrium import EquilibriumCfg, EquilibriumSolver
    from clothlab.platform.scene import SceneCfg
    from clothlab.platform.world import ClothWorld

    scene = SceneCfg(cloth=get_object("towel-small"))
    mesh = cloth_mesh(scene)
    w = ClothWorld(scene, mesh, flat_on_table(mesh, scene.table, np.random.default_rng(0),
                                               StartCfg()))  # fmt: skip
    w.step_frames(100)  # settle on the table
    pos = w.positions()
    uv = mesh.rest_uv
    edge = np.flatnonzero(np.isclose(uv[:, 0], uv[:, 0].min()))  # the whole u = 0 edge
    away = pos[edge, :2].mean(axis=0) - pos[:, :2].mean(axis=0)  # outwards, in the table plane
    away = np.r_[away / np.linalg.norm(away), 0.0]
    w.anchor("pull", edge)
    targets = w.positions()[edge]
    mu = float(np.sqrt(scene.resolved_material.friction * scene.table.friction))
    weight = float(w.cloth_mass_kg * scene.gravity_m_s2)
    dt = w.clock.frame_dt_s
    every = max(1, round(1.0 / (rate_hz * dt)))
    solvers = {p: EquilibriumSolver(w, EquilibriumCfg(precision=p)) for p in ("float32", "float64")}
    rows = []
    v_prev = w.velocities()
    for k in range(round(seconds / dt)):
        targets = targets + speed * dt * away
        w.move_anchor("pull", targets)
        w.step_frame()
        v_now = w.velocities()
        if k % every == 0 and w.time_s > 0.3:  # past the start of the slide
            a = (v_now - v_prev) / dt
            row = {"t_s": w.time_s, "speed_m_s": float((v_now @ away).mean())}
            for p, eq in solvers.items():
                r = eq.solve({"pull": edge}, accelerations=a, velocities=v_prev, warm_start=True)
                f = np.asarray(r.forces_N["pull"], dtype=float)
                row[p] = {"converged": bool(r.converged), "pull_N": float(f @ away),
                          "pull_z_N": float(f[2]),
                          "balance_N": float(r.balance_error_N)}  # fmt: skip
            rows.append(row)
        v_prev = v_now
    held_N = float(w.masses[edge].sum() * scene.gravity_m_s2)
    summary = {"mu": mu, "weight_N": weight, "held_weight_N": held_N,
               "friction_N": mu * (weight - held_N)}  # fmt: skip
    for p in solvers:
        ok = [r[p]["pull_N"] for r in rows if r[p]["converged"]]
        summary[p] = {"solves": len(rows), "converged": len(ok),
                      "pull_median_N": float(np.median(ok)) if ok else None,
                      "pull_range_N": [float(min(ok)), float(max(ok))] if ok else None,
                      "median_over_friction": float(np.median(ok)) / summary["friction_N"]
                      if ok else None}  # fmt: skip
    return {"speed_m_s": speed, "rate_hz": rate_hz, "summary": summary, "rows": rows}


def main() -> None:
    """Parse, run, print, write."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--speed", type=float, default=0.05, help="drag speed [m/s] (0.05)")
    ap.add_argument("--seconds", type=float, default=1.5, help="simulated seconds (1.5)")
    ap.add_argument("--rate", type=float, default=25.0, help="solves a second (25)")
    ap.add_argument("--out", type=Path)
    a = ap.parse_args()
    from clothlab.platform.provenance import provenance

    out = run(a.speed, a.seconds, a.rate)
    out["provenance"] = provenance()
    s = out["summary"]
    print(
        f"μ {s['mu']:.3f}, weight {s['weight_N']:.3f} N ({s['held_weight_N']:.3f} N held), "
        f"friction μ·g·(m − m_held) {s['friction_N']:.3f} N"
    )
    for r in out["rows"]:
        cells = "  ".join(f"{p}: {'ok ' if r[p]['converged'] else 'no '}{r[p]['pull_N']:7.3f} N"
                          for p in ("float32", "float64"))  # fmt: skip
        print(f"t {r['t_s']:.2f} s, towel {r['speed_m_s']:.3f} m/s  {cells}")
    for p in ("float32", "float64"):
        print(p, s[p])
    path = a.out or RESULTS / f"drag_friction-{socket.gethostname()}.json"
    path.write_text(json.dumps(out) + "\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
