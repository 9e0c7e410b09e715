"""Paper Fig. 12: safety spectra of one flight condition (V_c 150 m/s, theta_c 10, phi_c 45 deg).

The baseline PID autopilot tracks the commands from the trimmed start at 3000 m / 120 m/s for
the forecast interval of window case 1. Usage: python scripts/fig12_spectrum.py OUT
[--theta-deg 10] [--phi-deg 45] [--speed-mps 150] [--eta 0]; writes OUT/fig12_spectrum.png.
"""

from paper_common import parser

from icerisk.flight.backend import make_backend
from icerisk.window.plots import plot_spectrum
from icerisk.window.run import Cell, assess_cell, load_spec

if __name__ == "__main__":
    p = parser(__doc__.splitlines()[0])
    p.add_argument("--theta-deg", type=float, default=10.0)
    p.add_argument("--phi-deg", type=float, default=45.0)
    p.add_argument("--speed-mps", type=float, default=150.0)
    p.add_argument("--eta", type=float, default=0.0)
    args = p.parse_args()
    spec = load_spec("window-case1")
    resolved = spec.base.resolve({"autopilot.theta_cmd_deg": args.theta_deg,
                                  "autopilot.phi_cmd_deg": args.phi_deg,
                                  "autopilot.airspeed_cmd_mps": args.speed_mps,
                                  "icing.eta_final": args.eta,
                                  "scenario.duration_s": spec.forecast_s})
    flight = make_backend(args.backend).fly([resolved], timeseries=True)[0]
    palette = spec.palette
    cell = Cell(0, 0, 0, 0, args.theta_deg, args.phi_deg, resolved)
    result, spectrum = assess_cell(cell, flight.record.status, flight.timeseries, palette)
    args.out.mkdir(parents=True, exist_ok=True)
    title = (f"V_c {args.speed_mps:g} m/s, theta_c {args.theta_deg:g} deg, phi_c "
             f"{args.phi_deg:g} deg, eta {args.eta:g}: R = {result.risk:.3f}")
    print(plot_spectrum(flight.timeseries["time_s"], spectrum, palette, title,
                        args.out / "fig12_spectrum.png"))
