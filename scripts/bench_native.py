"""Aircraft-steps per second of the batched native model (B = 1, 100, 3000) against JSBSim.

Two measurements, both on one core at dt = 0.02 s, transport747 at the study point:

* ``airframe``: trimmed, surfaces held; native engines + 4 RK4 stages of aerodynamics and
  rigid body per frame against JSBSim's ``FDMSession.run`` (all its models and systems);
* ``flight`` (what a campaign costs): whole paper-case flights (icing ramp, faults, normal
  law, pilot in the loop, extremes) through the backends, JSBSim's ``JSBSimBackend`` flying
  its runs one by one and the native simulator flying B draws at once. Trim included.

The JSBSim parts run in child processes (one FGFDMExec per process). Prints a table and,
with ``--json``, writes it.

Usage::

    .venv/bin/python scripts/bench_native.py [--frames 250] [--flight-s 10] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

from icerisk import aircraft, paths
from icerisk.native.airframe import load_airframe
from icerisk.native.model import NativeAircraft

BATCH_SIZES = (1, 100, 3000)

JSBSIM_PROBE = """
import json, sys, time
from icerisk import aircraft
from icerisk.fdm.session import FDMSession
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


FLIGHT_PROBE = """
import json, sys, time
from icerisk.campaign import sampling
from icerisk import scenario
from icerisk.fdm.fly import JSBSimBackend
duration, runs = float(sys.argv[1]), int(sys.argv[2])
resolved = sampling.resolved_runs(scenario.load("paper-case", [f"scenario.duration_s={duration}"]),
                                  1, runs)
backend = JSBSimBackend()
start = time.perf_counter()
backend.fly(resolved)
frames = runs * (round(duration / 0.02) + 1)
print(json.dumps({"steps_per_s": frames / (time.perf_counter() - start)}))
"""


def flight_steps_per_second(batch: int, duration_s: float) -> float:
    """Aircraft-steps per second of whole native paper-case flights, ``batch`` at once."""
    from icerisk import scenario
    from icerisk.campaign import sampling
    from icerisk.native.simulation import NativeSimulator

    runs = sampling.resolved_runs(
        scenario.load("paper-case", [f"scenario.duration_s={duration_s}"]), 1, batch
    )
    simulator = NativeSimulator()
    start = time.perf_counter()
    simulator.fly(runs)
    return batch * (round(duration_s / 0.02) + 1) / (time.perf_counter() - start)


def jsbsim_flight_steps_per_second(duration_s: float, runs: int) -> float:
    """Aircraft-steps per second of the JSBSim backend flying ``runs`` flights (child process)."""
    completed = subprocess.run(
        [sys.executable, "-c", FLIGHT_PROBE, str(duration_s), str(runs)],
        capture_output=True, text=True, check=True, env={**os.environ, "JSBSIM_DEBUG": "0"},
    )  # fmt: skip
    return json.loads(completed.stdout.strip().splitlines()[-1])["steps_per_s"]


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
    parser.add_argument(
        "--flight-s",
        type=float,
        default=10.0,
        help="duration of the benchmark flights (s, 1..420, default 10)",
    )
    parser.add_argument("--json", help="write the results to this JSON file")
    args = parser.parse_args(argv)
    if args.frames < 10:
        parser.error(f"--frames = {args.frames}: allowed range is >= 10")
    if not 1.0 <= args.flight_s <= 420.0:
        parser.error(f"--flight-s = {args.flight_s}: allowed range is 1..420 s")
    jsbsim_rate = jsbsim_steps_per_second(max(args.frames * 10, 1000))
    results = {"airframe": {"jsbsim_steps_per_s": jsbsim_rate, "native": {}}}
    print(
        f"{'measurement':<12}{'backend':<10}{'batch':>8}{'aircraft-steps/s':>20}{'vs JSBSim':>12}"
    )
    print(f"{'airframe':<12}{'jsbsim':<10}{1:>8}{jsbsim_rate:>20.0f}{1.0:>12.2f}")
    for batch in BATCH_SIZES:
        frames = args.frames if batch > 1 else args.frames * 4
        rate = native_steps_per_second(batch, frames)
        results["airframe"]["native"][str(batch)] = {
            "steps_per_s": rate,
            "ratio": rate / jsbsim_rate,
        }
        print(f"{'airframe':<12}{'native':<10}{batch:>8}{rate:>20.0f}{rate / jsbsim_rate:>12.2f}")
    flight_rate = jsbsim_flight_steps_per_second(args.flight_s, 20)
    results["flight"] = {
        "duration_s": args.flight_s,
        "jsbsim_steps_per_s": flight_rate,
        "native": {},
    }
    print(f"{'flight':<12}{'jsbsim':<10}{1:>8}{flight_rate:>20.0f}{1.0:>12.2f}")
    for batch in BATCH_SIZES:
        rate = flight_steps_per_second(batch, args.flight_s)
        results["flight"]["native"][str(batch)] = {"steps_per_s": rate, "ratio": rate / flight_rate}
        print(f"{'flight':<12}{'native':<10}{batch:>8}{rate:>20.0f}{rate / flight_rate:>12.2f}")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as handle:
            json.dump(results, handle, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
