"""``icerisk factors``: risk under each combination of unfavourable factors (Table 6)."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from harness import campaign
from harness import scenario as scenario_mod
from harness.commands.study import add_execution_arguments
from harness.factors import run_factors, table_rows
from harness.manifest import CampaignFolderError


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``factors`` sub-command."""
    parser = subparsers.add_parser(
        "factors", help="risk for each combination of unfavourable factors (paper Table 6)",
        description="Fly a campaign for each combination of the scenario's unfavourable factors "
        "(none; icing; icing + AOA fault; icing + elevator jam; all three) and tabulate the "
        "risks with intervals and levels.")
    parser.add_argument("scenario", metavar="SCENARIO", help="scenario name or TOML path")
    parser.add_argument("--runs", type=int, required=True, metavar="N",
                        help="runs per combination (>= 30)")
    add_execution_arguments(parser)
    parser.add_argument("--boot", type=int, default=199, metavar="B",
                        help="bootstrap size of the goodness-of-fit p-values (default 199)")
    parser.add_argument("--out", type=Path, required=True, metavar="DIR", help="output folder")
    parser.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Handle ``icerisk factors``."""
    if args.runs < 30:
        print(f"icerisk factors: --runs must be >= 30, got {args.runs}", file=sys.stderr)
        return 2
    try:
        scenario_mod.load(args.scenario, args.set)
        executor = campaign.make_executor(args.backend, args.workers, args.scheduler)
        result = run_factors(args.scenario, args.set, args.runs, args.seed, args.out, executor,
                             args.backend, n_boot_gof=args.boot)
    except (ValueError, CampaignFolderError) as error:
        print(f"icerisk factors: {error}", file=sys.stderr)
        return 2
    header, rows = table_rows(result["combinations"])
    for row in rows:
        if row[1] == "joint" or (row[1] == "empirical" and row[6]):
            p = row[2]
            text = "n/a" if isinstance(p, float) and math.isnan(p) else f"{p:.4g}"
            print(f"{row[0]:36s} {row[1]:9s} p = {text} [{row[3]:.4g}, {row[4]:.4g}] "
                  f"level {row[5]}")
    for key, verdict in result["monotone"].items():
        answer = ("yes" if verdict["strict"] else "never decreases, but not strictly"
                  if verdict["holds"] else "no: " + "; ".join(verdict["violations"]))
        print(f"risk grows with the number of factors ({key}): {answer}")
    print(f"written to {args.out}")
    return 0
