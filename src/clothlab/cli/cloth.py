"""``clothlab cloth``: the cloth objects, their start configurations, and the settle job."""

from __future__ import annotations

import argparse
import json

from clothlab.errors import ConfigError


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``cloth`` command group."""
    p = sub.add_parser("cloth", help="cloth objects, start configurations, settle")
    group = p.add_subparsers(dest="cloth_command", metavar="SUBCOMMAND", required=True)
    lst = group.add_parser("list", help="registered objects, materials, start configs, presets")
    lst.add_argument("--json", action="store_true", help="print JSON")
    lst.set_defaults(run=run_list)
    s = group.add_parser(
        "settle",
        help="lay a cloth out in a start configuration, let it settle, measure it",
        description="Lay a cloth object out in one of the benchmark's start configurations "
        "(ft flat, fd folded, cr crumpled, pg1/pg2 pre-grasped by kinematic anchors), let it "
        "settle on the table, and write DIR/recording.h5, DIR/top.png and DIR/metrics.json.",
    )
    s.add_argument("--object", default="towel-big", help="cloth object (default: towel-big)")
    s.add_argument("--start", required=True, help="start configuration: ft, fd, cr, pg1, pg2")
    s.add_argument("--preset", default="coarse", help="resolution: coarse (default), default, fine")
    s.add_argument("--seed", type=int, default=0, help="seed of the trial (default: 0)")
    s.add_argument("--device", default="cpu", help="warp device: cpu (default), cuda, cuda:N")
    s.add_argument(
        "--table",
        metavar="LxWxH",
        help="table size in metres (default 1.2x0.7x0.73; protocol: L 1.20–1.85, W 0.70–0.80, "
        "H 0.72–0.75)",
    )
    contact = s.add_mutually_exclusive_group()
    contact.add_argument("--self-contact", dest="self_contact", action="store_true", default=None)
    contact.add_argument("--no-self-contact", dest="self_contact", action="store_false")
    s.add_argument("--out", required=True, metavar="DIR", help="output folder")
    s.add_argument("--overwrite", action="store_true", help="replace outputs already in DIR")
    s.add_argument("--quiet", action="store_true", help="no progress bar")
    s.set_defaults(run=run_settle)


def parse_table(text: str | None):
    """Parse ``LxWxH`` into a TableCfg (validated against the protocol ranges)."""
    from clothlab.platform.table import TableCfg

    if text is None:
        return TableCfg()
    try:
        length, width, height = (float(x) for x in text.lower().split("x"))
    except ValueError:
        raise ConfigError(
            f"--table wants LxWxH in metres, e.g. 1.2x0.7x0.73; got {text!r}"
        ) from None
    return TableCfg(length, width, height)


def run_list(args: argparse.Namespace) -> int:
    """Print the registries."""
    from clothlab.cloth.materials import MATERIALS
    from clothlab.cloth.objects import OBJECTS
    from clothlab.cloth.resolution import RESOLUTIONS
    from clothlab.cloth.start import START_CONFIGURATIONS

    if args.json:
        from dataclasses import asdict

        reg = {
            "objects": OBJECTS,
            "materials": MATERIALS,
            "start_configurations": START_CONFIGURATIONS,
            "presets": RESOLUTIONS,
        }
        print(
            json.dumps({k: {n: asdict(e) for n, e in v.items()} for k, v in reg.items()}, indent=2)
        )
        return 0
    print("objects:")
    for o in OBJECTS.values():
        print(
            f"  {o.name:20s} {o.length_m:.2f} x {o.width_m:.2f} m  {o.material:18s} {o.description}"
        )
    print("start configurations:")
    for s in START_CONFIGURATIONS.values():
        print(f"  {s.code:5s} {s.description}")
    print("presets:")
    for r in RESOLUTIONS.values():
        print(
            f"  {r.name:8s} cells {r.cell_size_m * 100:g} cm (at most {r.max_cells_along_length} "
            f"along the length), physics {r.physics_rate_hz:g} Hz, {r.iterations} iterations"
        )
    print("materials: " + ", ".join(MATERIALS))
    return 0


def run_settle(args: argparse.Namespace) -> int:
    """Validate, run and report a settle job."""
    from clothlab.cloth.job import make_job, run_job

    job = make_job(
        args.object,
        args.start,
        args.out,
        preset=args.preset,
        seed=args.seed,
        device=args.device,
        table=parse_table(args.table),
        self_contact=args.self_contact,
        overwrite=args.overwrite,
    )
    bar = None
    if not args.quiet:
        from tqdm import tqdm

        bar = tqdm(
            total=None,
            unit="sim-s",
            desc=f"{args.object} {args.start}",
            leave=False,
            bar_format="{desc}: {n:.2f} simulated s [{elapsed}]",
            mininterval=0.5,
            disable=None,
        )
    try:
        metrics = run_job(
            job, progress=(lambda t: bar.update(t - bar.n)) if bar is not None else None
        )
    finally:
        if bar is not None:
            bar.close()
    print(
        f"{args.object} {args.start}: {metrics['end_reason']} after {metrics['sim_time_s']:.2f} "
        f"simulated s ({metrics['wall_time_s']:.1f} s wall); top-view area "
        f"{metrics['area_top_m2']:.3f} m², table coverage {metrics['table_coverage']:.2f}"
    )
    print(f"outputs: {job.out_dir}/recording.h5, top.png, metrics.json")
    return 0 if metrics["end_reason"] in ("settled", "time-limit") else 1
