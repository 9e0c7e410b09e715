"""Aircraft-steps per second of the batched native model (B = 1, 100, 3000) against JSBSim.

Both fly the transport747 from a trim at the study point (3000 m, 120 m/s, study loading and
flaps) with the surfaces held, at dt = 0.02 s, on one core. The native model is timed on its
airframe dynamics (engines, 4 RK4 stages of aerodynamics and rigid body per frame); JSBSim on
``FDMSession.run`` (all its models, its control system included). The JSBSim part runs in a
child process (one FGFDMExec per process). Prints a table and, with ``--json``, writes it.

Usage::

    .venv/bin/python scripts/bench_native.py [--frames 250] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

from harness import aircraft, paths
from harness.native.airframe import load_airframe
from harness.native.model import NativeAircraft

BATCH_SIZES = (1, 100, 3000)

JSBSIM_PROBE = """
import json, sys, time
from harness import aircraft
from harness.fdm import FDMSession
frames = int(sys.argv[1])
session = FDMSession()
session.set_initial_conditions(altitude_m=3000.0, speed_mps=120.0)
session.reset(aircraft.configuration_properties())
session.trim()
start = time.perf_counter()
session.run(frames)
print(json.dumps({"steps_per_s": frames / (time.perf_counter() - start)}))
"""


def native_steps_per_second(batch: int, frames: int) -> float:
    """Aircraft-steps per second of the native model flying ``batch`` aircraft at once."""
    config = aircraft.configuration_properties()
    airframe = load_airframe(
        paths.jsbsim_root() / "aircraft" / paths.AIRCRAFT_NAME / f"{paths.AIRCRAFT_NAME}.xml"
    ).loaded(config)
    model = NativeAircraft(airframe)
    controls = {
        name: np.zeros(batch)
        for name in airframe.aero.inputs
        if name.startswith(("fcs/", "gear/", "icing/"))
    }
    controls["fcs/flap-pos-deg"][:] = config[aircraft.FLAP_COMMAND]
    controls["gear/gear-pos-norm"][:] = config[aircraft.GEAR_COMMAND]
    altitude_ft = np.full(batch, aircraft.STUDY_ALTITUDE_M / 0.3048)
    frame, trim = model.trim(altitude_ft, aircraft.STUDY_AIRSPEED_MPS / 0.3048, controls)
    controls["fcs/stabilizer-pos-rad"] = trim["trim_rad"]
    throttle = np.repeat(trim["throttle"][None, :], len(airframe.engines), axis=0)
    start = time.perf_counter()
    for _ in range(frames):
        frame, _ = model.step(frame, controls, throttle)
    return batch * frames / (time.perf_counter() - start)


def jsbsim_steps_per_second(frames: int) -> float:
    """Steps per second of one JSBSim executive (child process)."""
    completed = subprocess.run(
        [sys.executable, "-c", JSBSIM_PROBE, str(frames)],
        capture_output=True, text=True, check=True, env={**os.environ, "JSBSIM_DEBUG": "0"},
    )  # fmt: skip
    return json.loads(completed.stdout.strip().splitlines()[-1])["steps_per_s"]


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print aircraft-steps/s and the native/JSBSim ratios."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=250, help="frames per measurement (>= 10)")
    parser.add_argument("--json", help="write the results to this JSON file")
    args = parser.parse_args(argv)
    if args.frames < 10:
        parser.error(f"--frames = {args.frames}: allowed range is >= 10")
    jsbsim_rate = jsbsim_steps_per_second(max(args.frames * 10, 1000))
    results = {"jsbsim_steps_per_s": jsbsim_rate, "native": {}}
    print(f"{'backend':<18}{'batch':>8}{'aircraft-steps/s':>20}{'vs JSBSim':>12}")
    print(f"{'jsbsim':<18}{1:>8}{jsbsim_rate:>20.0f}{1.0:>12.2f}")
    for batch in BATCH_SIZES:
        frames = args.frames if batch > 1 else args.frames * 4
        rate = native_steps_per_second(batch, frames)
        results["native"][str(batch)] = {"steps_per_s": rate, "ratio": rate / jsbsim_rate}
        print(f"{'native':<18}{batch:>8}{rate:>20.0f}{rate / jsbsim_rate:>12.2f}")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as handle:
            json.dump(results, handle, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
