"""Shared command line and cached stages of the paper-reproduction scripts.

Each ``scripts/fig*.py`` / ``scripts/table*.py`` is a thin driver that calls the public API; the
Monte-Carlo campaign and its statistics, which several of them need, are computed once in
``OUT/campaign`` and ``OUT/analysis`` and reused (resumed) by the next script given the same
``OUT`` folder and options.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

os.environ.setdefault("JSBSIM_DEBUG", "0")
os.environ.setdefault("MPLBACKEND", "Agg")

from icerisk import results, scenario  # noqa: E402
from icerisk.campaign import runner as campaign  # noqa: E402
from icerisk.campaign import store  # noqa: E402
from icerisk.stats import analysis  # noqa: E402


def parser(description: str) -> argparse.ArgumentParser:
    """Return the shared command line: OUT, --runs, --seed, --workers, --backend, --set."""
    p = argparse.ArgumentParser(description=description)
    p.add_argument("out", type=Path, metavar="OUT", help="output folder (shared by the scripts)")
    p.add_argument("--scenario", default="paper-case", help="scenario (default paper-case)")
    p.add_argument("--runs", type=int, default=300,
                   help="Monte-Carlo runs (default 300; the paper flies 3000)")
    p.add_argument("--seed", type=int, default=0, help="root seed (default 0)")
    p.add_argument("--workers", type=int, help="process-pool size (default: CPU count)")
    p.add_argument("--backend", default="jsbsim", choices=("jsbsim", "native"))
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="scenario override (repeatable)")
    p.add_argument("--boot", type=int, default=199, help="goodness-of-fit bootstrap size")
    return p


def campaign_folder(args: argparse.Namespace, backend: str | None = None) -> Path:
    """Fly (or resume) the campaign of ``args`` and return its folder."""
    backend = backend or args.backend
    folder = args.out / ("campaign" if backend == args.backend else f"campaign-{backend}")
    scen = scenario.load(args.scenario, args.set)
    executor = campaign.make_executor(backend, args.workers)
    campaign.run_campaign(scen, args.runs, args.seed, folder, executor, backend)
    return folder


def analysis_result(args: argparse.Namespace, compare_backend: str | None = None):
    """Return the statistics of the campaign (with a second backend's sample to compare).

    As ``icerisk analyze`` and the study: the ``ok`` runs are fitted, and the ground impacts
    and non-finite runs count as risk events (``icerisk.results.analyze_sample``).
    """
    data, excluded = results.read_campaign(campaign_folder(args))
    compare = None
    if compare_backend is not None:
        other = store.read_ok_extremes(campaign_folder(args, compare_backend))
        compare = {k: other[k] for k in ("v_min_mps", "alpha_max_deg")}
    return results.analyze_sample(data, excluded, data.get("v_c_mps"), data.get("alpha_c_deg"),
                                  n_boot_gof=args.boot, seed=args.seed, compare=compare,
                                  source=str(args.out / "campaign"))


def write_table(args: argparse.Namespace, name: str) -> list[Path]:
    """Write one analysis table (a name of ``icerisk.stats.analysis.tables``) as CSV and MD."""
    result = analysis_result(args)
    header, rows = analysis.tables(result.summary)[name]
    args.out.mkdir(parents=True, exist_ok=True)
    paths = analysis.write_table(args.out / name, header, rows)
    for path in paths:
        print(path)
    return paths
