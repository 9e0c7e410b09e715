"""Aircraft-steps per second of JSBSim, the compiled native model and its numpy oracle.

Measurements at dt = 0.02 s, transport747 at the study point, each flight measurement in a
fresh child process (one core each, one after the other):

* ``airframe``: trimmed, surfaces held; the numpy model's engines + 4 RK4 stages of
  aerodynamics and rigid body per frame (B = 1, 100, 3000 at once) against JSBSim's
  ``FDMSession.run`` (all its models and systems); the compiled kernels have no airframe-only
  entry point and are measured in the flights only;
* ``flight`` (what a campaign costs): whole paper-case flights (icing ramp, faults, normal
  law, pilot in the loop, extremes) through the backends: JSBSim's ``JSBSimBackend`` flying
  its runs one by one, the numpy simulator (the test oracle) flying B draws at once, the
  compiled simulator (``--backend native``) flying its runs draw by draw. Trim included;
  set-up (XML, kernels) excluded and printed apart. Printed: aircraft-steps per second of
  flight time, ratio to JSBSim, CPU time per aircraft-step and per flight, set-up CPU time and
  the peak memory (max RSS) of the child process;
* ``compile``: the compiled kernels' set-up in a child process with an empty kernel cache
  (numba compiles them) and again with the cache it left (loaded): wall and CPU seconds of
  building the simulator (XML, code generation, compile or load) and the max RSS.

Prints a table and, with ``--json``, writes it. Asserts nothing about time.

Usage::

    .venv/bin/python scripts/bench_native.py [--frames 250] [--flight-s 10]
        [--batch-sizes 1,100,3000] [--compiled-runs 20] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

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
import json, resource, sys, time
from icerisk import scenario
from icerisk.campaign import sampling
backend, duration, runs = sys.argv[1], float(sys.argv[2]), int(sys.argv[3])
resolved = sampling.resolved_runs(scenario.load("paper-case", [f"scenario.duration_s={duration}"]),
                                  1, runs)
wall, cpu = time.perf_counter(), time.process_time()
if backend == "jsbsim":
    from icerisk.fdm.fly import JSBSimBackend
    simulator = JSBSimBackend()
elif backend == "numpy-oracle":
    from icerisk.native.simulation import NativeSimulator
    simulator = NativeSimulator()
else:
    from icerisk.native.compiled import CompiledSimulator
    simulator = CompiledSimulator()
setup_wall, setup_cpu = time.perf_counter() - wall, time.process_time() - cpu
wall, cpu = time.perf_counter(), time.process_time()
simulator.fly(resolved)
wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
frames = runs * (round(duration / 0.02) + 1)
print(json.dumps({"steps_per_s": frames / wall, "cpu_per_step_s": cpu / frames,
                  "cpu_per_flight_s": cpu / runs, "setup_wall_s": setup_wall,
                  "setup_cpu_s": setup_cpu, "compile_s": getattr(simulator, "compile_s", None),
                  "max_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
"""


def flight_probe(backend: str, duration_s: float, runs: int, kernel_cache=None) -> dict:
    """Figures of ``runs`` paper-case flights of ``backend`` in a child process (see the module
    docstring); ``kernel_cache``: a folder for the child's kernel module
    (``ICERISK_KERNEL_CACHE``) and all its numba machine code (``NUMBA_CACHE_DIR``, so that
    the scalar functions the kernels use are compiled too when it is empty)."""
    env = {**os.environ, "JSBSIM_DEBUG": "0"}
    if kernel_cache is not None:
        env["ICERISK_KERNEL_CACHE"] = str(kernel_cache)
        env["NUMBA_CACHE_DIR"] = str(Path(kernel_cache) / "numba")
    completed = subprocess.run(
        [sys.executable, "-c", FLIGHT_PROBE, backend, str(duration_s), str(runs)],
        capture_output=True, text=True, check=True, env=env,
    )  # fmt: skip
    return json.loads(completed.stdout.strip().splitlines()[-1])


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
    parser.add_argument("--batch-sizes", default=",".join(map(str, BATCH_SIZES)),
                        help="numpy-model batch sizes, comma-separated (default 1,100,3000)")
    parser.add_argument("--compiled-runs", type=int, default=20,
                        help="flights of the compiled kernels (default 20)")
    parser.add_argument("--json", help="write the results to this JSON file")
    args = parser.parse_args(argv)
    batches = [int(b) for b in args.batch_sizes.split(",") if b]
    if args.frames < 10:
        parser.error(f"--frames = {args.frames}: allowed range is >= 10")
    if not 1.0 <= args.flight_s <= 420.0:
        parser.error(f"--flight-s = {args.flight_s}: allowed range is 1..420 s")
    jsbsim_rate = jsbsim_steps_per_second(max(args.frames * 10, 1000))
    results = {"airframe": {"jsbsim_steps_per_s": jsbsim_rate, "numpy": {}}}
    print(
        f"{'measurement':<12}{'backend':<10}{'batch':>8}{'aircraft-steps/s':>20}{'vs JSBSim':>12}"
    )
    print(f"{'airframe':<12}{'jsbsim':<10}{1:>8}{jsbsim_rate:>20.0f}{1.0:>12.2f}")
    for batch in batches:
        frames = args.frames if batch > 1 else args.frames * 4
        rate = native_steps_per_second(batch, frames)
        results["airframe"]["numpy"][str(batch)] = {
            "steps_per_s": rate,
            "ratio": rate / jsbsim_rate,
        }
        print(f"{'airframe':<12}{'numpy':<10}{batch:>8}{rate:>20.0f}{rate / jsbsim_rate:>12.2f}")
    print()
    print(f"{'measurement':<12}{'backend':<18}{'batch':>6}{'aircraft-steps/s':>18}"
          f"{'vs JSBSim':>10}{'CPU us/step':>12}{'CPU ms/flight':>14}{'setup CPU s':>12}"
          f"{'max RSS MB':>11}")
    cases = [("jsbsim", "jsbsim", 20)] + [("numpy-oracle", f"numpy B={b}", b) for b in batches]
    cases.append(("native", "native (compiled)", args.compiled_runs))
    results["flight"] = {"duration_s": args.flight_s}
    reference = None
    for backend, label, runs in cases:
        figures = flight_probe(backend, args.flight_s, runs)
        reference = reference or figures["steps_per_s"]
        figures["ratio"] = figures["steps_per_s"] / reference
        results["flight"][label] = figures
        batch = runs if backend == "numpy-oracle" else 1
        print(f"{'flight':<12}{label:<18}{batch:>6}{figures['steps_per_s']:>18.0f}"
              f"{figures['ratio']:>10.2f}{figures['cpu_per_step_s'] * 1e6:>12.2f}"
              f"{figures['cpu_per_flight_s'] * 1e3:>14.1f}{figures['setup_cpu_s']:>12.2f}"
              f"{figures['max_rss_mb']:>11.0f}")
    with tempfile.TemporaryDirectory() as tmp:
        results["compile"] = {}
        for label in ("empty kernel cache", "warm kernel cache"):
            figures = flight_probe("native", 1.0, 1, Path(tmp))
            results["compile"][label] = figures
            print(f"{'compile':<12}{label:<30} simulator set-up {figures['setup_wall_s']:.2f} s "
                  f"wall, {figures['setup_cpu_s']:.2f} s CPU (of which kernels compiled or "
                  f"loaded: {figures['compile_s']:.2f} s wall); max RSS "
                  f"{figures['max_rss_mb']:.0f} MB")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as handle:
            json.dump(results, handle, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
