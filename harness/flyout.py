"""One flight written to a folder: ``timeseries.csv``, ``summary.json`` and ``flight.png``.

Shared by ``icerisk fly`` and the study (its nominal, Fig. 6-like flight).
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

from harness.backend import make_backend
from harness.scenario import ResolvedScenario


def flight_title(resolved: ResolvedScenario, status: str) -> str:
    """Figure title naming the draw's icing, faults and pilot."""
    fi = resolved.fault("elevator_left")
    fa = resolved.fault("aoa")
    return (f"{resolved.name}: eta_final {resolved.icing.eta_final:g}, AOA {fa.mode} "
            f"{fa.value_deg:g} deg, left elevator {fi.mode} {fi.value_deg:g} deg, "
            f"tau {resolved.pilot.tau_s:g} s, T_N {resolved.pilot.tn_s:g} s, "
            f"Kp {resolved.pilot.kp_norm_per_deg:g}/deg; status {status}")


def fly_to_folder(resolved: ResolvedScenario, folder: Path, backend: str = "jsbsim") -> dict:
    """Fly one resolved scenario and write its folder; return the run record as a dict.

    Parameters
    ----------
    resolved : harness.scenario.ResolvedScenario
        The draw to fly.
    folder : pathlib.Path
        Output folder (new, empty, or an earlier flight folder: see
        :func:`harness.commands.fly.prepare_folder`).
    backend : str
        ``jsbsim`` or ``native``.
    """
    from harness.commands.fly import _json_safe, plot_flight, prepare_folder, write_timeseries

    folder = Path(folder)
    prepare_folder(folder)
    result = make_backend(backend).fly([resolved], timeseries=True)[0]
    row = result.record.to_row()
    summary = {"record": row, "trim": result.trim, "scenario": dataclasses.asdict(resolved)}
    (folder / "summary.json").write_text(json.dumps(_json_safe(summary), indent=2) + "\n")
    if result.timeseries is not None:
        write_timeseries(folder / "timeseries.csv", result.timeseries)
        plot_flight(folder / "flight.png", result.timeseries, row,
                    flight_title(resolved, row["status"]))
    return row
