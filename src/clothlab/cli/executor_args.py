"""The ``--workers``, ``--executor`` and ``--address`` flags shared by long-running commands."""

from __future__ import annotations

import argparse


def add_executor_args(parser: argparse.ArgumentParser, unit: str) -> None:
    """Add the flags that choose where ``unit`` jobs (trials, samples) run."""
    group = parser.add_argument_group(
        "where it runs",
        f"One {unit} per job; this process writes every result, so the output folder and its "
        "resume behaviour are the same whichever executor ran the jobs (docs/scaling.md).",
    )
    group.add_argument(
        "--workers",
        type=int,
        default=1,
        metavar="N",
        help=f"{unit}s at once (default 1): local processes, or the CPUs of the local Ray "
        "instance started with --executor ray; ignored with --address (the cluster decides)",
    )
    group.add_argument(
        "--executor",
        choices=("local", "ray"),
        default="local",
        help=f"local: this machine's processes (default); ray: one Ray task per {unit}, on a "
        "local Ray instance or the cluster at --address (needs 'make ray')",
    )
    group.add_argument(
        "--address",
        metavar="auto|HOST:PORT",
        help="with --executor ray: a running Ray cluster, 'auto' on one of its nodes or the "
        "head's HOST:PORT (started with 'ray start --head --port=6379')",
    )


def executor_settings(args: argparse.Namespace) -> dict:
    """``executor`` and ``address`` keyword arguments, checked (an address needs ``ray``)."""
    from clothlab.errors import ConfigError

    if args.address is not None and args.executor != "ray":
        raise ConfigError("--address goes with --executor ray (a Ray cluster to run on)")
    return {"executor": args.executor, "address": args.address}
