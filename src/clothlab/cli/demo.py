"""``clothlab demo``: the main job on CPU defaults.

For now: every start configuration of the big towel, settled on the coarse preset (the protocol
suite replaces it). Finished configurations are skipped on a re-run.
"""

from __future__ import annotations

import argparse
from pathlib import Path

DEMO_OBJECT = "towel-big"
DEMO_STARTS = ("ft", "fd", "cr", "pg1", "pg2")


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``demo`` command."""
    p = sub.add_parser(
        "demo",
        help="settle the big towel in every start configuration (coarse, CPU)",
        description="Settle the big towel in each start configuration of the benchmark on the "
        "coarse preset and write one output folder per configuration. Configurations whose "
        "outputs exist already are skipped, so an interrupted demo resumes.",
    )
    p.add_argument("--out", default="out/demo", metavar="DIR", help="output folder")
    p.add_argument("--starts", default=",".join(DEMO_STARTS), help="comma-separated subset")
    p.add_argument("--preset", default="coarse", help="resolution preset (default: coarse)")
    p.add_argument("--device", default="cpu", help="warp device (default: cpu)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Run the demo and print a summary table."""
    from clothlab.cloth.job import OUTPUT_FILES, make_job, run_job

    out = Path(args.out)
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
    return 0
