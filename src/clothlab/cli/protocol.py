"""``clothlab protocol``: list the benchmark tasks, run a sub-task's trials, rebuild reports."""

from __future__ import annotations

import argparse
import json

from clothlab.cli.executor_args import add_executor_args, executor_settings
from clothlab.protocols.dressing_layout import DRESSING_LAYOUTS


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``protocol`` command group."""
    p = sub.add_parser("protocol", help="benchmark tasks: list, run trials, rebuild score sheets")
    group = p.add_subparsers(dest="protocol_command", metavar="SUBCOMMAND", required=True)
    lst = group.add_parser("list", help="tasks, their start configurations and the strategies")
    lst.add_argument("--json", action="store_true", help="print JSON")
    lst.set_defaults(run=run_list)
    run = group.add_parser(
        "run",
        help="run the trials of one sub-task and write its score sheets",
        description="Runs TASK from start configuration --start with a strategy, --trials times "
        "(the benchmark's five by default), each with its own seed; writes per-trial recordings, "
        "pictures and videos under DIR/trials/ and the score sheet as DIR/score_sheet.{json,csv,"
        "md,html,xlsx}. Interrupted runs resume: finished trials are kept and skipped.",
    )
    run.add_argument("task", help="tablecloth, towel or dressing (see 'clothlab protocol list')")
    run.add_argument("--start", required=True, help="start configuration (pg2, pg1, ft, cr, fd)")
    run.add_argument("--object", help="cloth object (default: the task's first)")
    dress = run.add_argument_group(
        "dressing (Task 3)",
        "The head is made for the T-shirt: d_h = alpha_h L_n / pi with L_n the simulated "
        "shirt's own neck-ring length.",
    )
    dress.add_argument("--head", choices=("sh", "bh"), help="head size: small or big (required)")
    dress.add_argument("--tshirt", help="T-shirt preset: zara-l, hm-s, hm-female-s (default: hm-s)")
    for letter, what in (("A", "neck width"), ("B", "length, 0.50"), ("C", "back neck drop"),
                         ("D", "front neck drop")):  # fmt: skip
        dress.add_argument(
            f"--{letter}", type=float, metavar="M", help=f"custom T-shirt: {what} [m]"
        )
    dress.add_argument(
        "--Ln",
        type=float,
        metavar="M",
        help="custom T-shirt: its measured neck-ring length [m]; the heads are made from it "
        "(default: the simulated shirt's own ring length)",
    )
    dress.add_argument(
        "--collar-stretch",
        type=float,
        metavar="N_PER_M",
        help="the rib-knit neckband: the stretch and area stiffness [N/m] of the shirt's 2 cm "
        "collar band (default 300, a fifth of the body jersey's 1500 N/m; 0: no band, the "
        "collar is body fabric; docs/tshirt.md)",
    )
    dress.add_argument(
        "--layout",
        choices=tuple(DRESSING_LAYOUTS),
        help="the scene: pedestals (default; the table 0.60 m, the robots on 0.13 m pedestals, "
        "the crown 0.38 m above the table as in Paper C) or table (everything on one 0.73 m "
        "table, the crown 0.25 m above it: clothlab's layout before 2026-12-24)",
    )
    run.add_argument("--strategy", help="strategy (default: the task's baseline)")
    run.add_argument("--trials", type=int, default=5, help="number of trials (default 5)")
    run.add_argument(
        "--only", type=_trial_list, metavar="K[,K…]",
        help="run only these trials of the --trials (e.g. 2,5), to share one run between "
        "machines: the others are left for another call; the sheet covers every finished trial",
    )  # fmt: skip
    run.add_argument("--preset", default="coarse", help="cloth resolution (default: coarse)")
    run.add_argument("--seed", type=int, default=0, help="run seed (default 0)")
    run.add_argument(
        "--force-precision", default="float32", metavar="float32|float64",
        help="the force solves' path (part of the run): float32 (default) or float64, exact "
        "element Hessians; on cloth against a head more solves converge, so more readings are "
        "valid (measured on two dressing trials: 39-40 %% of the MAN samples against "
        "10-12 %%), for 40-50 %% more wall time (docs/forces.md)",
    )  # fmt: skip
    run.add_argument("--out", required=True, metavar="DIR", help="run folder")
    run.add_argument("--overwrite", action="store_true", help="discard trials already in DIR")
    run.add_argument("--quiet", action="store_true", help="no progress bar")
    run.add_argument(
        "--snapshot-every", type=float, default=0.0, metavar="S",
        help="also store the cloth's vertices in each recording every S seconds of simulated "
        "time (default 0: only at the phase boundaries and the end)",
    )  # fmt: skip
    add_executor_args(run, "trial")
    run.add_argument(
        "--batch", type=int, default=1, metavar="N",
        help="run N trials at once as N worlds of one model, in lockstep (docs/performance.md); "
        "with --workers W or Ray, W such groups run at once, one a process (default 1: one "
        "trial at a time)",
    )  # fmt: skip
    run.add_argument(
        "--device",
        help="Warp device of batched worlds: cpu (default) or cuda[:N]; only with --batch",
    )
    run.set_defaults(run=run_run)
    rep = group.add_parser(
        "report",
        help="rebuild a run's score sheets from its recordings alone",
        description="Scores every trial of DIR again from its recording.h5 and rewrites "
        "DIR/score_sheet.*; the simulator is not run.",
    )
    rep.add_argument("dir", metavar="DIR", help="a run folder of 'clothlab protocol run'")
    rep.set_defaults(run=run_report)
    join = group.add_parser(
        "join",
        help="join the folders of one run shared with --only into one run folder",
        description="Copies the finished trials of the run folders DIR… (the parts of one run, "
        "e.g. made with 'protocol run --only' on several machines) into OUT and writes its "
        "score sheets. Every folder must hold the same run (config, seeds, grasp model); a "
        "trial found twice must be the same trial, and nothing in OUT is replaced. OUT may be "
        "new, empty, or a folder of the same run. Nothing is simulated.",
        epilog="Example: clothlab protocol join runs/sh-pg2 runs/sh-pg2-vm runs/sh-pg2-gpu",
    )
    join.add_argument("out", metavar="OUT", help="the joined run folder")
    join.add_argument("dirs", nargs="+", metavar="DIR", help="run folders of 'protocol run'")
    join.set_defaults(run=run_join)
    cmp_ = group.add_parser(
        "compare",
        help="one table of many runs beside the published real-robot baselines",
        description="Reads the score sheet (score_sheet.json) of every run folder and prints one "
        "row per run and segment: the successes of each phase, the mean time and end-effector "
        "force min / avg / max over the successful trials, the share of force samples that "
        "were measurements, Task 3's largest head force and the wall time per trial, beside "
        "Paper C's Table C.2 row for the sub-task (first segment). Nothing is simulated.",
        epilog="Example: clothlab protocol compare runs/dressing-*/ --out table.md",
    )
    cmp_.add_argument("dirs", nargs="+", metavar="DIR", help="run folders of 'protocol run'")
    cmp_.add_argument(
        "--format",
        choices=("md", "csv", "json"),
        help="table format (default: from --out's suffix, else md)",
    )
    cmp_.add_argument("--out", metavar="FILE", help="write the table here (default: print it)")
    cmp_.set_defaults(run=run_compare)


def run_list(args: argparse.Namespace) -> int:
    """Print the tasks and strategies."""
    from clothlab.protocols.strategies import strategies
    from clothlab.protocols.tasks import PROTOCOLS

    tasks = {
        n: {"task": s.task, "title": s.title, "objects": list(s.objects), "starts": list(s.starts),
            "assumptions": [a.text for a in s.assumptions], "folds": s.folds}
        for n, s in PROTOCOLS.items()
    }  # fmt: skip
    strats = {
        n: {"description": c.description, "team": c.team,
            "supports": {t: list(v) for t, v in c.supports.items()},
            "assumptions": sorted(c.assumptions)}
        for n, c in strategies().items()
    }  # fmt: skip
    if args.json:
        print(json.dumps({"tasks": tasks, "strategies": strats}, indent=2))
        return 0
    for n, t in tasks.items():
        print(f"{n:<11} {t['title']}; starts {', '.join(t['starts'])}; "
              f"objects {', '.join(t['objects'])}")  # fmt: skip
    print()
    width = max(map(len, strats))
    for n, c in strats.items():
        supports = "; ".join(f"{t}: {', '.join(v)}" for t, v in c["supports"].items())
        print(f"{n:<{width}} {c['description']} [{c['team']}] ({supports})")
    return 0


def run_run(args: argparse.Namespace) -> int:
    """Run a sub-task."""
    from pathlib import Path

    from clothlab.protocols.runner import RunCfg, run_subtask
    from clothlab.protocols.strategies import default_strategy
    from clothlab.protocols.tasks import get_protocol

    spec = get_protocol(args.task)
    where = executor_settings(args)
    obj, measures = _object(args, spec)
    cfg = RunCfg(
        task=args.task, start=args.start, object_name=obj,
        strategy=args.strategy or default_strategy(args.task), trials=args.trials,
        preset=args.preset, seed=args.seed, workers=args.workers, head=args.head,
        tshirt_measures=measures, snapshot_every_s=args.snapshot_every,
        collar_stretch_n_m=args.collar_stretch, layout=args.layout,
        force_precision=args.force_precision,
    )  # fmt: skip
    bar = None
    if not args.quiet:
        from tqdm import tqdm

        bar = tqdm(total=cfg.trials, unit="trial", desc=f"{cfg.task} {cfg.start}")

    def progress(done: int, total: int) -> None:
        if bar is not None:
            bar.n = done
            bar.refresh()

    try:
        sheet = run_subtask(
            cfg,
            Path(args.out),
            overwrite=args.overwrite,
            progress=progress,
            **where,
            batch=args.batch,
            device=args.device,
            only=args.only,
        )
    finally:
        if bar is not None:
            bar.close()
    _print_summary(sheet, Path(args.out))
    return 0


def _trial_list(text: str) -> list[int]:
    """``--only``'s value: trial numbers separated by commas."""
    try:
        return [int(k) for k in text.split(",") if k.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"{text!r}: give trial numbers separated by commas, e.g. 2,5"
        ) from None


def _object(args: argparse.Namespace, spec) -> tuple[str, tuple[float, ...] | None]:
    """The cloth object and, for a custom T-shirt, its measures A–D."""
    from clothlab.errors import ConfigError

    letters = [getattr(args, k) for k in "ABCD"]
    if spec.name != "dressing":
        if (args.head or args.tshirt or any(v is not None for v in letters) or args.Ln
                or args.collar_stretch is not None or args.layout):  # fmt: skip
            raise ConfigError(
                "--head, --tshirt, --A…--D, --Ln, --collar-stretch and --layout are for the "
                "dressing task"
            )
        return args.object or spec.objects[0], None
    if args.Ln is not None and any(v is None for v in letters):
        raise ConfigError("--Ln goes with a custom T-shirt (--A --B --C --D)")
    if any(v is not None for v in letters):
        if None in letters or args.tshirt or args.object:
            raise ConfigError("a custom T-shirt needs all of --A --B --C --D, and no --tshirt")
        return "custom", (*letters, args.Ln) if args.Ln is not None else tuple(letters)
    return args.tshirt or args.object or "hm-s", None


def run_report(args: argparse.Namespace) -> int:
    """Rebuild a run's sheets from its recordings."""
    from pathlib import Path

    from clothlab.protocols.report import write_report

    sheet = write_report(Path(args.dir), rejudge=True)
    _print_summary(sheet, Path(args.dir))
    return 0


def run_join(args: argparse.Namespace) -> int:
    """Join the folders of one run."""
    from pathlib import Path

    from clothlab.protocols.join import join_runs

    sheet, taken = join_runs(Path(args.out), [Path(d) for d in args.dirs])
    n = len(taken)
    print(f"joined {n} trial{'s' * (n != 1)} into {args.out}: "
          f"{', '.join(str(k) for k in sorted(taken)) or 'none new'}")  # fmt: skip
    _print_summary(sheet, Path(args.out))
    return 0


def run_compare(args: argparse.Namespace) -> int:
    """Print or write the table of many runs."""
    from pathlib import Path

    from clothlab.errors import ConfigError
    from clothlab.protocols.compare import compare_rows, to_csv, to_json, to_markdown

    out = Path(args.out) if args.out else None
    fmt = args.format or {".csv": "csv", ".json": "json"}.get(out.suffix if out else "", "md")
    if out is not None and not out.parent.is_dir():
        raise ConfigError(f"--out: the folder {out.parent} does not exist")
    rows = compare_rows([Path(d) for d in args.dirs])
    text = {"md": to_markdown, "csv": to_csv, "json": to_json}[fmt](rows)
    if out is None:
        print(text, end="")
    else:
        out.write_text(text)
        n, k = len(rows), len(args.dirs)
        print(f"{n} row{'s' * (n != 1)} from {k} run{'s' * (k != 1)}: {out}")
    return 0


def _print_summary(sheet: dict, out) -> None:
    print(f"{sheet['title']} — {sheet['object']} {sheet['object_code']}, start {sheet['start']},"
          f" strategy {sheet['strategy']}, {len(sheet['trials'])} trials")  # fmt: skip
    for i, seg in enumerate(sheet["summary"]["segments"]):
        rates = ", ".join(f"{p} {r * 100:.0f} %" for p, r in seg["success_rate"].items()
                          if r is not None)  # fmt: skip
        t = seg["time_s"]["mean"]
        print(f"  segment {i + 1}: {rates}" + (f"; time {t:.1f} s" if t is not None else ""))
    print(f"score sheet: {out / 'score_sheet.html'}")
