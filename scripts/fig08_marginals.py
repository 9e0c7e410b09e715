"""Paper Fig. 8: densities and distribution functions of the six marginal fits.

Usage: python scripts/fig08_marginals.py OUT [--runs N] [--seed S] [--workers W]
Flies (or resumes) the campaign in OUT/campaign and writes OUT/fig8_marginals.png.
"""

from paper_common import analysis_result, parser

from icerisk.stats import plots

if __name__ == "__main__":
    args = parser(__doc__.splitlines()[0]).parse_args()
    result = analysis_result(args)
    print(plots.fig8_marginals(result, args.out / "fig8_marginals.png"))
