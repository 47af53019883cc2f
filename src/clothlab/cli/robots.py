"""``clothlab robots``: the robot registry, a self-check, and the demo scenarios."""

from __future__ import annotations

import argparse
import json


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``robots`` command group."""
    p = sub.add_parser("robots", help="robots and teams: list, self-check, demos")
    group = p.add_subparsers(dest="robots_command", metavar="SUBCOMMAND", required=True)
    lst = group.add_parser("list", help="registered robots and teams")
    lst.add_argument("--json", action="store_true", help="print JSON")
    lst.set_defaults(run=run_list)
    chk = group.add_parser(
        "check",
        help="load every robot and team, compare engines, solve IK, plan a trajectory",
        description="Loads every registered robot and team, compares Pinocchio's gravity "
        "torques and tool positions with MuJoCo's at random configurations, solves a sample IK "
        "and plans a synchronised jerk-limited trajectory. Exits 1 if any check fails.",
    )
    chk.add_argument("--json", action="store_true", help="print JSON")
    chk.set_defaults(run=run_check)
    demo = group.add_parser(
        "demo",
        help="a team handles cloth in the cloth world: lift-towel",
        description="lift-towel: the team grasps the small towel on the table by two corners, "
        "lifts it clear of the table and holds it still for 2 s. Writes DIR/summary.json (cloth "
        "mass; per arm the mean wrist force in the world frame over the last second) and "
        "DIR/recording.h5 (wrist F/T of every arm at the control rate, events).",
    )
    demo.add_argument("--team", default="panda-pair", help="panda-pair (default) or tiago-pair")
    demo.add_argument(
        "--scenario", default="lift-towel", help="lift-towel (default) or stretch-strip"
    )
    demo.add_argument("--preset", default="coarse", help="cloth resolution (default: coarse)")
    demo.add_argument("--seed", type=int, default=0, help="seed (sensor noise)")
    demo.add_argument("--out", required=True, metavar="DIR", help="output folder")
    demo.add_argument("--overwrite", action="store_true", help="replace outputs already in DIR")
    demo.set_defaults(run=run_demo)


def run_list(args: argparse.Namespace) -> int:
    """Print the robot and team registries."""
    from clothlab.robots.mjcf import TEAMS
    from clothlab.robots.registry import ROBOTS

    if args.json:
        robots = {
            n: {
                "description": r.description,
                "dof": r.limits.dof,
                "base": r.base,
                "ee_frame": r.ee_frame,
                "ft_frame": r.ft_frame,
            }
            for n, r in ROBOTS.items()
        }
        teams = {n: {"description": t.description, "members": [m.robot for m in t.members]}
                 for n, t in TEAMS.items()}  # fmt: skip
        print(json.dumps({"robots": robots, "teams": teams}, indent=2))
        return 0
    print("robots:")
    for r in ROBOTS.values():
        print(f"  {r.name:12s} {r.limits.dof} joints, {r.base} base — {r.description}")
    print("teams:")
    for t in TEAMS.values():
        print(f"  {t.name:12s} {t.description}")
    return 0


def run_check(args: argparse.Namespace) -> int:
    """Run the self-checks; exit status 1 if any fails."""
    from clothlab.robots.check import as_dicts, run_checks

    results = run_checks()
    if args.json:
        print(json.dumps(as_dicts(results), indent=2))
    else:
        for r in results:
            numbers = ", ".join(f"{k}={v:.3g}" if isinstance(v, float) else f"{k}={v}"
                                for k, v in r.detail.items())  # fmt: skip
            print(f"{'ok  ' if r.ok else 'FAIL'} {r.name:20s} {numbers}")
    return 0 if all(r.ok for r in results) else 1


def run_demo(args: argparse.Namespace) -> int:
    """Validate, run a scenario, write summary.json and recording.h5."""
    from pathlib import Path

    import numpy as np

    from clothlab.cloth.resolution import get_resolution
    from clothlab.errors import ConfigError
    from clothlab.robots.mjcf import get_team
    from clothlab.robots.scenarios import get_scenario

    runner = get_scenario(args.scenario)
    get_team(args.team)
    get_resolution(args.preset)
    out = Path(args.out)
    if (out / "summary.json").exists() and not args.overwrite:
        raise ConfigError(f"{out} already holds summary.json; choose another --out or --overwrite")
    summary, episode = runner(
        args.team, args.preset, args.seed, progress=lambda s: print(f"  {s} done", flush=True)
    )
    from clothlab.platform.atomic import write_json_atomic
    from clothlab.platform.provenance import provenance
    from clothlab.platform.recording import write_recording

    out.mkdir(parents=True, exist_ok=True)
    episode.rec.meta.update(summary=summary, provenance=provenance())
    write_recording(out / "recording.h5", episode.rec)
    write_json_atomic(out / "summary.json", summary)
    for prefix, arm in summary["arms"].items():
        f = ", ".join(f"{v:+.3f}" for v in arm["ft_force_world_mean_N"])
        print(f"{prefix}: mean wrist force (world) [{f}] N, slips {arm['slips']}")
    if "vertical_force_sum_over_weight" in summary:
        ratio = summary["vertical_force_sum_over_weight"]
        print(f"vertical sum / weight = {ratio:.3f} (cloth {summary['cloth_mass_kg'] * 1e3:.0f} g)")
    if "pull_axis" in summary:
        axis = np.asarray(summary["pull_axis"])
        along = {
            k: float(np.dot(a["ft_force_world_mean_N"], axis)) for k, a in summary["arms"].items()
        }
        print(
            "force along the pull axis: " + ", ".join(f"{k} {v:+.3f} N" for k, v in along.items())
        )
    print(f"real-time factor {summary['real_time_factor']:.3f}")
    print(f"outputs: {out}/summary.json, recording.h5")
    return 0
