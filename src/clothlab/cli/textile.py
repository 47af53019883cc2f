"""``clothlab textile``: the taxonomy, the pull/twist collection, its export and its plots."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from clothlab.cli.executor_args import add_executor_args, executor_settings


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``textile`` command group."""
    p = sub.add_parser(
        "textile", help="textile experiments (Paper D): taxonomy, collect, export, plot"
    )
    group = p.add_subparsers(dest="textile_command", metavar="SUBCOMMAND", required=True)

    t = group.add_parser(
        "taxonomy",
        help="print the textile taxonomy (fibre × production method)",
        description="Print the textile taxonomy as two trees, fibre material and production "
        "method, marking the members the four studied classes use.",
    )
    t.add_argument("--kind", choices=("fibre", "method"), help="print only one tree")
    t.add_argument("--describe", action="store_true", help="add each node's description")
    t.add_argument("--json", action="store_true", help="print the trees as JSON instead")
    t.set_defaults(run=run_taxonomy)

    c = group.add_parser(
        "collect",
        help="pull and twist every sample with two Pandas' wrist sensors; write the traces",
        description="Run the pull/twist experiment (SPEC §8) on a sample set: per sample, "
        "REPS pulls and REPS twists in blocks of five with a re-grasp before each block, 2 s "
        "of 6-axis F/T on both wrists at 1 kHz per action, streamed through a virtual CAN "
        "bus. Writes DIR/collection.json, DIR/samples/<id>.npz (one per finished sample) and "
        "DIR/summary.json. Resumable: run again with the same --out to finish.",
        epilog="Paper D's full collection: clothlab textile collect --samples all --reps 20 "
        "--out DIR (40 samples × 40 actions; see docs/textile.md for its wall time).",
    )
    c.add_argument(
        "--samples",
        nargs="+",
        default=["all"],
        metavar="CLASS|ID",
        help="'all' (default), class names (cotton-woven …) or sample ids",
    )
    c.add_argument("--set", default="paper-d", help="sample set (default: paper-d, 40 samples)")
    c.add_argument("--reps", type=int, default=None, help="pulls and twists per sample (20)")
    c.add_argument(
        "--quick",
        action="store_true",
        help="one sample per class, 2 repetitions, coarse strip: a smoke test",
    )
    c.add_argument(
        "--coarse",
        action="store_true",
        help="the --quick strip and solves (4 cm cells, 20 Hz) with the full protocol on the "
        "chosen samples and repetitions: a pilot dataset in a fraction of the time",
    )
    c.add_argument("--no-can", action="store_true", help="skip the CAN stream")
    c.add_argument("--out", required=True, metavar="DIR", help="collection directory")
    add_executor_args(c, "sample")
    c.set_defaults(run=run_collect)

    e = group.add_parser(
        "export",
        help="export a collection to Parquet or HDF5 with a manifest",
        description="Export a collection directory to one Parquet or HDF5 file (one row per "
        "repetition) and FILE.manifest.json (units, frames, rates, labels, checksums).",
    )
    e.add_argument("collection", metavar="DIR", help="collection directory")
    e.add_argument("--format", default="parquet", choices=("parquet", "hdf5"))
    e.add_argument(
        "--downsample",
        type=int,
        default=None,
        metavar="N",
        help="average-downsample each trace to N values (default: raw 1 kHz)",
    )
    e.add_argument("--out", required=True, metavar="FILE", help="output file")
    e.set_defaults(run=run_export)

    pl = group.add_parser(
        "plot",
        help="mean ± std F/T traces per class (PNG)",
        description="Plot each class's mean ± std trace of every channel, one PNG per action "
        "and arm: pull-active.png, pull-passive.png, twist-active.png, twist-passive.png.",
    )
    pl.add_argument("collection", metavar="DIR", help="collection directory")
    pl.add_argument("--out", default=None, metavar="DIR", help="output folder (default: DIR/plots)")
    pl.set_defaults(run=run_plot)


def run_taxonomy(args: argparse.Namespace) -> int:
    """Print the taxonomy."""
    from clothlab.textile.taxonomy import as_dict, render_tree

    if args.json:
        print(json.dumps(as_dict(), indent=2))
    else:
        print(render_tree(args.kind, describe=args.describe))
    return 0


def run_collect(args: argparse.Namespace) -> int:
    """Run the collection."""
    from dataclasses import replace

    from clothlab.textile.collect import collect, quick_cfg
    from clothlab.textile.experiment import ExperimentCfg
    from clothlab.textile.samples import select_samples

    where = executor_settings(args)
    cfg = quick_cfg() if args.quick else ExperimentCfg()
    if args.coarse and not args.quick:
        quick = quick_cfg()
        cfg = replace(cfg, solve_rate_hz=quick.solve_rate_hz, cell_m=quick.cell_m)
    if args.reps is not None:
        cfg = replace(cfg, reps=args.reps)
    if args.no_can:
        cfg = replace(cfg, can=False)
    samples = select_samples("quick" if args.quick else args.set, args.samples)
    out = Path(args.out)
    reports = collect(out, samples, cfg, workers=args.workers, **where)
    summary = json.loads((out / "summary.json").read_text())
    print(f"{len(reports)} samples collected now; {len(summary['samples'])} in {out}")
    for name, c in summary["classes"].items():
        print(
            f"  {name:16s} peak pull |Fz| {c['peak_pull_force_N']:6.2f} N, "
            f"peak twist |Tz| {c['peak_twist_torque_Nm']:.3f} N·m ({c['samples']} samples)"
        )
    print(f"traces: {out / 'samples'}; export with: clothlab textile export {out} --out FILE")
    return 0


def run_export(args: argparse.Namespace) -> int:
    """Export a collection."""
    from clothlab.textile.export import export_collection, manifest_path

    path = export_collection(args.collection, args.out, args.format, args.downsample)
    print(f"wrote {path} and {manifest_path(path)}")
    return 0


def run_plot(args: argparse.Namespace) -> int:
    """Plot per-class traces."""
    from clothlab.textile.plot import plot_class_traces
    from clothlab.textile.traces import load_collection

    meta, samples = load_collection(Path(args.collection))
    out = Path(args.out) if args.out else Path(args.collection) / "plots"
    for path in plot_class_traces(meta, samples, out):
        print(f"wrote {path}")
    return 0
