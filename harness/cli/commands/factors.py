"""``icerisk factors``: risk under each combination of unfavourable factors (Table 6)."""

from __future__ import annotations

import argparse
import math
import sys

from icerisk import scenario as scenario_mod
from icerisk.campaign import runner as campaign
from icerisk.campaign.lock import FolderBusyError
from icerisk.campaign.manifest import CampaignFolderError
from icerisk.cli import options
from icerisk.study.factors import run_factors, table_rows


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``factors`` sub-command."""
    parser = subparsers.add_parser(
        "factors", help="risk for each combination of unfavourable factors (paper Table 6)",
        description="Fly a campaign for each combination of the scenario's unfavourable factors "
        "(none; icing; icing + AOA fault; icing + elevator jam; all three) and tabulate the "
        "risks with intervals and levels.")
    options.add_scenario(parser)
    options.add_runs(parser, "runs per combination", minimum=30)
    options.add_execution(parser)
    options.add_seed(parser)
    parser.add_argument("--boot", type=options.bounded_int(1), default=199, metavar="B",
                        help="bootstrap size of the goodness-of-fit p-values (>= 1; default "
                             "199)")
    options.add_out(parser)
    options.add_json(parser)
    parser.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Handle ``icerisk factors``."""
    try:
        scenario_mod.load(args.scenario, args.set)
        executor = campaign.make_executor(args.backend, args.workers, args.scheduler)
        result = run_factors(args.scenario, args.set, args.runs, args.seed, args.out, executor,
                             args.backend, n_boot_gof=args.boot)
    except (ValueError, CampaignFolderError, FolderBusyError) as error:
        print(f"icerisk factors: {error}", file=sys.stderr)
        return 2
    header, rows = table_rows(result["combinations"])
    lines = []
    for row in rows:
        if row[1] == "joint" or (row[1] == "empirical" and row[6]):
            p = row[2]
            text = "n/a" if isinstance(p, float) and math.isnan(p) else f"{p:.4g}"
            lines.append(f"{row[0]:36s} {row[1]:9s} p = {text} [{row[3]:.4g}, {row[4]:.4g}] "
                         f"level {row[5]}")
    for key, verdict in result["monotone"].items():
        answer = ("yes" if verdict["strict"] else "never decreases, but not strictly"
                  if verdict["holds"] else "no: " + "; ".join(verdict["violations"]))
        lines.append(f"risk grows with the number of factors ({key}): {answer}")
    lines.append(f"written to {args.out}")
    options.emit(args, lines, {
        "command": "factors", "out": str(args.out), "runs": args.runs, "seed": args.seed,
        "table": [dict(zip(header, row, strict=True)) for row in rows],
        "monotone": result["monotone"]})
    return 0
