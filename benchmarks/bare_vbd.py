"""The ceiling every clothlab figure is compared with: a bare Newton VBD towel (GPU.md).

A 0.5 × 1.0 m cloth grid over a ground plane, VBD with 5 iterations, dt = 1/600 s, no
self-contact, no table, no robots, no anchors, no sensors — stepped in chunks of 10 substeps (a
CUDA graph on a GPU, a plain loop on the CPU). ``worlds > 1`` replicates it as separate Newton
worlds of one model, the way batched trials run. This is what the engine does with nothing of
clothlab around it; a scenario's particle-substeps per second divided by this one's is the share
of the engine's speed that clothlab keeps.

    python benchmarks/bare_vbd.py [--device cuda] [--nx 20 --ny 40] [--worlds 1] [--substeps 600]
"""

from __future__ import annotations

import argparse
import json
import time

#: Substeps per captured chunk (GPU.md's graph).
CHUNK = 10
#: Substep [s] (GPU.md).
DT_S = 1.0 / 600.0


def bare_vbd_towel(device: str = "cpu", nx: int = 20, ny: int = 40, worlds: int = 1,
                   substeps: int = 600) -> dict:  # fmt: skip
    """Time ``substeps`` substeps of ``worlds`` bare towels of ``(nx+1)(ny+1)`` particles each.

    Args:
        device: Warp device.
        nx: Cells along the 0.5 m side.
        ny: Cells along the 1.0 m side.
        worlds: Towels, one Newton world each, in one model.
        substeps: Substeps timed (rounded up to whole chunks), after one warm-up chunk.

    Returns:
        ``particles`` (all worlds), ``substeps_per_s``, ``particle_substeps_per_s`` and the setup.
    """
    import warp as wp

    wp.config.log_level = wp.LOG_WARNING
    import newton

    towel = newton.ModelBuilder(gravity=(0.0, 0.0, -9.81))
    towel.add_cloth_grid(
        pos=wp.vec3(-0.25, -0.5, 0.3), rot=wp.quat_identity(), vel=wp.vec3(0.0, 0.0, 0.0),
        dim_x=nx, dim_y=ny, cell_x=0.5 / nx, cell_y=1.0 / ny, mass=0.3 / ((nx + 1) * (ny + 1)),
        tri_ke=1.0e4, tri_ka=1.0e4, tri_kd=1.0e-5, edge_ke=1.0e-2, edge_kd=1.0e-5,
        particle_radius=0.005,
    )  # fmt: skip
    b = newton.ModelBuilder(gravity=(0.0, 0.0, -9.81))
    if worlds == 1:
        b.add_builder(towel)
    else:
        b.replicate(towel, worlds)
    b.add_ground_plane()
    b.color()
    model = b.finalize(device=device)
    solver = newton.solvers.SolverVBD(model, iterations=5)
    s0, s1, control = model.state(), model.state(), model.control()
    pipeline = newton.CollisionPipeline(model)
    contacts = pipeline.contacts()

    def chunk():
        nonlocal s0, s1
        for _ in range(CHUNK):
            s0.clear_forces()
            pipeline.collide(s0, contacts)
            solver.step(s0, s1, control, contacts, DT_S)
            s0, s1 = s1, s0

    chunk()  # compile
    graph = None
    if wp.get_device(device).is_cuda:
        with wp.ScopedCapture(device=device) as cap:
            chunk()
        graph = cap.graph
    n_chunks = -(-substeps // CHUNK)
    wp.synchronize_device(device)
    t0 = time.perf_counter()
    for _ in range(n_chunks):
        if graph is not None:
            wp.capture_launch(graph)
        else:
            chunk()
    wp.synchronize_device(device)
    wall = time.perf_counter() - t0
    n = n_chunks * CHUNK
    particles = model.particle_count
    return {
        "scenario": "bare-vbd",
        "device": device,
        "worlds": worlds,
        "particles": particles,
        "particles_per_world": particles // worlds,
        "iterations": 5,
        "dt_s": DT_S,
        "substeps": n,
        "wall_s": wall,
        "substeps_per_s": n / wall,
        "particle_substeps_per_s": n * particles / wall,
        "real_time_factor": n * DT_S / wall,
        "cuda_graph": graph is not None,
    }


def main() -> None:
    """Time one configuration and print its JSON."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--nx", type=int, default=20)
    ap.add_argument("--ny", type=int, default=40)
    ap.add_argument("--worlds", type=int, default=1)
    ap.add_argument("--substeps", type=int, default=600)
    a = ap.parse_args()
    print(json.dumps(bare_vbd_towel(a.device, a.nx, a.ny, a.worlds, a.substeps), indent=2))


if __name__ == "__main__":
    main()
