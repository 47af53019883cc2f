"""Entry point of the ``clothlab`` command: parses arguments and dispatches to command groups."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from clothlab import __version__
from clothlab.errors import ClothlabError


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every command."""
    from clothlab.cli import analysis, assets, cloth, demo, info, lsr, protocol, robots, textile

    parser = argparse.ArgumentParser(
        prog="clothlab",
        description=(
            "Bimanual cloth and textile manipulation experiments in simulation: the cloth "
            "benchmark's start configurations and measurements on a Newton (VBD) cloth world."
        ),
        epilog="Run 'clothlab COMMAND --help' for the options of a command.",
    )
    parser.add_argument("--version", action="version", version=f"clothlab {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    info.register(sub)
    cloth.register(sub)
    demo.register(sub)
    robots.register(sub)
    protocol.register(sub)
    assets.register(sub)
    textile.register(sub)
    analysis.register(sub)
    lsr.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the process exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.run(args) or 0)
    except ClothlabError as err:
        print(f"clothlab: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("clothlab: interrupted; finished outputs were kept", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
