"""How far each modelling choice moves the paper case's risk: one campaign per choice, same seed.

    python scripts/modelling_choices.py OUT [--runs N] [--seed S] [--workers W]

writes ``OUT/choices.json`` and ``OUT/choices.md`` (the table of docs/aircraft.md, "Modelling
choices") and one campaign folder per choice (resumable: rerun the same command).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from icerisk.campaign.runner import make_executor
from icerisk.study.choices import run_choices


def main() -> None:
    """Parse the options, fly every choice, print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=Path, help="output folder")
    parser.add_argument("--scenario", default="paper-case", help="the paper case (default)")
    parser.add_argument("--runs", type=int, default=100, help="runs per choice (>= 30)")
    parser.add_argument("--seed", type=int, default=0, help="root seed (default 0)")
    parser.add_argument("--workers", type=int, default=None, help="worker processes")
    parser.add_argument("--backend", default="jsbsim", help="flight model (default jsbsim)")
    args = parser.parse_args()
    executor = make_executor(args.backend, args.workers)
    result = run_choices(args.scenario, args.runs, args.seed, args.out, executor, args.backend)
    print((args.out / "choices.md").read_text(), end="")
    print(f"{len(result['choices'])} choices written to {args.out}")


if __name__ == "__main__":
    main()
