"""Paper Fig. 7: credibility of the simulated extremes (QQ plots of two samples).

The paper compares 300 simulated runs with 300 piloted tests; here the JSBSim campaign is
compared with the native model flying the same draws (``--against native``), the two-sample
K-S and Anderson-Darling tests are in OUT/fig7_twosample.json.

Usage: python scripts/fig07_credibility.py OUT [--runs N] [--against native|jsbsim]
"""

import json

from paper_common import analysis_result, parser

from icerisk.stats import plots

if __name__ == "__main__":
    p = parser(__doc__.splitlines()[0])
    p.add_argument("--against", default="native", choices=("native", "jsbsim"),
                   help="backend of the second sample (default native)")
    args = p.parse_args()
    result = analysis_result(args, compare_backend=args.against)
    print(plots.fig7_credibility(result, args.out / "fig7_credibility.png"))
    (args.out / "fig7_twosample.json").write_text(
        json.dumps(result.summary["twosample"], indent=2, default=float) + "\n")
    print(args.out / "fig7_twosample.json")
