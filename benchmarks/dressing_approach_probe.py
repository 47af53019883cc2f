"""Is MAN's straight-line first move in reach from where GR2 left the hands? A probe.

Reruns trial ``--trial`` of a dressing run (its ``run.json``; on the CPU a trial repeats
exactly) up to MAN's first move, then, instead of moving, prints the hands' positions, the
closest hand-to-hand pairs of the IK's clearance limit, and whether the IK reaches every
waypoint of each hand's two straight lines in either order (up then across, as the baseline
goes, or across then up) and the pre-position in one joint-space solve; then stops.

Usage: ``python benchmarks/dressing_approach_probe.py --run DIR --trial 5 --out DIR``.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np


class _Done(Exception):
    """Raised by the probe to end the trial at MAN's first move."""


def _probe(self, trial, centre, opening, yaw) -> None:
    import mujoco

    motion = trial.episode.motion
    ik, q, frozen = motion.ik, motion.qpos.copy(), set(motion.held_bases)
    targets = self._formation(centre, opening, yaw)
    start = trial.observe().tool_positions_m
    print("hands:", {m: np.round(p, 3).tolist() for m, p in start.items()})
    model = ik.team.model
    data = mujoco.MjData(model)
    data.qpos[:] = q
    mujoco.mj_forward(model, data)
    limit = ik._clearance_limits[0]  # the hand-to-hand pairs
    gaps = sorted(mujoco.mj_geomDistance(model, data, g1, g2, 0.2, None)
                  for g1, g2 in limit.geom_id_pairs)  # fmt: skip
    print(f"closest hand pairs {np.round(gaps[:3], 4).tolist()} m "
          f"(limit {limit.minimum_distance_from_collisions:.3f} m)")  # fmt: skip
    for up_first in (True, False):
        paths, qq = self.approach_paths(start, targets, yaw, up_first), q.copy()
        name = "up then across" if up_first else "across then up"
        for k in range(len(paths["left"])):
            r = ik.solve({m: p[k] for m, p in paths.items()}, q0=qq, frozen=frozen)
            if not r.converged:
                errors = {m: round(e, 4) for m, e in r.position_error_m.items()}
                print(f"{name}: waypoint {k} not reached ({r.stop_reason}, errors {errors} m)")
                break
            qq = r.q.copy()
        else:
            print(f"{name}: every waypoint reached")
    r = ik.solve(targets, q0=q, frozen=frozen)
    print(f"joint-space, the pre-position at once: reached {r.converged}")
    raise _Done


def main() -> None:
    """Parse, rerun to MAN's first move, probe."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--run", type=Path, required=True, help="a dressing run folder (run.json)")
    ap.add_argument("--trial", type=int, required=True, help="which of its trials")
    ap.add_argument("--out", type=Path, required=True, help="folder for the rerun trial")
    a = ap.parse_args()
    from clothlab.protocols.baselines.dressing import StrategyDressing
    from clothlab.protocols.dressing_layout import as_written
    from clothlab.protocols.runner import RunCfg, run_trial
    from clothlab.protocols.strategies import get_strategy

    if not (a.run / "run.json").is_file():
        ap.error(f"{a.run} has no run.json: not a protocol run folder")
    config = json.loads((a.run / "run.json").read_text())["config"]
    strategy = get_strategy(config["strategy"])
    if not issubclass(strategy, StrategyDressing) or config.get("start") == "pg2":
        ap.error(f"{a.run} is no dressing run with a GR2 (pg2 starts held)")
    config["snapshot_every_s"] = 0.0
    config["layout"], config["collar_stretch_n_m"] = as_written(config)
    if config.get("tshirt_measures") is not None:
        config["tshirt_measures"] = tuple(config["tshirt_measures"])
    strategy._approach = _probe
    try:
        run_trial(RunCfg(**config), a.trial, a.out)
    except _Done:
        return
    print("the trial ended before MAN's first move (a grasp failed)")


if __name__ == "__main__":
    main()
