"""``clothlab assets``: generated assets with provenance; for now the dressing heads of Task 3."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, Any

from clothlab.errors import ConfigError, UnknownNameError

if TYPE_CHECKING:
    import numpy as np

    from clothlab.platform.head import HeadCfg

#: Files ``clothlab assets heads`` writes into DIR, besides ``head_<size>.stl`` per size.
HEADS_JSON = "heads.json"


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``assets`` command group."""
    p = sub.add_parser("assets", help="generate assets: the dressing heads (STL)")
    group = p.add_subparsers(dest="assets_command", metavar="SUBCOMMAND", required=True)
    h = group.add_parser(
        "heads",
        help="write the Task 3 dressing heads as STL meshes and heads.json",
        description="Write the benchmark's dressing heads (Task 3, partial dressing) for a "
        "T-shirt whose inner neck ring is L_n long: DIR/head_sh.stl and/or DIR/head_bh.stl "
        "(closed, outward-oriented binary STL, metres, base on z = 0, axis +z) and "
        "DIR/heads.json (diameters d_h = alpha_h L_n / pi with alpha_h 0.72 for sh and 1.11 "
        "for bh, heights, section heights, vertex and face counts, provenance). From the "
        "table up: a cone (radius d_h/4 narrowing to 5 mm, d_h/2 + 30 mm tall), the top 20 mm "
        "of a hemisphere, a 15 mm cylinder and a hemisphere, all of diameter d_h.",
        epilog="The committed assets/heads/ were made with: clothlab assets heads --out "
        "assets/heads --overwrite",
    )
    h.add_argument(
        "--neck-length",
        "--Ln",
        dest="neck_length",
        type=float,
        default=0.396,
        metavar="METRES",
        help="inner neck-ring length L_n of the T-shirt in metres, 0.2–0.8 (default: 0.396)",
    )
    h.add_argument(
        "--sizes",
        default="sh,bh",
        help="comma-separated head sizes: sh (small), bh (big) (default: sh,bh)",
    )
    h.add_argument("--out", required=True, metavar="DIR", help="output folder")
    h.add_argument("--overwrite", action="store_true", help="replace outputs already in DIR")
    h.set_defaults(run=run_heads)


def parse_sizes(text: str) -> list[str]:
    """Parse ``--sizes`` (``"sh,bh"``) into distinct known sizes, in the order given."""
    from clothlab.platform.head import HEAD_ALPHA

    sizes: list[str] = []
    for item in text.split(","):
        name = item.strip()
        if not name:
            continue
        if name not in HEAD_ALPHA:
            raise UnknownNameError("head size", name, HEAD_ALPHA)
        if name not in sizes:
            sizes.append(name)
    if not sizes:
        raise ConfigError(f"--sizes wants one or more of sh, bh separated by commas; got {text!r}")
    return sizes


def _round(x: float) -> float:
    """Round to 12 decimals (1 pm, 1e-12 m³): stable JSON, far below float32 STL precision."""
    return round(float(x), 12)


def heads_summary(
    cfgs: list[HeadCfg], meshes: dict[str, tuple[np.ndarray, np.ndarray]]
) -> dict[str, Any]:
    """The content of ``heads.json`` for the given heads and their meshes."""
    import clothlab
    from clothlab.platform.head import mesh_volume

    heads: dict[str, Any] = {}
    for cfg in cfgs:
        vertices, faces = meshes[cfg.size]
        mesh_vol = mesh_volume(vertices, faces)
        heads[cfg.size] = {
            "file": f"head_{cfg.size}.stl",
            "alpha_h": cfg.alpha,
            "diameter_m": _round(cfg.diameter_m),
            "height_m": _round(cfg.height_m),
            "cone_base_radius_m": _round(cfg.cone_base_radius_m),
            "cone_tip_radius_m": _round(cfg.cone_tip_radius_m),
            "cone_height_m": _round(cfg.cone_height_m),
            "cut_radius_m": _round(cfg.cut_radius_m),
            "lower_cut_m": _round(cfg.lower_cut_m),
            "cylinder_height_m": _round(cfg.cylinder_height_m),
            "section_z_m": {k: _round(v) for k, v in cfg.section_heights_m().items()},
            "volume_m3": _round(cfg.volume_m3),
            "mesh_volume_m3": _round(mesh_vol),
            "segments": cfg.segments,
            "rings_per_hemisphere": cfg.rings_per_hemisphere,
            "vertices": len(vertices),
            "faces": len(faces),
        }
    return {
        "neck_length_m": cfgs[0].neck_length_m,
        "units": "m",
        "frame": "base of the cone on z = 0, head axis along +z through the origin",
        "formula": "d_h = alpha_h * L_n / pi",
        "heads": heads,
        "provenance": {
            "generator": "clothlab assets heads (clothlab.platform.head.head_mesh)",
            "clothlab_version": clothlab.__version__,
        },
    }


def run_heads(args: argparse.Namespace) -> int:
    """Validate, then write one STL per size and heads.json (last)."""
    from pathlib import Path

    from clothlab.platform.atomic import write_json_atomic
    from clothlab.platform.head import HeadCfg, head_mesh, write_stl

    sizes = parse_sizes(args.sizes)
    cfgs = [HeadCfg(size=s, neck_length_m=args.neck_length) for s in sizes]
    out = Path(args.out)
    names = [f"head_{s}.stl" for s in sizes] + [HEADS_JSON]
    existing = [n for n in names if (out / n).exists()]
    if existing and not args.overwrite:
        raise ConfigError(
            f"{out} already holds {', '.join(existing)}; choose another --out or --overwrite"
        )
    meshes = {cfg.size: head_mesh(cfg) for cfg in cfgs}
    for cfg in cfgs:
        vertices, faces = meshes[cfg.size]
        header = (
            f"clothlab head {cfg.size}: d_h {cfg.diameter_m:.6f} m, L_n {cfg.neck_length_m:g} m, "
            "units m, base z=0"
        )
        write_stl(out / f"head_{cfg.size}.stl", vertices, faces, header)
    summary = heads_summary(cfgs, meshes)
    write_json_atomic(out / HEADS_JSON, summary)
    for size, h in summary["heads"].items():
        print(
            f"{size}: d_h {h['diameter_m'] * 1e3:.2f} mm, height {h['height_m'] * 1e3:.2f} mm, "
            f"{h['vertices']} vertices, {h['faces']} faces"
        )
    print(f"outputs: {out}/" + ", ".join(names))
    return 0
