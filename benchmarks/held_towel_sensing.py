"""The cost of sensing held cloth: physics plus the converged force solve of a held towel.

The robot episodes' wall time is dominated by the wrist force solve
(:mod:`clothlab.platform.equilibrium`), not by the robots. This benchmark isolates that part on
any device, without the robot stack (which the GPU machine lacks): the small towel hangs from two
corners held by kinematic anchors that carry it back and forth (like a hold with small motions),
the physics runs at the preset's rate, and the force solve runs at 100 Hz warm-started, with the
simulation's inertia and drag, as in a robot episode. Reported: real-time factor with and without
the solve, wall time per solve, fraction of converged solves, and the corners' vertical share.

Usage: ``python benchmarks/held_towel_sensing.py [--device cpu|cuda] [--preset coarse]
[--seconds 2]``. Writes ``benchmarks/results/held_towel_sensing-<device>-<host>.json``.
"""

from __future__ import annotations

import argparse
import json
import platform
import socket
import time
from pathlib import Path

import numpy as np

from clothlab.cloth.objects import get_object
from clothlab.cloth.resolution import get_resolution
from clothlab.cloth.settle import cloth_mesh
from clothlab.cloth.start import hanging
from clothlab.platform.equilibrium import EquilibriumSolver
from clothlab.platform.provenance import provenance
from clothlab.platform.scene import SceneCfg
from clothlab.platform.world import ClothWorld

RESULTS = Path(__file__).parent / "results"


def _world(device: str, preset: str):
    scene = SceneCfg(cloth=get_object("towel-small"), resolution=get_resolution(preset),
                     device=device)  # fmt: skip
    mesh = cloth_mesh(scene)
    held = (mesh.corners["-u-v"], mesh.corners["+u-v"])
    top = np.array([0.0, 0.0, scene.table.height_m + 0.45])
    pos = hanging(mesh, held, top, np.array([1.0, 0, 0]), np.array([0, 1.0, 0]), 0.0, 0.002)
    world = ClothWorld(scene, mesh, pos)
    world.anchor("hold", list(held))
    return world, list(held), pos[list(held)]


def run(device: str, preset: str, seconds: float, solve: bool) -> dict:
    """Time ``seconds`` of simulated holding, with or without the force solve."""
    world, held, start = _world(device, preset)
    world.step_frames(20)  # compile, capture, settle a little
    solver = EquilibriumSolver(world) if solve else None
    frames = round(seconds / world.clock.frame_dt_s)
    every = max(1, round(0.01 / world.clock.frame_dt_s))
    v_prev, shares, converged, solve_s = world.velocities(), [], [], 0.0
    t0 = time.perf_counter()
    for k in range(frames):
        offset = 0.03 * np.sin(2 * np.pi * 0.5 * k * world.clock.frame_dt_s)
        world.move_anchor("hold", start + np.array([0.0, offset, 0.0]))
        world.step_frame()
        v = world.velocities()
        if solver is not None and k % every == 0:
            s0 = time.perf_counter()
            a = (v - v_prev) / world.clock.frame_dt_s
            eq = solver.solve({"a": [held[0]], "b": [held[1]]}, accelerations=a,
                              velocities=v_prev, warm_start=True)  # fmt: skip
            solve_s += time.perf_counter() - s0
            converged.append(eq.converged)
            shares.append(
                eq.forces_N["a"][2] / max(eq.forces_N["a"][2] + eq.forces_N["b"][2], 1e-9)
            )
        v_prev = v
    wall = time.perf_counter() - t0
    out = {"device": device, "preset": preset, "particles": world.particle_count,
           "sim_s": seconds, "wall_s": wall, "real_time_factor": seconds / wall,
           "solve": solve}  # fmt: skip
    if solve:
        out.update(solves=len(converged), solve_ms=1e3 * solve_s / len(converged),
                   converged_fraction=float(np.mean(converged)),
                   left_share_mean=float(np.mean(shares)))  # fmt: skip
    return out


def main() -> None:
    """Run both variants and write the JSON."""
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--device", default="cpu")
    p.add_argument("--preset", default="coarse")
    p.add_argument("--seconds", type=float, default=2.0)
    p.add_argument("--out", type=Path, default=RESULTS)
    a = p.parse_args()
    rows = [run(a.device, a.preset, a.seconds, s) for s in (False, True)]
    result = {"benchmark": "held_towel_sensing", "host": socket.gethostname(),
              "machine": platform.processor() or platform.machine(), "rows": rows,
              "provenance": provenance()}  # fmt: skip
    a.out.mkdir(parents=True, exist_ok=True)
    path = a.out / f"held_towel_sensing-{a.device}-{socket.gethostname()}.json"
    path.write_text(json.dumps(result, indent=2))
    for r in rows:
        extra = (f", solve {r['solve_ms']:.1f} ms, converged {r['converged_fraction'] * 100:.0f} %"
                 f", left share {r['left_share_mean']:.3f}") if r["solve"] else ""  # fmt: skip
        print(
            f"{r['device']} {r['preset']} solve={r['solve']}: RTF {r['real_time_factor']:.3f}"
            + extra
        )
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
