"""``icerisk hud``: replay a flight on the icing indication and warning display."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from icerisk.study.hud import HudError, write_hud


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``hud`` sub-command."""
    parser = subparsers.add_parser(
        "hud",
        help="replay a flight as an icing warning display (PNG frame + HTML with time slider)",
        description="Replay a flight folder written by `icerisk fly` as a head-up-style icing "
        "indication and warning display (seed paper Fig. 15).",
    )
    parser.add_argument("run", type=Path, metavar="RUN", help="folder written by `icerisk fly`")
    parser.add_argument("--out", type=Path, required=True, metavar="DIR", help="output folder")
    parser.add_argument("--time-s", type=float, metavar="T",
                        help="instant of the still PNG frame (s); default: time of alpha_max")
    parser.add_argument("--every-s", type=float, default=5.0, metavar="S",
                        help="spacing of the HTML page's frames (s, default 5)")
    parser.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Write the still frame and the replay page; return the exit status."""
    try:
        paths = write_hud(args.run, args.out, time_s=args.time_s, every_s=args.every_s)
    except HudError as error:
        print(f"icerisk hud: {error}", file=sys.stderr)
        return 2
    print(f"still frame {paths['png']}; replay page {paths['html']}")
    return 0
