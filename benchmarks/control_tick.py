"""Control cost per robot team: IK per keyframe, ruckig planning, and sampling per control tick.

For each team: a synchronised keyframe move of every member to a pose 0.1 m from its current tool
position (IK + ruckig), an 8-waypoint Cartesian path (dense IK + ruckig), and the per-tick cost of
sampling the planned trajectories at 1 kHz (what the control loop pays every tick).

Usage: ``python benchmarks/control_tick.py [--repeats 5]``; writes
``benchmarks/results/control_tick-<host>.json``.
"""

from __future__ import annotations

import argparse
import json
import socket
import time
from pathlib import Path

import numpy as np

from clothlab.platform.provenance import provenance
from clothlab.robots.ik import IKSolver
from clothlab.robots.mjcf import TEAMS, build_team_model
from clothlab.robots.motion import TeamMotion, grasp_pose

RESULTS = Path(__file__).parent / "results"


def _targets(team: str) -> dict[str, np.ndarray]:
    """A reachable point per member: 0.35 m (Panda) or 0.55 m (TIAGo) ahead, 0.25 m up."""
    out = {}
    for m in TEAMS[team].members:
        yaw = m.base_yaw_rad
        ahead = 0.35 if m.robot.startswith("panda") else 0.55
        base = np.asarray(m.base_xyz_m)
        out[m.prefix] = np.array([base[0] + ahead * np.cos(yaw), base[1] + ahead * np.sin(yaw),
                                  0.73 + 0.25])  # fmt: skip
    return out


def bench(team: str, repeats: int) -> dict:
    """Time the three control costs of one team."""
    model = build_team_model(team)
    motion = TeamMotion(model, IKSolver(model))
    frozen = [f"{m.prefix}/base" for m in TEAMS[team].members if m.robot == "tiago"]
    goals = _targets(team)
    motion.plan({p: grasp_pose(model, p, g) for p, g in goals.items()}, frozen)  # warm up
    key, path, ticks = [], [], []
    for k in range(repeats):
        off = np.array([0.0, 0.1 * (-1) ** k, 0.0])
        t0 = time.perf_counter()
        duration = motion.plan({p: grasp_pose(model, p, g + off) for p, g in goals.items()}, frozen)
        key.append(time.perf_counter() - t0)
        pts = np.linspace(0.0, 1.0, 9)[1:]
        paths = {
            p: [grasp_pose(model, p, g + off * (1 - 2 * s)) for s in pts] for p, g in goals.items()
        }
        t0 = time.perf_counter()
        motion.plan_path(paths, frozen)
        path.append(time.perf_counter() - t0)
        n = 1000
        t0 = time.perf_counter()
        for i in range(n):
            motion.sample(duration * i / n)
        ticks.append((time.perf_counter() - t0) / n)
    return {
        "team": team,
        "keyframe_ms": 1e3 * float(np.median(key)),
        "path8_ms": 1e3 * float(np.median(path)),
        "tick_us": 1e6 * float(np.median(ticks)),
    }


def main() -> None:
    """Run every team and write the JSON."""
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--out", type=Path, default=RESULTS)
    a = p.parse_args()
    rows = [bench(t, a.repeats) for t in TEAMS]
    a.out.mkdir(parents=True, exist_ok=True)
    path = a.out / f"control_tick-{socket.gethostname()}.json"
    path.write_text(json.dumps({"benchmark": "control_tick", "rows": rows,
                                "provenance": provenance()}, indent=2))  # fmt: skip
    print(f"{'team':<16} {'keyframe IK+ruckig':>19} {'8-point path':>13} {'per tick':>9}")
    for r in rows:
        print(f"{r['team']:<16} {r['keyframe_ms']:>16.1f} ms {r['path8_ms']:>10.1f} ms "
              f"{r['tick_us']:>6.1f} µs")  # fmt: skip
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
