"""Cloth throughput on this machine: particle-substeps per second for each resolution preset, with
and without self-contact, and the wall time of each ``settle`` of the big towel on ``coarse``.

Usage: ``python benchmarks/cloth_throughput.py [--device cpu] [--frames 200] [--quick]``.
Writes ``benchmarks/results/cloth_throughput-<device>-<host>.json`` and prints a table.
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
from clothlab.cloth.resolution import RESOLUTIONS, get_resolution
from clothlab.cloth.settle import cloth_mesh, settle
from clothlab.platform.provenance import provenance
from clothlab.platform.scene import SceneCfg, SolverCfg
from clothlab.platform.world import ClothWorld

RESULTS = Path(__file__).parent / "results"


def throughput(preset: str, self_contact: bool, device: str, frames: int, obj: str) -> dict:
    """Time ``frames`` frames of a towel resting on the table (after a warm-up)."""
    scene = SceneCfg(
        cloth=get_object(obj),
        resolution=get_resolution(preset),
        solver=SolverCfg(self_contact=self_contact),
        device=device,
    )
    mesh = cloth_mesh(scene)
    pos = np.c_[mesh.rest_uv, np.full(mesh.vertex_count, scene.table.height_m + 0.01)]
    world = ClothWorld(scene, mesh, pos)
    world.step_frames(5)  # compile, capture
    world.positions()
    t0 = time.perf_counter()
    world.step_frames(frames)
    world.positions()  # synchronise
    wall = time.perf_counter() - t0
    substeps = frames * world.clock.substeps_per_frame
    return {
        "object": obj,
        "preset": preset,
        "self_contact": self_contact,
        "particles": world.particle_count,
        "physics_rate_hz": world.clock.physics_rate_hz,
        "iterations": scene.resolution.iterations,
        "substeps_per_s": substeps / wall,
        "particle_substeps_per_s": substeps * world.particle_count / wall,
        "real_time_factor": frames * world.clock.frame_dt_s / wall,
    }


def settle_times(device: str, starts: list[str]) -> list[dict]:
    """Wall time of each settle of the big towel on the coarse preset."""
    rows = []
    for start in starts:
        t0 = time.perf_counter()
        r = settle(SceneCfg(cloth=get_object("towel-big"), device=device), start, seed=0)
        rows.append(
            {
                "object": "towel-big",
                "start": start,
                "end_reason": r.end_reason,
                "sim_time_s": r.world.time_s,
                "wall_s": time.perf_counter() - t0,
            }
        )
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--frames", type=int, default=200)
    ap.add_argument("--quick", action="store_true", help="coarse preset only, no settle times")
    ap.add_argument("--object", default="towel-big")
    args = ap.parse_args()
    presets = ["coarse"] if args.quick else list(RESOLUTIONS)
    rows = []
    for preset in presets:
        for contact in (False, True):
            frames = max(
                20, args.frames // (1 if preset == "coarse" else 4 if preset == "default" else 10)
            )
            rows.append(throughput(preset, contact, args.device, frames, args.object))
            r = rows[-1]
            print(
                f"{preset:8s} self-contact={contact!s:5s} particles={r['particles']:6d} "
                f"substeps/s={r['substeps_per_s']:8.1f} particle-substeps/s="
                f"{r['particle_substeps_per_s']:.3g} RTF={r['real_time_factor']:.3f}",
                flush=True,
            )
    settles = [] if args.quick else settle_times(args.device, ["ft", "fd", "cr", "pg1", "pg2"])
    for s in settles:
        print(
            f"settle {s['object']} {s['start']:4s} {s['end_reason']:10s} "
            f"sim {s['sim_time_s']:.2f} s  wall {s['wall_s']:.1f} s",
            flush=True,
        )
    out = {
        "benchmark": "cloth_throughput",
        "device": args.device,
        "machine": {
            "host": socket.gethostname(),
            "cpu": platform.processor() or platform.machine(),
        },
        "provenance": provenance(),
        "throughput": rows,
        "settle_coarse": settles,
    }
    RESULTS.mkdir(parents=True, exist_ok=True)
    path = RESULTS / f"cloth_throughput-{args.device}.json"
    path.write_text(json.dumps(out, indent=2))
    print(f"results: {path}")


if __name__ == "__main__":
    main()
