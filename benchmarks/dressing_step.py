"""Cost of a Task 3 trial per simulated second: the T-shirt world alone, and with the robots.

Builds the dressing baseline's pg2 trial (two Pandas hold the T-shirt at its collar beside the
head) and times (1) the cloth world's frames alone — the T-shirt with self-contact, the head,
the robots as colliders — and (2) the episode holding still: frames plus the converged force
solve, the head's contact group, the robot–head clearance and the sensors.

    python benchmarks/dressing_step.py [--head sh] [--tshirt hm-s] [--preset coarse] [--seconds 1]

Writes ``benchmarks/results/dressing_step-<device>.json``.
"""

from __future__ import annotations

import argparse
import json
import platform
import time
from pathlib import Path

import numpy as np


def main() -> None:
    """Time both and write the JSON."""
    import dataclasses

    from clothlab.protocols.runner import RunCfg, patch_pinch, trial_scene
    from clothlab.protocols.setup import build_trial
    from clothlab.protocols.strategies import get_strategy

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--head", default="sh")
    ap.add_argument("--tshirt", default="hm-s")
    ap.add_argument("--preset", default="coarse")
    ap.add_argument("--seconds", type=float, default=1.0)
    a = ap.parse_args()
    cfg = RunCfg(task="dressing", start="pg2", object_name=a.tshirt, strategy="dressing",
                 trials=1, preset=a.preset, head=a.head)  # fmt: skip
    strategy = get_strategy("dressing")()
    scene = trial_scene(cfg, strategy.team)
    t0 = time.perf_counter()
    setup = dataclasses.replace(strategy.trial_setup("pg2"), patch_pinch=patch_pinch(cfg.task))
    ep, _ = build_trial(scene, "pg2", 1, np.random.default_rng(1), cfg=setup)  # as a trial's
    setup_s = time.perf_counter() - t0
    w = ep.world
    frames = round(a.seconds / w.clock.frame_dt_s)
    t0 = time.perf_counter()
    w.step_frames(frames)
    world_s = time.perf_counter() - t0
    t0 = time.perf_counter()
    ep.wait(a.seconds)
    episode_s = time.perf_counter() - t0
    converged = np.asarray(ep.rec.finish().series.get("force_converged", [True]), dtype=bool)
    row = {
        "machine": platform.processor() or platform.machine(),
        "preset": a.preset, "tshirt": a.tshirt, "head": a.head,
        "vertices": w.particle_count, "setup_s": setup_s,
        "world_wall_per_sim_s": world_s / a.seconds,
        "episode_wall_per_sim_s": episode_s / a.seconds,
        "force_converged_fraction": float(converged.mean()),
    }  # fmt: skip
    out = Path(__file__).parent / "results" / f"dressing_step-{scene.device}.json"
    out.write_text(json.dumps(row, indent=2) + "\n")
    print(json.dumps(row, indent=2))


if __name__ == "__main__":
    main()
