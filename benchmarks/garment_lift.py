"""Lift a lying T-shirt by its neck point in the cloth alone: does the shirt come off the table?

The measurement behind docs/dressing.md ("The flat shirt did not come off the table"): the
dressing ft start (coarse ``hm-s`` on the dressing table), settled as a trial settles it (since
2026-12-24 with self-contact, whatever ``--no-self-contact`` says: that flag sets the lift's) or
left as laid out, with ``--held`` vertices nearest the right neck point anchored and lifted
``--lift-m`` over ``--lift-s`` seconds, then held for ``--hold-s``. Prints how far the other neck
point and the median vertex rose, and the wall time.

    python benchmarks/garment_lift.py [--no-self-contact] [--held 3] [--lift-s 1.5] [--raw]
"""

from __future__ import annotations

import argparse
import dataclasses
import time

import numpy as np


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--no-self-contact", action="store_true", help="cloth-cloth contact off")
    ap.add_argument("--held", type=int, default=1, help="vertices anchored (1)")
    ap.add_argument("--lift-m", type=float, default=0.30, help="lift height [m] (0.30)")
    ap.add_argument("--lift-s", type=float, default=1.5, help="lift duration [s] (1.5)")
    ap.add_argument("--hold-s", type=float, default=1.5, help="hold after the lift [s] (1.5)")
    ap.add_argument("--raw", action="store_true", help="the layout as laid out, not settled")
    ap.add_argument("--seed", type=int, default=5)
    args = ap.parse_args()

    from clothlab.cloth.garment_start import garment_flat
    from clothlab.cloth.start import StartCfg
    from clothlab.platform.world import ClothWorld
    from clothlab.protocols.runner import RunCfg, trial_scene
    from clothlab.protocols.setup import trial_start

    cfg = RunCfg(task="dressing", start="ft", object_name="hm-s", strategy="dressing", head="sh")
    scene = trial_scene(cfg, "panda-pair-dressing")
    solver = dataclasses.replace(scene.solver, self_contact=not args.no_self_contact)
    scene = dataclasses.replace(scene, team=None, solver=solver)
    mesh, pos, _ = trial_start(scene, "ft", args.seed, None)
    if args.raw:
        thickness = scene.resolved_material.thickness_m
        pos = garment_flat(mesh, scene.table, np.random.default_rng(args.seed), StartCfg(),
                           thickness)  # fmt: skip
    world = ClothWorld(scene, mesh, pos)
    v = mesh.vertex("neck_right")
    held = list(np.argsort(np.linalg.norm(pos - pos[v], axis=1))[: args.held])
    world.anchor("lift", held)
    start, other = world.positions()[held].copy(), mesh.vertex("neck_left")
    z0, med0 = pos[other, 2], float(np.median(pos[:, 2]))
    fps = round(1.0 / world.clock.frame_dt_s)
    t0 = time.perf_counter()
    for k in range(round(fps * (args.lift_s + args.hold_s))):
        a = min(1.0, k / (args.lift_s * fps))
        world.move_anchor("lift", start + np.array([0.0, 0.0, args.lift_m * a]))
        world.step_frame()
    p = world.positions()
    contact, state = "off" if args.no_self_contact else "on", "raw" if args.raw else "settled"
    print(
        f"self-contact {contact}, {state}, {len(held)} held, lift {args.lift_m} m in "
        f"{args.lift_s} s: other neck point rose "
        f"{100 * (p[other, 2] - z0):.1f} cm, median vertex {100 * (np.median(p[:, 2]) - med0):.1f}"
        f" cm; {time.perf_counter() - t0:.0f} s wall"
    )


if __name__ == "__main__":
    main()
