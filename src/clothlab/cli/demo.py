"""``clothlab demo``: the main job on CPU defaults.

A short protocol suite — the towel-folding baseline from pg2 on the small towel, one trial,
coarse preset — whose score sheet (HTML, JSON, CSV, Markdown, the official .xlsx) it points to,
then every start configuration of the big towel settled on the coarse preset. Finished trials
and configurations are skipped on a re-run. (The tablecloth sub-task joins the suite with its
baseline.)
"""

from __future__ import annotations

import argparse
from pathlib import Path

DEMO_OBJECT = "towel-big"
DEMO_STARTS = ("ft", "fd", "cr", "pg1", "pg2")
#: (task, start, object, strategy, trials) of the demo's protocol suite.
DEMO_SUITE = (
    ("towel", "pg2", "towel-small", "towel-fold", 1),
    ("tablecloth", "pg2", "tablecloth", "tablecloth-spread", 1),
)


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``demo`` command."""
    p = sub.add_parser(
        "demo",
        help="a short protocol suite and every start configuration (coarse, CPU)",
        description="Runs the towel-folding baseline from pg2 (small towel, one trial) and the "
        "tablecloth-spreading baseline from pg2 (one trial) and writes their score sheets, then "
        "settles the big towel in each start configuration of "
        "the benchmark on the coarse preset (one output folder each). Finished trials and "
        "configurations are skipped, so an interrupted demo resumes.",
    )
    p.add_argument("--no-protocol", action="store_true", help="skip the protocol suite")
    p.add_argument("--out", default="out/demo", metavar="DIR", help="output folder")
    p.add_argument("--starts", default=",".join(DEMO_STARTS), help="comma-separated subset")
    p.add_argument("--preset", default="coarse", help="resolution preset (default: coarse)")
    p.add_argument("--device", default="cpu", help="warp device (default: cpu)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Run the demo and print a summary table."""
    from clothlab.cloth.job import OUTPUT_FILES, make_job, run_job

    out = Path(args.out)
    sheets = [] if args.no_protocol else _protocol_suite(out, args.preset)
    starts = [s.strip() for s in args.starts.split(",") if s.strip()]
    jobs = [
        make_job(
            DEMO_OBJECT,
            s,
            out / f"{DEMO_OBJECT}-{s}",
            preset=args.preset,
            device=args.device,
            overwrite=True,
        )
        for s in starts
    ]
    rows = []
    for job in jobs:
        if all((job.out_dir / f).exists() for f in OUTPUT_FILES):
            print(f"{job.start}: done already, skipped ({job.out_dir})")
            rows.append((job.start, "kept", None))
            continue
        print(f"{job.start}: settling {DEMO_OBJECT} ...", flush=True)
        m = run_job(job)
        rows.append((job.start, m["end_reason"], m))
    print(
        f"\n{'start':6s} {'end':11s} {'area m²':>8s} {'coverage':>9s} {'sim s':>6s} {'wall s':>7s}"
    )
    for start, end, m in rows:
        if m is None:
            print(f"{start:6s} {end:11s}")
            continue
        print(
            f"{start:6s} {end:11s} {m['area_top_m2']:8.3f} {m['table_coverage']:9.2f} "
            f"{m['sim_time_s']:6.2f} {m['wall_time_s']:7.1f}"
        )
    print(f"\noutputs: {out.resolve()}/<object>-<start>/ (recording.h5, top.png, metrics.json)")
    for path in sheets:
        print(f"score sheet: {path.resolve()}")
    return 0


def _protocol_suite(out: Path, preset: str) -> list[Path]:
    """Run the demo's sub-tasks (resuming); returns their HTML score sheets."""
    from clothlab.protocols.runner import RunCfg, run_subtask

    paths = []
    for task, start, obj, strategy, trials in DEMO_SUITE:
        folder = out / f"protocol-{task}-{start}-{obj}"
        cfg = RunCfg(task=task, start=start, object_name=obj, strategy=strategy, trials=trials,
                     preset=preset)  # fmt: skip
        print(f"{task} {start} ({obj}, {strategy}): {trials} trial(s) ...", flush=True)
        sheet = run_subtask(cfg, folder)
        man = sheet["summary"]["segments"][0]["success_rate"]["MAN"]
        print(f"  first MAN phase: {man * 100:.0f} % of trials", flush=True)
        paths.append(folder / "score_sheet.html")
    return paths
