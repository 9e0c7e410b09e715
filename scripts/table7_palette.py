"""Paper Table 7: coloured intervals of the safety-related parameters, clean and iced.

Evaluates the break points of the default palette at the study point (3000 m, 120 m/s, the
study configuration), clean (eta 0) and iced (eta 0.3), so the table shows how the envelope
shrinks with ice. Usage: python scripts/table7_palette.py OUT [--eta 0.3]
Writes OUT/table7_palette.{csv,md}.
"""

import numpy as np
from paper_common import parser

from icerisk import aircraft
from icerisk.study.document import format_cell
from icerisk.window.palette import CLASS_MEANINGS, PARAMETERS, load_palette
from icerisk.window.spectrum import envelope_references

if __name__ == "__main__":
    p = parser(__doc__.splitlines()[0])
    p.add_argument("--eta", type=float, default=0.3, help="iced severity factor (default 0.3)")
    args = p.parse_args()
    study = aircraft.study_configuration()
    palette = load_palette("default")
    header = ["parameter", "unit", "eta", "side",
              *(f"{m} from" for m in CLASS_MEANINGS[1:]), "boundary"]
    rows = []
    for eta in (0.0, args.eta):
        history = {"mach": np.array([0.3652]), "eta": np.array([eta]),
                   "altitude_m": np.array([study.altitude_m])}
        refs = envelope_references(history, study.weight_lbf, study.flaps_deg)
        breaks = palette.break_points(refs, 1)
        for rule in palette.parameters:
            for side in ("low", "high"):
                points = getattr(breaks[rule.name], side)
                if points is None:
                    continue
                ordered = points[0][::-1] if side == "low" else points[0]
                rows.append([PARAMETERS[rule.name][1], PARAMETERS[rule.name][2], eta, side,
                             *(float(v) for v in ordered)])
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "table7_palette.csv").write_text(
        "\n".join([",".join(header)] + [",".join(str(v) for v in r) for r in rows]) + "\n")
    md = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    md += ["| " + " | ".join(format_cell(v) for v in r) + " |" for r in rows]
    (args.out / "table7_palette.md").write_text("\n".join(md) + "\n")
    print(args.out / "table7_palette.md")
