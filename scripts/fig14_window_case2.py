"""Paper Fig. 14: safety window with the left elevator jammed: right elevator x throttle.

Usage: python scripts/fig14_window_case2.py OUT [--grid N] [--workers W] [--backend jsbsim|native]
Writes OUT/window-case2/{window.csv, window.png, spectrum-*.png}.
"""

from paper_common import parser

from icerisk.campaign import runner as campaign
from icerisk.window.run import WINDOW_BACKENDS, load_spec, run_window

if __name__ == "__main__":
    p = parser(__doc__.splitlines()[0])
    p.add_argument("--grid", type=int, help="N x N cells per panel (default: the spec's)")
    args = p.parse_args()
    executor = campaign.make_executor(WINDOW_BACKENDS[args.backend], args.workers)
    spec = load_spec("window-case2")
    outcome = run_window(spec, args.out / "window-case2", executor, args.backend, grid=args.grid)
    print(f"{len(outcome.cells)} cells in {outcome.wall_time_s:.1f} s")
    for path in outcome.files:
        print(path)
