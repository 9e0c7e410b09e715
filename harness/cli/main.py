"""The ``icerisk`` command line.

Each sub-command lives in its own module under ``harness/cli/commands/`` exposing
``register(subparsers)``; this module only assembles them. Only the module of the command given
is imported (all of them for ``icerisk --help``), so ``icerisk analyze`` and ``icerisk export``
load neither JSBSim nor the native model.
"""

from __future__ import annotations

import argparse
import importlib
import os
import signal
import sys
from collections.abc import Sequence

#: Commands that resume when they are given again on the same output folder.
RESUMABLE = ("campaign", "window", "study", "factors")


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised in the main thread like Ctrl-C so that the same clean-up runs."""


def _terminate(signum, frame) -> None:
    raise Terminated()


#: Sub-command modules, in the order ``icerisk --help`` lists them.
COMMAND_MODULES: tuple[str, ...] = (
    "trim", "modes", "polar", "fly", "campaign", "export", "analyze", "window", "hud", "compare",
    "study", "factors", "reliability", "sensitivity",
)


def build_parser(commands: Sequence[str] = COMMAND_MODULES) -> argparse.ArgumentParser:
    """Return the argument parser with the given sub-commands registered (default: all)."""
    parser = argparse.ArgumentParser(
        prog="icerisk",
        description="Quantitative flight-risk assessment under icing (JSBSim 747-class model).",
    )
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in commands:
        importlib.import_module(f"icerisk.cli.commands.{name}").register(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the ``icerisk`` command; return its exit status."""
    os.environ.setdefault("JSBSIM_DEBUG", "0")
    argv = sys.argv[1:] if argv is None else list(argv)
    given = next((a for a in argv if not a.startswith("-")), None)
    commands = (given,) if given in COMMAND_MODULES else COMMAND_MODULES
    args = build_parser(commands).parse_args(argv)
    previous = signal.signal(signal.SIGTERM, _terminate)
    try:
        return int(args.handler(args) or 0)
    except KeyboardInterrupt as stop:  # Ctrl-C or SIGTERM: one line, no traceback
        name = "SIGTERM" if isinstance(stop, Terminated) else "SIGINT (Ctrl-C)"
        hint = ("; what was finished is kept: rerun the same command to resume"
                if args.command in RESUMABLE else "")
        print(f"icerisk {args.command}: stopped by {name}{hint}", file=sys.stderr)
        return 143 if isinstance(stop, Terminated) else 130
    except ConnectionError as error:  # e.g. the Dask scheduler went away
        print(f"icerisk {args.command}: {error}", file=sys.stderr)
        return 1
    finally:
        signal.signal(signal.SIGTERM, previous)


if __name__ == "__main__":
    sys.exit(main())
