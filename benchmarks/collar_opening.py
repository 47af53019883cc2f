"""How open does the held collar hang? The neck ring seen from above, against the band's bending.

The dressing baseline holds the T-shirt at its collar's two neck points and lowers the opening
onto the head. In the coarse trials the ring, seen from above, was a slit across the crown:
both arcs hang under the line between the hands, pulled down by the panels. A real neckband is
a folded double layer of rib knit, stiffer in bending than the body's single jersey, which keeps
a held collar rounder. This holds the coarse ``hm-s`` shirt of the pg2 start in the cloth alone
(no robots, nothing under it) at its two neck points' one-ring patches, brings the points to
``--stretch`` × the neck width A apart in 0.5 s, holds them for ``--hold-s`` and reports the
ring's top view: the area its polygon encloses (a circle of the ring's length would enclose
L²/4π), its extent across the line between the hands, and the ring's lowest point under the
hands. ``--bend K …`` multiplies the bending stiffness of the collar band's edges by each K in
turn (1: the shirt as the trials simulate it).

    python benchmarks/collar_opening.py [--bend 1 4 16] [--stretch 1.05] [--hold-s 2.5]
"""

from __future__ import annotations

import argparse
import time

import numpy as np


def _ring_view(pos: np.ndarray, ring, axis: np.ndarray) -> dict[str, float]:
    """Area enclosed by the ring's top view [m²] and its extent across ``axis`` [m]."""
    p = pos[list(ring), :2]
    x, y = p[:, 0], p[:, 1]
    area = 0.5 * abs((x * np.roll(y, -1) - np.roll(x, -1) * y).sum())
    across = np.array([-axis[1], axis[0]])
    w = p @ across
    return {"area_m2": float(area), "across_m": float(w.max() - w.min())}


def run(bend: float, stretch: float, hold_s: float) -> dict[str, float]:
    """One hold with the collar band's bending times ``bend``; the ring's measures at the end."""
    import dataclasses

    from clothlab.platform import world as world_mod
    from clothlab.platform.world import ClothWorld
    from clothlab.protocols.runner import RunCfg, trial_scene
    from clothlab.protocols.setup import trial_start

    cfg = RunCfg(task="dressing", start="pg2", object_name="hm-s", strategy="dressing", head="sh")
    scene = trial_scene(cfg, "panda-pair-dressing")
    scene = dataclasses.replace(scene, team=None)
    mesh, pos, _ = trial_start(scene, "pg2", 0, None)
    soften = world_mod.ClothWorld._soften_collar

    band = set(np.asarray(mesh.faces)[mesh.collar_faces].ravel().tolist())

    def stiffer_band(self, builder, first_tri):  # the band's edges: both ends on band faces
        soften(self, builder, first_tri)
        first = len(builder.particle_q) - mesh.vertex_count  # no robots: every edge is cloth
        for e, (_, _, i, j) in enumerate(builder.edge_indices):
            if i - first in band and j - first in band:
                ke, kd = builder.edge_bending_properties[e]
                builder.edge_bending_properties[e] = (ke * bend, kd * bend)

    world_mod.ClothWorld._soften_collar = stiffer_band
    try:
        world = ClothWorld(scene, mesh, pos)
    finally:
        world_mod.ClothWorld._soften_collar = soften
    left, right = mesh.vertex("neck_left"), mesh.vertex("neck_right")
    p0 = world.positions()
    from clothlab.platform.grasp import pinch_patch

    pl, pr = (pinch_patch(np.array([v]), p0, mesh.faces, p0[v]).tolist() for v in (left, right))
    world.anchor("L", pl)
    world.anchor("R", pr)
    a0, b0 = p0[pl].copy(), p0[pr].copy()
    mid = 0.5 * (p0[left] + p0[right])
    axis = p0[right] - p0[left]
    axis[2] = 0.0
    axis /= np.linalg.norm(axis)
    half = 0.5 * stretch * scene.cloth.neck_width_m
    shift_l = mid - axis * half - p0[left]
    shift_r = mid + axis * half - p0[right]
    fps = round(1.0 / world.clock.frame_dt_s)
    t0 = time.perf_counter()
    for k in range(round(fps * (0.5 + hold_s))):
        s = min(1.0, k / (0.5 * fps))
        world.move_anchor("L", a0 + s * shift_l)
        world.move_anchor("R", b0 + s * shift_r)
        world.step_frame()
    p = world.positions()
    view = _ring_view(p, mesh.neck_ring, axis)
    hands_z = 0.5 * (p[left, 2] + p[right, 2])
    return {
        "bend": bend,
        **view,
        "circle_area_m2": mesh.ring_length(p) ** 2 / (4 * np.pi),
        "ring_drop_m": float(hands_z - p[list(mesh.neck_ring), 2].min()),
        "wall_s": time.perf_counter() - t0,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bend", type=float, nargs="+", default=[1.0, 4.0, 16.0])
    ap.add_argument("--stretch", type=float, default=1.05, help="hands apart / A (1.05)")
    ap.add_argument("--hold-s", type=float, default=2.5, help="hold after the spread [s]")
    args = ap.parse_args()
    for k in args.bend:
        r = run(k, args.stretch, args.hold_s)
        print(
            f"band bending ×{k:g}: ring top view {1e4 * r['area_m2']:.0f} cm² of a circle's "
            f"{1e4 * r['circle_area_m2']:.0f}, {100 * r['across_m']:.1f} cm across the hands' "
            f"line, lowest point {100 * r['ring_drop_m']:.1f} cm under the hands "
            f"({r['wall_s']:.0f} s wall)",
            flush=True,
        )


if __name__ == "__main__":
    main()
