"""Paper Fig. 9: joint histogram of the two extremes.

Usage: python scripts/fig09_joint_histogram.py OUT [--runs N] [--seed S] [--workers W]
Flies (or resumes) the campaign in OUT/campaign and writes OUT/fig9_joint_histogram.png.
"""

from paper_common import analysis_result, parser

from icerisk.stats import plots

if __name__ == "__main__":
    args = parser(__doc__.splitlines()[0]).parse_args()
    result = analysis_result(args)
    print(plots.fig9_joint_histogram(result, args.out / "fig9_joint_histogram.png"))
