"""``icerisk export``: write a campaign's results database as CSV or Parquet (one row per run)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from icerisk.campaign.runner import DATABASE
from icerisk.campaign.store import export_csv, export_parquet


def run(args: argparse.Namespace) -> int:
    """Handle ``icerisk export``."""
    database = Path(args.folder) / DATABASE
    if not (args.csv or args.parquet):
        print("icerisk export: give --csv FILE and/or --parquet FILE", file=sys.stderr)
        return 2
    try:
        if args.csv:
            print(f"{export_csv(database, Path(args.csv))} runs written to {args.csv}")
        if args.parquet:
            print(f"{export_parquet(database, Path(args.parquet))} runs written to "
                  f"{args.parquet}")
    except (FileNotFoundError, ValueError, RuntimeError) as error:
        print(f"icerisk export: {error}", file=sys.stderr)
        return 2
    return 0


def register(subparsers) -> None:
    """Add the ``export`` sub-command."""
    parser = subparsers.add_parser(
        "export", help="export a campaign's results",
        description="Write DIR/results.sqlite as a CSV file (and Parquet when pyarrow is "
                    "installed), one row per run ordered by run index.")
    parser.add_argument("folder", metavar="DIR", help="campaign folder")
    parser.add_argument("--csv", metavar="FILE", help="CSV file to write")
    parser.add_argument("--parquet", metavar="FILE", help="Parquet file to write (needs pyarrow)")
    parser.set_defaults(handler=run)
