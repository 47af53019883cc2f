"""How often VBD detects self-contact, against what a folded towel's frame costs and where it ends.

Newton's VBD detects self-contact twice a step by default (``PRE_POST_INIT``: before and after
the step's initial guess); ``PRE_INIT`` detects once. This times the big towel folded in half on
the table (two layers, ungated self-contact, coarse) both ways from the same start and compares
the end states (Newton's own truncation, ``self_contact_truncation="newton"``): the largest
vertex distance between the two runs, and whether the top layer
stayed above the bottom one at every mirrored vertex pair (no layer passed through the other).

Usage: ``python benchmarks/self_contact_detection.py [--frames 500] [--out FILE]``.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from clothlab.cloth.folding import fold_over_line
from clothlab.cloth.objects import get_object
from clothlab.cloth.resolution import get_resolution
from clothlab.cloth.settle import cloth_mesh
from clothlab.platform.provenance import provenance
from clothlab.platform.scene import SceneCfg, SolverCfg
from clothlab.platform.world import ClothWorld


def _folded(mesh, table_z: float, gap_m: float) -> tuple[np.ndarray, np.ndarray]:
    """Positions of the cloth folded in half over x = 0, and the mirrored (bottom, top) pairs."""
    p = np.c_[mesh.rest_uv, np.zeros(mesh.vertex_count)]
    folded = fold_over_line(p, np.zeros(2), np.array([1.0, 0.0]), gap_m)
    folded[:, 2] += table_z + 0.005
    uv = mesh.rest_uv
    bottom = np.flatnonzero(uv[:, 0] < -1e-9)
    mirror = {(round(-u, 9), round(v, 9)): i for i, (u, v) in enumerate(uv)}
    pairs = [(i, mirror[(round(uv[i, 0], 9), round(uv[i, 1], 9))]) for i in bottom
             if (round(uv[i, 0], 9), round(uv[i, 1], 9)) in mirror]  # fmt: skip
    return folded, np.array(pairs)


def folded_towel(truncation: str = "once-per-pair", preset: str = "coarse", device: str = "cpu"):
    """The big towel folded in half on the table: scene, mesh, start, mirrored vertex pairs.

    ``truncation`` is ``SolverCfg.self_contact_truncation``.
    """
    scene = SceneCfg(
        cloth=get_object("towel-big"),
        resolution=get_resolution(preset),
        device=device,
        solver=SolverCfg(
            self_contact=True, self_contact_gated=False, self_contact_truncation=truncation
        ),
    )
    mesh = cloth_mesh(scene)
    start, pairs = _folded(mesh, scene.table.height_m, 2.0 * scene.resolved_material.thickness_m)
    return scene, mesh, start, pairs


def run(mode: str, frames: int) -> dict:
    """Step the folded towel ``frames`` frames with the detection ``mode``; time and end state."""
    from newton.solvers import SolverBase

    scene, mesh, start, pairs = folded_towel("newton")  # the patch below replaces Newton's class
    import newton.solvers as solvers

    vbd = solvers.SolverVBD
    freq = {"PRE_POST_INIT": None, "PRE_INIT": SolverBase.CollisionFrequencyType.PRE_INIT}[mode]

    def with_frequency(model, **kwargs):
        """The world's own solver, with the self-contact slot's detection set to ``freq``."""
        if freq is not None and kwargs.get("particle_enable_self_contact"):
            slot = SolverBase.CollisionSlot.SOFT_SELF_CONTACT
            kwargs["collision_frequency_type"] = {slot: freq}
        return vbd(model, **kwargs)

    solvers.SolverVBD = with_frequency  # the world builds its solvers through this name
    try:
        world = ClothWorld(scene, mesh, start)
        world.step_frames(3)
        world.positions()
        t0 = time.perf_counter()
        world.step_frames(frames)
        end = world.positions()
        wall = time.perf_counter() - t0
    finally:
        solvers.SolverVBD = vbd
    gap = end[pairs[:, 1], 2] - end[pairs[:, 0], 2]  # top minus bottom, per mirrored pair
    return {
        "mode": mode,
        "frames": frames,
        "ms_per_frame": 1000.0 * wall / frames,
        "end": end,
        "layer_gap_min_m": float(gap.min()),
        "layer_gap_median_m": float(np.median(gap)),
        "pairs": len(pairs),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=500)
    ap.add_argument("--out", type=Path, default=None)
    args = ap.parse_args()
    rows = [run(m, args.frames) for m in ("PRE_POST_INIT", "PRE_INIT")]
    diff = float(np.abs(rows[0]["end"] - rows[1]["end"]).max())
    for r in rows:
        gap_min, gap_med = 1000 * r["layer_gap_min_m"], 1000 * r["layer_gap_median_m"]
        print(f"{r['mode']:>14}: {r['ms_per_frame']:6.1f} ms/frame, layer gap min {gap_min:6.2f}"
              f" mm, median {gap_med:5.2f} mm over {r['pairs']} pairs")  # fmt: skip
    print(f"largest vertex distance between the two end states: {1000 * diff:.2f} mm")
    if args.out:
        out = {"rows": [{k: v for k, v in r.items() if k != "end"} for r in rows],
               "max_end_difference_m": diff, "provenance": provenance()}  # fmt: skip
        args.out.write_text(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
