"""``icerisk window``: a flight safety window (risk cloud map) over a grid of commands."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from icerisk.campaign.lock import FolderBusyError
from icerisk.campaign.manifest import CampaignFolderError
from icerisk.campaign.runner import make_executor
from icerisk.cli import options
from icerisk.flight.backend import resolve_factory
from icerisk.scenario import ScenarioError
from icerisk.window.palette import PaletteError


def _summary_lines(outcome, spec) -> list[str]:
    """One line per panel: cells with a result, mean R and the green area (fraction of cells)."""
    from icerisk.window.run import region_of

    lines = []
    for panel, (_, _, fields) in enumerate(spec.panel_values()):
        risks = [r.risk for c in outcome.cells if c.panel == panel
                 for r in [outcome.results.get(c.index)] if r is not None]
        regions = [region_of(x, spec.palette.gains) for x in risks]
        finite = [x for x in risks if x == x]
        mean = sum(finite) / len(finite) if finite else float("nan")
        green = regions.count("green") / len(regions) if regions else float("nan")
        lines.append(f"  {spec.panel_title(fields)}: {len(finite)} cells, mean R {mean:.3f}, "
                     f"green area {green:.2f}")
    return lines


def run(args: argparse.Namespace) -> int:
    """Handle ``icerisk window``."""
    from icerisk.window.run import WINDOW_BACKENDS, WindowSpecError, load_spec, run_window

    try:
        spec = load_spec(args.spec)
        backend_spec = WINDOW_BACKENDS.get(args.backend, args.backend)
        resolve_factory(backend_spec)
        executor = make_executor(backend_spec, args.workers, args.scheduler)
        outcome = run_window(spec, Path(args.out), executor, args.backend, grid=args.grid,
                             forecast_s=args.forecast_s)
    except (WindowSpecError, PaletteError, ScenarioError, CampaignFolderError, FolderBusyError,
            ValueError) as error:
        print(f"icerisk window: {error}", file=sys.stderr)
        return 2
    n_cells = len(outcome.cells)
    panels = _summary_lines(outcome, spec)
    lines = [f"{spec.name}: {n_cells} cells, {outcome.flown} flown now, {outcome.skipped} "
             f"already done, {outcome.wall_time_s:.1f} s wall"
             + (f" ({outcome.flown / outcome.wall_time_s:.2f} cells/s)" if outcome.flown else ""),
             *panels, *(f"wrote {path}" for path in outcome.files)]
    options.emit(args, lines, {
        "command": "window", "spec": spec.name, "out": str(args.out), "cells": n_cells,
        "flown": outcome.flown, "skipped": outcome.skipped, "wall_time_s": outcome.wall_time_s,
        "panels": [line.strip() for line in panels], "files": [str(p) for p in outcome.files]})
    return 0


def register(subparsers) -> None:
    """Add the ``window`` sub-command."""
    parser = subparsers.add_parser(
        "window", help="flight safety window: risk value R over a grid of commands",
        description="Fly every cell of a command grid from the same trimmed start, colour each "
                    "flight's safety spectrum, and draw the map of the risk value R. SPEC is a "
                    "shipped window (window-case1, window-case2) or a TOML file. Rerunning the "
                    "same command on the same DIR resumes it.")
    parser.add_argument("spec", metavar="SPEC", help="window name or TOML file")
    options.add_out(parser)
    from icerisk.window.run import FORECAST_RANGE_S, GRID_RANGE

    parser.add_argument("--grid", type=int, metavar="N",
                        help=f"N x N cells per panel, {GRID_RANGE[0]} to {GRID_RANGE[1]} "
                             "(default: the spec's)")
    parser.add_argument("--forecast-s", type=float, metavar="T",
                        help="forecast interval flown by each cell, "
                             f"{FORECAST_RANGE_S[0]:g} to {FORECAST_RANGE_S[1]:g} s (default: "
                             "the spec's)")
    options.add_execution(parser)
    options.add_json(parser)
    parser.set_defaults(handler=run)
