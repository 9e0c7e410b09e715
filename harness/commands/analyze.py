"""``icerisk analyze``: statistics of a campaign's run extremes (paper Tables 1-5, Figs 7-10).

SOURCE is a campaign folder (its ``results.sqlite``, rows with status ``ok``) or a CSV file with
the columns ``v_min_mps`` and ``alpha_max_deg`` and optionally ``v_c_mps`` and ``alpha_c_deg``
(one critical value per run). This module is the only bridge between ``harness`` and ``stats``.
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

from harness import store
from stats import analysis, gof
from stats.describe import SampleError, validate_extremes

REQUIRED = store.EXTREME_COLUMNS
OPTIONAL = store.LIMIT_COLUMNS


def register(subparsers) -> None:
    """Add the ``analyze`` sub-command to the ``icerisk`` parser."""
    p = subparsers.add_parser(
        "analyze", help="fit marginals and copulas to run extremes and compute the flight risk",
        description="Statistics of run extremes: Tables 1-5, Figs 7-10 and the flight risk.")
    p.add_argument("source", type=Path, metavar="SOURCE",
                   help=f"campaign folder (with {store.DATABASE}) or CSV file of run extremes")
    p.add_argument("--out", type=Path, required=True, metavar="DIR",
                   help="folder for the tables (CSV, Markdown) and figures (PNG)")
    p.add_argument("--json", type=Path, metavar="FILE",
                   help="where to write the JSON of every number (default DIR/analysis.json)")
    p.add_argument("--v-c-mps", type=float, metavar="V",
                   help="critical speed V_c (m/s) for every run, instead of the v_c_mps column")
    p.add_argument("--alpha-c-deg", type=float, metavar="A",
                   help="stall angle of attack alpha_c (deg) for every run, instead of the "
                        "alpha_c_deg column")
    p.add_argument("--compare", type=Path, metavar="SOURCE2",
                   help="second sample (campaign folder or CSV) for the two-sample tests")
    p.add_argument("--n-boot-gof", type=int, default=gof.DEFAULT_N_BOOT, metavar="B",
                   help="parametric-bootstrap size of each K-S / A-D p-value "
                        f"(default {gof.DEFAULT_N_BOOT})")
    p.add_argument("--n-boot-risk", type=int, default=analysis.DEFAULT_N_BOOT_RISK,
                   metavar="B", help="resamples behind each risk interval "
                                     f"(default {analysis.DEFAULT_N_BOOT_RISK})")
    p.add_argument("--seed", type=int, default=0, help="root seed of every random stream")
    p.set_defaults(handler=run)


def _float(text, path: Path, column: str, row: int) -> float:
    try:
        return float(text)
    except (TypeError, ValueError):
        raise SampleError(f"{path}: column '{column}', row {row}: {text!r} is not a number") \
            from None


def read_csv(path: Path) -> dict[str, list[float]]:
    """Read the extreme columns of a CSV file; missing optional columns are left out."""
    with path.open(newline="") as fh:
        reader = csv.DictReader(fh)
        header = reader.fieldnames or []
        for name in REQUIRED:
            if name not in header:
                raise SampleError(f"{path}: column '{name}' is missing (columns: "
                                  f"{', '.join(header) or 'none'})")
        present = [c for c in REQUIRED + OPTIONAL if c in header]
        data: dict[str, list[float]] = {c: [] for c in present}
        for i, row in enumerate(reader, start=2):
            for c in present:
                data[c].append(_float(row[c], path, c, i))
    validate_extremes(data, str(path), rows=range(2, 2 + len(data[REQUIRED[0]])))
    return data


def load(source: Path) -> dict[str, list[float]]:
    """Columns of a campaign folder or CSV file."""
    if source.is_dir():
        data = store.read_ok_extremes(source)
        validate_extremes(data, str(source), row_name="ok run")
        return data
    if source.is_file():
        return read_csv(source)
    raise SampleError(f"{source}: no such file or folder")


def run(args: argparse.Namespace) -> int:
    """Handler of ``icerisk analyze``."""
    try:
        data = load(args.source)
        compare = load(args.compare) if args.compare is not None else None
        v_c = args.v_c_mps if args.v_c_mps is not None else data.get("v_c_mps")
        alpha_c = args.alpha_c_deg if args.alpha_c_deg is not None else data.get("alpha_c_deg")
        result = analysis.analyze(
            data["v_min_mps"], data["alpha_max_deg"], v_c, alpha_c,
            n_boot_gof=args.n_boot_gof, n_boot_risk=args.n_boot_risk, seed=args.seed,
            compare=compare, source=str(args.source))
        written = analysis.write_outputs(result, args.out, args.json)
    except (SampleError, ValueError) as error:
        print(f"icerisk analyze: {error}", file=sys.stderr)
        return 2
    s = result.summary
    print(f"{s['n']} runs analysed from {args.source}; wrote {len(written)} files to {args.out}")
    if s["risk"] is None:
        print("no risk computed: give v_c_mps and alpha_c_deg (columns or options)")
        return 0
    for key in ("v_min", "alpha_max", "joint", "empirical"):
        r = s["risk"][key]
        print(f"  risk {key:9s} p = {r['p']:.4g}  [{r['ci_low']:.4g}, {r['ci_high']:.4g}]  "
              f"MIL-STD-882 level {r['level']} ({r['level_name']}; {r['level_upper']} at ci high)")
    return 0
