"""Cost of one stiffness assembly of the wrist-force solve, kernel by kernel.

Times :class:`clothlab.platform.stiffness.StiffnessFD` on a cloth bent out of its rest shape
(every vertex moved by 3 mm at random, so membrane and bending are loaded and the element
Hessians are indefinite): the median over ``--repeats`` assemblies of each kernel launch, of a
projected assembly (the Newton steps' default: eigen-projection of every element block) and of
an unprojected one. Run it on an idle core; the figures are wall times.

Usage: ``python benchmarks/stiffness_assembly.py [--object towel-big] [--preset coarse]
[--repeats 30] [--out FILE]``. Writes ``benchmarks/results/stiffness_assembly-<host>.json``.
"""

from __future__ import annotations

import argparse
import json
import socket
import time
from pathlib import Path

import numpy as np

RESULTS = Path(__file__).parent / "results"


def run(obj: str, preset: str, repeats: int) -> dict:
    """Assemble ``repeats`` times with every launch timed, then whole assemblies."""
    import clothlab.platform.stiffness as stiffness
    from clothlab.cloth.catalog import resolve_cloth
    from clothlab.cloth.resolution import get_resolution
    from clothlab.cloth.settle import cloth_mesh
    from clothlab.platform.scene import SceneCfg
    from clothlab.platform.world import ClothWorld

    scene = SceneCfg(cloth=resolve_cloth(obj), resolution=get_resolution(preset))
    mesh = cloth_mesh(scene)
    flat = np.c_[mesh.rest_uv, np.full(mesh.vertex_count, 1.0)]  # a garment's layers overlap
    world = ClothWorld(scene, mesh, flat)
    fd = stiffness.StiffnessFD(world.model, world.device, 1e-5, world.clock.physics_dt_s)
    x = flat + np.random.default_rng(0).normal(0.0, 0.003, flat.shape)
    fd(x, project=True)  # compile and warm up

    launch, kernels = stiffness.wp.launch, {}

    def timed(kernel, *args, **kwargs):
        t0 = time.perf_counter()
        launch(kernel, *args, **kwargs)
        kernels.setdefault(kernel.key, []).append(time.perf_counter() - t0)

    stiffness.wp.launch = timed
    try:
        for _ in range(repeats):
            fd(x, project=True)
    finally:
        stiffness.wp.launch = launch
    whole = {}
    for project in (True, False):
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            fd(x, project=project)
            times.append(time.perf_counter() - t0)
        whole["projected" if project else "unprojected"] = 1e3 * float(np.median(times))
    return {
        "object": obj,
        "preset": preset,
        "repeats": repeats,
        "vertices": int(mesh.vertex_count),
        "triangles": int(world.model.tri_count),
        "bending_edges": int(world.model.edge_count),
        "kernel_ms": {k: 1e3 * float(np.median(v)) for k, v in kernels.items()},
        "assembly_ms": whole,
    }


def main() -> None:
    """Parse, run, print, write."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--object", default="towel-big", help="cloth or T-shirt (towel-big)")
    ap.add_argument("--preset", default="coarse", help="resolution preset (coarse)")
    ap.add_argument("--repeats", type=int, default=30, help="assemblies timed (30)")
    ap.add_argument("--out", type=Path)
    a = ap.parse_args()
    from clothlab.platform.provenance import provenance

    out = run(a.object, a.preset, a.repeats)
    out["provenance"] = provenance()
    print(f"{a.object} ({a.preset}): {out['vertices']} vertices, {out['triangles']} triangles, "
          f"{out['bending_edges']} bending edges")  # fmt: skip
    for k, v in out["kernel_ms"].items():
        print(f"  {k:<20} {v:6.2f} ms")
    for k, v in out["assembly_ms"].items():
        print(f"  {k} assembly {v:6.2f} ms")
    path = a.out or RESULTS / f"stiffness_assembly-{socket.gethostname()}.json"
    path.write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
