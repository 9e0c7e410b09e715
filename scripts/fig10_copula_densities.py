"""Paper Fig. 10: densities of the fitted copulas.

Usage: python scripts/fig10_copula_densities.py OUT [--runs N] [--seed S] [--workers W]
Flies (or resumes) the campaign in OUT/campaign and writes OUT/fig10_copula_densities.png.
"""

from paper_common import analysis_result, parser

from icerisk.stats import plots

if __name__ == "__main__":
    args = parser(__doc__.splitlines()[0]).parse_args()
    result = analysis_result(args)
    print(plots.fig10_copula_densities(result, args.out / "fig10_copula_densities.png"))
