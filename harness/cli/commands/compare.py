"""``icerisk compare``: fly the same draws on JSBSim and on the native model and compare them."""

from __future__ import annotations

import argparse
import sys

from icerisk import scenario as scenario_mod
from icerisk.cli import options
from icerisk.study.compare import markdown, run_compare


def run(args: argparse.Namespace) -> int:
    """Handle ``icerisk compare``."""
    try:
        summary = run_compare(args.scenario, args.set or [], args.runs, args.seed, args.out,
                              args.overlay)
    except (scenario_mod.ScenarioError, ValueError) as error:
        print(f"icerisk compare: {error}", file=sys.stderr)
        return 2
    print(markdown(summary))
    print(f"written to {args.out}")
    return 0


def register(subparsers) -> None:
    """Add the ``compare`` sub-command."""
    parser = subparsers.add_parser(
        "compare",
        help="fly the same draws on JSBSim and the native model and compare",
        description="Fly N seeded draws of a scenario on both backends; write compare.json, "
        "compare.md, overlay.png and qq.png into --out.",
    )
    options.add_scenario(parser)
    options.add_runs(parser, "number of draws", minimum=30, maximum=100_000,
                     parser_checks=False)  # icerisk.study.compare checks and says why
    options.add_seed(parser, default=1)
    parser.add_argument(
        "--overlay", type=options.bounded_int(0, 10), default=3,
        help="draws shown in overlay.png (0..10, default 3)"
    )
    options.add_out(parser)
    parser.set_defaults(handler=run)
