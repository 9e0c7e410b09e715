"""``icerisk polar``: CL, CD, Cm and the lateral static derivatives against alpha, straight from
the aircraft XML through JSBSim, with the stall AOA and CLmax of each eta marked."""

from __future__ import annotations

import argparse
import sys

import numpy as np

from icerisk.cli import options


def _floats(text: str, what: str) -> list[float]:
    try:
        return [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"{what}: {text!r} is not a comma-separated list of "
                                         "numbers") from None


def register(subparsers) -> None:
    """Add the ``polar`` sub-command."""
    parser = subparsers.add_parser(
        "polar", help="aerodynamic polars from the XML (CL, CD, Cm, lateral derivatives)",
        description="Evaluate the aircraft's aerodynamics through JSBSim on an alpha grid for "
                    "one flap setting and Mach number and several icing severities; write "
                    "polar.csv, stall.csv (alpha_c and CLmax per eta, the polar's own and the "
                    "envelope's) and polar.png. Look here first after editing the aircraft XML.")
    parser.add_argument("--flaps-deg", type=float, default=1.0,
                        help="flap setting (deg), one of the aircraft's settings (default 1)")
    parser.add_argument("--mach", type=float, default=0.365, help="Mach number, 0.1-0.9 "
                        "(default 0.365, the study point)")
    parser.add_argument("--altitude-m", type=float, default=3000.0,
                        help="altitude (m, 0-12000; sets the dynamic pressure; default 3000)")
    parser.add_argument("--eta", type=lambda t: _floats(t, "--eta"), default=[0.0, 0.1, 0.2, 0.3],
                        help="icing severities, comma-separated, each 0-0.4 "
                             "(default 0,0.1,0.2,0.3)")
    parser.add_argument("--shape", choices=("all", "tail", "wing"), default="all",
                        help="ice shape (Twin Otter K set; default all)")
    parser.add_argument("--alpha-deg", type=lambda t: _floats(t, "--alpha-deg"),
                        default=[-4.0, 24.0, 0.25], metavar="FROM,TO,STEP",
                        help="alpha grid (deg, -10 to 40; default -4,24,0.25)")
    options.add_out(parser)
    parser.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Handle ``icerisk polar``."""
    from icerisk.fdm.polar import write_polar

    if len(args.alpha_deg) != 3 or args.alpha_deg[2] <= 0 or args.alpha_deg[1] <= args.alpha_deg[0]:
        print(f"icerisk polar: --alpha-deg FROM,TO,STEP with TO > FROM and STEP > 0, got "
              f"{args.alpha_deg}", file=sys.stderr)
        return 2
    start, stop, step = args.alpha_deg
    alphas = np.arange(start, stop + 0.5 * step, step)
    try:
        result = write_polar(args.out, args.flaps_deg, args.mach, args.eta, alphas,
                             altitude_m=args.altitude_m, shape=args.shape)
    except ValueError as error:
        print(f"icerisk polar: {error}", file=sys.stderr)
        return 2
    stall = result.stall
    for i, eta in enumerate(stall["eta"]):
        print(f"eta {eta:.3f}: alpha_c {stall['alpha_c_deg'][i]:.2f} deg, CLmax "
              f"{stall['cl_max'][i]:.3f} (envelope {stall['envelope_alpha_c_deg'][i]:.2f} deg, "
              f"{stall['envelope_cl_max'][i]:.3f})")
    print(f"written to {args.out}")
    return 0
