"""``icerisk export``: write a campaign's results database as CSV or Parquet (one row per run)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from icerisk.campaign.runner import DATABASE
from icerisk.campaign.store import export_csv, export_parquet
from icerisk.cli.outputs import check_output_file


def run(args: argparse.Namespace) -> int:
    """Handle ``icerisk export``."""
    folder = Path(args.folder)
    database = folder / DATABASE
    if not (args.csv or args.parquet):
        print("icerisk export: give --csv FILE and/or --parquet FILE", file=sys.stderr)
        return 2
    try:
        inputs = (folder, database)
        outputs = [(option, check_output_file(Path(path), option, inputs))
                   for option, path in (("--csv", args.csv), ("--parquet", args.parquet)) if path]
        if len(outputs) == 2 and outputs[0][1].resolve() == outputs[1][1].resolve():
            raise ValueError(f"--csv and --parquet name the same file {args.csv}")
        for option, path in outputs:
            write = export_csv if option == "--csv" else export_parquet
            print(f"{write(database, path)} runs written to {path}")
    except (FileNotFoundError, ValueError, RuntimeError) as error:
        print(f"icerisk export: {error}", file=sys.stderr)
        return 2
    return 0


def register(subparsers) -> None:
    """Add the ``export`` sub-command."""
    parser = subparsers.add_parser(
        "export", help="export a campaign's results",
        description="Write DIR/results.sqlite as a CSV file and/or a Parquet file (Parquet "
                    "needs pyarrow: pip install 'icerisk[parquet]'), one row per run ordered by "
                    "run index. An output may not be a folder, an input or a database.")
    parser.add_argument("folder", metavar="DIR", help="campaign folder")
    parser.add_argument("--csv", metavar="FILE", help="CSV file to write")
    parser.add_argument("--parquet", metavar="FILE",
                        help="Parquet file to write (needs pyarrow: the 'parquet' extra)")
    parser.set_defaults(handler=run)
