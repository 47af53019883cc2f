"""How tall a heap the T-shirt makes when let go (docs/dressing.md, the room under the head).

The ``hm-s`` shirt as the pg2 start holds it (hanging from its neck points), moved 0.35 m along x
away from the head and down until its lowest point is 5 mm above the dressing table, then let go
(no hand holds it) and left to fall for ``--seconds``. Prints the height of its highest point
above the table every 0.5 s; a real jersey T-shirt lies in a much flatter heap than it hangs.

With ``--from RECORDING`` it instead continues a dressing trial's final state (its recording's
scene: shirt, head, preset) in a world of its own, no hand near, and prints how much of the
shirt stays above the head's cut plane.

Usage: ``python benchmarks/tshirt_heap.py [--preset coarse|default] [--seconds 3]
[--from RUN/trials/trial_03/recording.h5]``.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np


def main() -> None:
    """Parse, drop, print."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--preset", default="coarse", help="cloth resolution (default coarse)")
    ap.add_argument("--seconds", type=float, default=3.0, help="simulated time [s] (default 3)")
    ap.add_argument("--from", dest="rec", type=Path, help="continue this trial's final state")
    a = ap.parse_args()
    if not a.seconds > 0.0:
        ap.error(f"--seconds must be positive, got {a.seconds}")
    from clothlab.platform.world import ClothWorld
    from clothlab.protocols.runner import RunCfg, trial_scene
    from clothlab.protocols.setup import trial_start
    from clothlab.protocols.strategies import get_strategy

    if a.rec is None:
        cfg = RunCfg(task="dressing", start="pg2", object_name="hm-s", strategy="dressing",
                     trials=1, preset=a.preset, head="sh")  # fmt: skip
    else:
        from clothlab.platform.recording import read_recording

        rec = read_recording(a.rec)
        m = rec.meta
        from clothlab.protocols.dressing_layout import as_written

        layout, collar = as_written(m)
        cfg = RunCfg(task=m["task"], start=m["start"], object_name=m["object"],
                     strategy=m["strategy"], trials=1, preset=m["preset"],
                     head=m["head_size"], layout=layout, collar_stretch_n_m=collar)  # fmt: skip
    strategy = get_strategy(cfg.strategy)()
    scene = trial_scene(cfg, strategy.team)
    table_z = scene.table.height_m
    if a.rec is None:
        mesh, pos, _ = trial_start(scene, "pg2", cfg.trial_seed(1), strategy.trial_setup("pg2"))
        pos = pos + np.array([0.35, 0.0, table_z + 0.005 - pos[:, 2].min()])
        cut = None
    else:
        from clothlab.cloth.settle import cloth_mesh

        recorded_z = rec.meta["table"]["height_m"]
        if abs(recorded_z - table_z) > 1e-9:
            ap.error(f"{a.rec} was recorded over a table {recorded_z} m high, not its layout's "
                     f"{table_z} m (runs of benchmarks/dressing_sweep.py --table-drop are not "
                     "supported)")  # fmt: skip
        mesh, pos = cloth_mesh(scene), np.asarray(rec.final["positions"], dtype=float)
        cut = scene.head.planes(table_z)["cut"]
    world = ClothWorld(scene, mesh, pos)
    dt = world.clock.frame_dt_s
    every = round(0.5 / dt)
    t0 = time.perf_counter()
    for k in range(round(a.seconds / dt) + 1):
        if k % every == 0:
            p = world.positions()
            speed = np.linalg.norm(world.velocities(), axis=1).max()
            top, mid = p[:, 2].max() - table_z, np.median(p[:, 2]) - table_z
            above = "" if cut is None else f", {(p[:, 2] > cut).sum()} vertices above the cut"
            print(f"{k * dt:4.1f} s: highest point {top:.3f} m above the table, median "
                  f"{mid:.3f} m{above}, fastest vertex {speed:.3f} m/s "
                  f"({time.perf_counter() - t0:.0f} s wall)", flush=True)  # fmt: skip
        world.step_frame()


if __name__ == "__main__":
    main()
