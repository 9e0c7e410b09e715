"""Options shared by the ``icerisk`` sub-commands, defined once.

Each ``add_*`` function adds one group of options to a sub-command's parser, with the same
names, metavars, defaults and help text everywhere: the scenario and its ``--set`` overrides,
the flight model, where the runs are flown (``--workers`` or ``--scheduler``), the root seed,
the number of runs and the output folder.
"""

from __future__ import annotations

import argparse
from pathlib import Path

#: Flight models a sub-command can fly on.
BACKENDS = ("jsbsim", "native", "native-compiled")


def add_scenario(parser: argparse.ArgumentParser) -> None:
    """Add SCENARIO and the repeatable ``--set KEY=VALUE`` override."""
    parser.add_argument("scenario", metavar="SCENARIO",
                        help="shipped scenario name (e.g. paper-case) or path to a .toml file")
    add_overrides(parser)


def add_overrides(parser: argparse.ArgumentParser) -> None:
    """Add the repeatable ``--set KEY=VALUE`` scenario override."""
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="override a scenario field, e.g. --set icing.eta_final=0.3 "
                             "(repeatable; a random field becomes fixed)")


def add_backend(parser: argparse.ArgumentParser) -> None:
    """Add ``--backend jsbsim|native``."""
    parser.add_argument("--backend", default="jsbsim", choices=BACKENDS,
                        help="flight model (default jsbsim, the reference; native: the numpy "
                             "model; native-compiled: its numba kernels, needs icerisk[fast])")


def add_execution(parser: argparse.ArgumentParser) -> None:
    """Add ``--backend`` and where the runs fly: ``--workers W`` or ``--scheduler ADDRESS``."""
    add_backend(parser)
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, metavar="W",
                       help="worker processes, >= 1 (default: the CPU count)")
    where.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                       help="Dask distributed scheduler address instead of a local pool")


def add_seed(parser: argparse.ArgumentParser, default: int = 0) -> None:
    """Add ``--seed S``, the root seed of every random stream."""
    parser.add_argument("--seed", type=int, default=default, metavar="S",
                        help=f"root seed of every random stream, >= 0 (default {default})")


def add_runs(parser: argparse.ArgumentParser, what: str, *, default: int | None = None,
             minimum: int = 1) -> None:
    """Add ``--runs N`` (required when ``default`` is None), stating its minimum."""
    text = f"{what} (>= {minimum}" + (f"; default {default})" if default is not None else ")")
    parser.add_argument("--runs", type=int, metavar="N", default=default,
                        required=default is None, help=text)


def add_out(parser: argparse.ArgumentParser, what: str = "output folder") -> None:
    """Add the required ``--out DIR``."""
    parser.add_argument("--out", type=Path, required=True, metavar="DIR", help=what)
