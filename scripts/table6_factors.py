"""Paper Table 6: flight risk under each combination of unfavourable factors.

Usage: python scripts/table6_factors.py OUT [--runs N] [--seed S] [--workers W]
Writes OUT/factors/{table6_factors.csv, table6_factors.md, factors.png, factors.json}.
"""

from paper_common import parser

from icerisk.campaign import runner as campaign
from icerisk.study.factors import run_factors

if __name__ == "__main__":
    args = parser(__doc__.splitlines()[0]).parse_args()
    executor = campaign.make_executor(args.backend, args.workers)
    result = run_factors(args.scenario, args.set, args.runs, args.seed, args.out / "factors",
                         executor, args.backend, n_boot_gof=args.boot)
    for key, verdict in result["monotone"].items():
        print(f"risk grows with the number of factors ({key}): strictly {verdict['strict']}, "
              f"never decreases {verdict['holds']}")
    print(args.out / "factors" / "table6_factors.md")
