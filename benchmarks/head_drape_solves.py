"""How often the head's force solve converges: squares of cloth draped over a head, both precisions.

`tests/platform/test_head_scene.py` checks the head sensor against a physical truth: a 0.24 m
square (8 cells) draped over the big head must rest on it with its whole weight. This benchmark
asks how far that one case generalises. It drapes several squares (sizes, resolutions, both
heads) the same way — 1000 frames from flat, 1 cm above the crown — detects the head contacts
as the dressing episodes do, and solves the balance once with the float32 path (the default) and
once with the float64 path (exact element Hessians), each with up to 200 Newton iterations.
Reported per case and precision: converged, iterations, the balance left open over the cloth's
weight, the head's vertical share of the weight, and the wall time of the solve.

Usage: ``python benchmarks/head_drape_solves.py [--out FILE]``. Writes
``benchmarks/results/head_drape_solves-<host>.json`` and prints one row per case. About a
minute on one CPU core.
"""

from __future__ import annotations

import argparse
import json
import socket
import time
from pathlib import Path

import numpy as np

RESULTS = Path(__file__).parent / "results"

CASES = (  # (square side [m], cells along it, head size)
    (0.24, 8, "bh"),  # the test's case
    (0.24, 7, "bh"),
    (0.24, 9, "bh"),
    (0.24, 10, "bh"),
    (0.22, 8, "bh"),
    (0.26, 8, "bh"),
    (0.28, 9, "bh"),
    (0.20, 8, "sh"),
)


def drape_and_solve(side_m: float, cells: int, head: str) -> dict:
    """Drape one square over the head; solve its balance with both precisions."""
    from clothlab.cloth.mesh import rectangle_mesh
    from clothlab.cloth.objects import custom_object
    from clothlab.platform.equilibrium import EquilibriumCfg, EquilibriumSolver
    from clothlab.platform.head import HeadCfg
    from clothlab.platform.head_scene import HeadPlacementCfg, head_contacts
    from clothlab.platform.scene import SceneCfg
    from clothlab.platform.world import ClothWorld

    place = HeadPlacementCfg(HeadCfg(head, 0.40), xy_m=(0.0, 0.0), crown_height_m=0.38)
    scene = SceneCfg(cloth=custom_object(side_m, side_m), head=place)
    mesh = rectangle_mesh(side_m, side_m, cells)
    crown = place.planes(scene.table.height_m)["crown"]
    world = ClothWorld(scene, mesh, np.c_[mesh.rest_uv, np.full(mesh.vertex_count, crown + 0.01)])
    world.step_frames(1000)
    reach = 1.5 * scene.resolved_material.thickness_m
    idx, normals = head_contacts(place, scene.table.height_m, world.positions(), reach)
    weight = world.cloth_mass_kg * scene.gravity_m_s2
    lowest = float(world.positions()[:, 2].min() - scene.table.height_m)
    row = {"side_m": side_m, "cells": cells, "head": head, "contacts": int(idx.size),
           "lowest_above_table_m": lowest}  # fmt: skip
    for precision in ("float32", "float64"):
        t0 = time.perf_counter()
        eq = EquilibriumSolver(world, EquilibriumCfg(iterations=200, precision=precision)).solve(
            {}, contacts={"head": (idx, normals)}
        )
        on_head = -eq.forces_N.get("head", np.zeros(3))
        row[precision] = {
            "converged": bool(eq.converged),
            "iterations": int(eq.iterations),
            "balance_over_weight": float(eq.balance_error_N / weight),
            "head_vertical_over_weight": float(-on_head[2] / weight),
            "wall_s": time.perf_counter() - t0,
        }
    return row


def main() -> None:
    """Run every case, write the JSON, print the rows."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, help="results file")
    a = ap.parse_args()
    from clothlab.platform.provenance import provenance

    rows = []
    print("side  cells head | float32: conv it balance/W s | float64: conv it balance/W s")
    for case in CASES:
        r = drape_and_solve(*case)
        rows.append(r)
        cols = [
            f"{r[p]['converged']!s:5} {r[p]['iterations']:3d} "
            f"{r[p]['balance_over_weight']:7.4f} {r[p]['wall_s']:4.2f}"
            for p in ("float32", "float64")
        ]
        print(
            f"{r['side_m']:.2f} {r['cells']:5d} {r['head']:4} | {cols[0]} | {cols[1]}", flush=True
        )
    summary = {p: sum(r[p]["converged"] for r in rows) for p in ("float32", "float64")}
    out = a.out or RESULTS / f"head_drape_solves-{socket.gethostname()}.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    doc = {"benchmark": "head_drape_solves", "cases": rows, "converged": summary,
           "provenance": provenance()}  # fmt: skip
    out.write_text(json.dumps(doc, indent=2) + "\n")
    print(f"converged: float32 {summary['float32']} of {len(rows)}, float64 "
          f"{summary['float64']} of {len(rows)}; wrote {out}")  # fmt: skip


if __name__ == "__main__":
    main()
