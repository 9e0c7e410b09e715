"""The ``icerisk`` command line.

Each sub-command lives in its own module under ``harness/commands/`` exposing
``register(subparsers)``; this module only assembles them.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

#: Sub-command modules, in the order ``icerisk --help`` lists them.
COMMAND_MODULES: tuple[str, ...] = (
    "trim", "modes", "fly", "campaign", "export", "analyze", "window", "hud", "compare",
    "study", "factors",
)


def build_parser() -> argparse.ArgumentParser:
    """Return the argument parser with every registered sub-command."""
    parser = argparse.ArgumentParser(
        prog="icerisk",
        description="Quantitative flight-risk assessment under icing (JSBSim 747-class model).",
    )
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in COMMAND_MODULES:
        importlib.import_module(f"harness.commands.{name}").register(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the ``icerisk`` command; return its exit status."""
    os.environ.setdefault("JSBSIM_DEBUG", "0")
    args = build_parser().parse_args(argv)
    return int(args.handler(args) or 0)


if __name__ == "__main__":
    sys.exit(main())
