"""``clothlab info``: versions of clothlab and its engines, warp devices, the kernel cache."""

from __future__ import annotations

import argparse
import json


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``info`` command."""
    p = sub.add_parser(
        "info",
        help="versions, warp devices and the kernel cache",
        description="Print the versions of clothlab and the engines, the warp devices that are "
        "available, and where warp caches compiled kernels.",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    p.set_defaults(run=run)


def collect() -> dict:
    """Gather what ``info`` prints (imports warp, which initialises it)."""
    from clothlab.platform.provenance import package_versions, provenance

    facts = provenance()
    from clothlab.platform.engine import import_warp

    wp = import_warp()
    wp.init()
    facts["warp_devices"] = [str(d) for d in wp.get_devices()]
    facts["cuda_available"] = wp.is_cuda_available()
    facts["warp_kernel_cache"] = str(wp.config.kernel_cache_dir)
    facts["packages"] = package_versions()
    return facts


def run(args: argparse.Namespace) -> int:
    """Print the facts."""
    facts = collect()
    if args.json:
        print(json.dumps(facts, indent=2))
        return 0
    print(f"clothlab {facts['clothlab_version']}  (git {facts['git_revision'] or 'unknown'})")
    print(f"python {facts['python_version']} on {facts['platform']}")
    print("engines and libraries:")
    for name, version in facts["packages"].items():
        print(f"  {name:24s} {version or 'not installed'}")
    print(f"warp devices: {', '.join(facts['warp_devices'])}")
    print(f"warp kernel cache: {facts['warp_kernel_cache']}")
    return 0
