"""Paper Fig. 6: the nominal flight under icing, AOA-sensor bias and left-elevator jam.

Usage: python scripts/fig06_nominal_flight.py OUT [--set KEY=VALUE ...]
Writes OUT/fig6/{timeseries.csv, summary.json, flight.png}.
"""

from paper_common import parser

from icerisk import scenario
from icerisk.study.flyout import fly_to_folder

if __name__ == "__main__":
    args = parser(__doc__.splitlines()[0]).parse_args()
    row = fly_to_folder(scenario.load(args.scenario, args.set).resolve(), args.out / "fig6",
                        args.backend)
    print(f"{row['status']}: V_min {row['v_min_mps']:.2f} m/s (V_c {row['v_c_mps']:.2f}), "
          f"alpha_max {row['alpha_max_deg']:.2f} deg (alpha_c {row['alpha_c_deg']:.2f}); "
          f"{args.out / 'fig6' / 'flight.png'}")
