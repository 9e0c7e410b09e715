"""Cross-model tests of whole flights: the native model against the JSBSim backend.

Each test runs on both evaluators of the native model: the compiled kernels (``--backend
native``) and the numpy model (their test oracle), so neither agrees with JSBSim only through
the other.

Both fly the same resolved scenario through the same XML (aircraft, engines, systems) and the
same pilot model. Differences come from

* the Earth: JSBSim flies a rotating WGS84 Earth, the native model a flat one with the WGS84
  normal gravity of the equator (JSBSim's initial latitude), which contains the centrifugal
  part of the rotation. Left out: the curvature term V^2 / r = 0.007 ft/s^2 at 120 m/s (0.02 %
  of the weight: 0.002 deg of trim alpha) and Coriolis (zero flying north on the equator);
* the integrator: JSBSim's 3rd-order Adams-Bashforth against classical RK4 at 20 ms (both
  within 0.005 deg of alpha of a 0.5 ms reference on this aircraft, see harness/fdm.py);
* the atmosphere constants (US 1976 here, JSBSim's own): < 2e-5 in density.

The flight comparison gives the native model JSBSim's apparent gravity at the trim point
(curvature included), so the remaining tolerances bound the integrator and round-off
differences accumulated over the flight.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from icerisk import scenario
from icerisk.native.compiled import CompiledSimulator
from icerisk.native.simulation import NativeSimulator

SIMULATORS = pytest.mark.parametrize("simulator", [CompiledSimulator, NativeSimulator],
                                     ids=["compiled", "numpy"])

OMEGA_EARTH_RAD_S = 7.292115e-5
EQUATORIAL_RADIUS_FT = 20925646.32546

OVERRIDES = [
    "scenario.duration_s=30", "icing.tmax_s=15", "icing.eta_final=0.3",
    "faults.aoa.onset_s=10", "faults.elevator_left.onset_s=10",
]  # fmt: skip

PROBE = """
import json, sys
from icerisk import scenario
from icerisk.campaign import sampling
from icerisk.fdm.fly import JSBSimBackend
overrides = json.loads(sys.argv[1])
runs = [scenario.load("paper-case", overrides).resolve()]
backend = JSBSimBackend()
result = backend.fly(runs, timeseries=True)[0]
gravity = backend.fdm.get("accelerations/gravity-ft_sec2")
series = {k: list(map(float, v)) for k, v in result.timeseries.items()}
pitch_trim = backend.fdm.get("fcs/pitch-trim-cmd-norm")
print(json.dumps({"series": series, "trim": result.trim, "gravity": gravity,
                  "pitch_trim": pitch_trim,
                  "extremes": {k: float(v) for k, v in result.record.extremes.items()}}))
"""


@pytest.fixture(scope="module")
def jsbsim_flight():
    completed = subprocess.run(
        [sys.executable, "-c", PROBE, json.dumps(OVERRIDES)], capture_output=True, text=True,
        check=True, timeout=600, env={**os.environ, "JSBSIM_DEBUG": "0"},
    )  # fmt: skip
    return json.loads(completed.stdout.strip().splitlines()[-1])


def apparent_gravity_fps2(jsbsim_gravity, altitude_m, airspeed_mps):
    """JSBSim's gravity minus the centrifugal and curvature terms at the equator, heading north."""
    radius = EQUATORIAL_RADIUS_FT + altitude_m / 0.3048
    speed = airspeed_mps / 0.3048
    return jsbsim_gravity - OMEGA_EARTH_RAD_S**2 * radius - speed**2 / radius


@pytest.mark.slow
@SIMULATORS
def test_trims_agree(jsbsim_flight, simulator):
    # the trim does not depend on the duration: fly two frames only
    run = scenario.load("paper-case", [*OVERRIDES, "scenario.duration_s=0.04"]).resolve()
    native = simulator().fly([run])[0].trim
    jsb = jsbsim_flight["trim"]
    # left: the curvature term (0.02 % of the weight, 0.002 deg of alpha), the atmosphere
    # constants (2e-5) and JSBSim's trim tolerance (1e-3 ft/s^2 in wdot, 3e-5 g)
    assert abs(native["alpha_deg"] - jsb["alpha_deg"]) < 0.003
    assert abs(native["throttle"] - jsb["throttle"]) < 3e-4
    assert abs(native["pitch_trim_norm"] - jsbsim_flight["pitch_trim"]) < 3e-4


@pytest.mark.slow
@SIMULATORS
def test_paper_case_flight_agrees_over_the_whole_flight(jsbsim_flight, simulator):
    """Icing ramp, AOA bias and left elevator jam at 10 s, pilot in the loop: 30 s."""
    run = scenario.load("paper-case", OVERRIDES).resolve()
    gravity = apparent_gravity_fps2(jsbsim_flight["gravity"], 3000.0, 120.0)
    native = simulator(gravity_fps2=gravity).fly([run], timeseries=True)[0]
    ours, theirs = native.timeseries, {k: np.array(v) for k, v in jsbsim_flight["series"].items()}
    assert native.record.status == "ok"
    n = min(ours["time_s"].size, theirs["time_s"].size)
    assert n == round(30 / 0.02) + 1
    # the jam at 10 s drives a transient of 3.5 deg of alpha, 2.2 deg/s of q and 3.7 m/s of
    # airspeed. What remains once the gravity is matched is the integrator (JSBSim's AB3
    # against RK4 at 20 ms) acting on that pilot-in-the-loop transient: measured 0.005 m/s,
    # 0.018 deg, 0.018 deg, 0.06 m and 0.06 deg/s; the tolerances are 2-3 times that (0.5-2 %
    # of each excursion), so a one-frame shift of the fault onset or of the pilot (which
    # doubles them) fails
    tolerances = {"airspeed_mps": 0.015, "alpha_deg": 0.04, "theta_deg": 0.04,
                  "altitude_m": 0.15, "q_deg_s": 0.12}  # fmt: skip
    report = {}
    for name, tolerance in tolerances.items():
        difference = np.max(np.abs(ours[name][:n] - theirs[name][:n]))
        report[name] = (float(difference), float(np.ptp(theirs[name][:n])))
        assert difference < tolerance, f"{name}: max |native - JSBSim| {difference:.3g} ({report})"
    print("max |native - JSBSim| and JSBSim excursion:", report)
    assert report["alpha_deg"][1] > 1.0  # the flight really has a transient
