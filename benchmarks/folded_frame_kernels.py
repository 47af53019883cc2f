"""Where a folded towel's physics frame goes, kernel by kernel (docs/performance.md).

The big towel folded in half on the table (coarse, two layers, ungated self-contact; the start of
``benchmarks/self_contact_detection.py``) is stepped ``--frames`` frames without the captured
graph, every Warp launch timed to its end (the timer synchronises the device after each, so on
CUDA each kernel's figure includes its launch). ``--worlds W`` steps W copies as worlds of one
batch (:class:`clothlab.platform.batch.ClothBatch`), ``--flat`` the towel lying flat (the
harness's rows), ``--device cuda`` on the GPU. Prints the milliseconds per frame and the
launches per frame of each kernel, most costly first, and the self-contact pairs VBD found at
the end: vertex-triangle and edge-edge records, as the contact kernels walk them.

Usage: ``python benchmarks/folded_frame_kernels.py [--frames 100]
[--truncation once-per-pair|newton] [--worlds 1] [--flat] [--preset coarse] [--device cpu]
[--out FILE]``.
"""

from __future__ import annotations

import argparse
import collections
import json
import time
from pathlib import Path

from clothlab.platform.scene import SELF_CONTACT_TRUNCATIONS


def main() -> None:
    """Build, time, print."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=100, help="frames to time (default 100)")
    ap.add_argument("--out", type=Path, default=None, help="also write the table as JSON")
    ap.add_argument(
        "--truncation",
        choices=SELF_CONTACT_TRUNCATIONS,
        default="once-per-pair",
        help="the self-contact truncation (SolverCfg; default once-per-pair)",
    )
    ap.add_argument("--worlds", type=int, default=1, help="copies as worlds of one batch (1)")
    ap.add_argument("--flat", action="store_true", help="the towel lying flat, not folded")
    ap.add_argument("--preset", default="coarse", help="resolution preset (coarse)")
    ap.add_argument("--device", default="cpu", help="cpu or cuda (cpu)")
    a = ap.parse_args()
    if a.frames < 1 or a.worlds < 1:
        ap.error(f"--frames and --worlds must be at least 1, got {a.frames} and {a.worlds}")
    import numpy as np
    import warp as wp

    from clothlab.platform.batch import ClothBatch
    from clothlab.platform.provenance import provenance
    from clothlab.platform.world import ClothWorld
    from self_contact_detection import folded_towel

    scene, mesh, start, _ = folded_towel(a.truncation, a.preset, a.device)
    if a.flat:
        from clothlab.cloth.start import StartCfg, flat_on_table

        start = flat_on_table(mesh, scene.table, np.random.default_rng(0), StartCfg())
    if a.worlds == 1:
        world = ClothWorld(scene, mesh, start)
    else:
        world = ClothBatch(scene, mesh, np.stack([start] * a.worlds))
    world.step_frames(3)
    world.positions()
    spent, count = collections.Counter(), collections.Counter()
    launch = wp.launch

    def timed(kernel, *args, **kwargs):
        t = time.perf_counter()
        out = launch(kernel, *args, **kwargs)
        wp.synchronize()
        name = getattr(kernel, "key", str(kernel))
        spent[name] += time.perf_counter() - t
        count[name] += 1
        return out

    wp.launch = timed
    try:
        t0 = time.perf_counter()
        for _ in range(a.frames):
            world._simulate_frame()
        wall = time.perf_counter() - t0
    finally:
        wp.launch = launch
    info = world.solver.trimesh_collision_info
    vt = int(info.vertex_colliding_triangles_count.numpy().sum())
    ee = int(info.edge_colliding_edges_count.numpy().sum())
    colors = len(world.model.particle_color_groups)
    rows = [
        {
            "kernel": k,
            "ms_per_frame": 1000.0 * v / a.frames,
            "launches_per_frame": count[k] / a.frames,
        }
        for k, v in spent.most_common()
    ]
    print(f"{1000.0 * wall / a.frames:.1f} ms a frame uncaptured, {colors} colours, "
          f"{scene.resolution.iterations} iterations; self-contact records: {vt} vertex-triangle, "
          f"{ee} edge-edge")  # fmt: skip
    for r in rows[:12]:
        print(f"{r['ms_per_frame']:7.2f} ms {r['launches_per_frame']:5.1f}×  {r['kernel']}")
    if a.out:
        out = {"ms_per_frame": 1000.0 * wall / a.frames, "truncation": a.truncation,
               "worlds": a.worlds, "flat": a.flat, "preset": a.preset, "device": a.device,
               "particles": world.particle_count, "colors": colors, "vertex_triangle": vt,
               "edge_edge": ee, "kernels": rows, "provenance": provenance()}  # fmt: skip
        a.out.write_text(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
