"""Speed benchmark: bare ``FGFDMExec.run()`` steps per second of transport747 vs the stock B747.

Each model is flown in its own subprocess (one FGFDMExec per process) at dt = 20 ms from a
longitudinal trim at 20,000 ft, Mach 0.5 (Heffley condition 5). Each subprocess times
``--repeats`` blocks of ``--steps`` frames, re-trimming before every block, and reports its
fastest block; the models alternate for ``--rounds`` rounds and the fastest rate of each is
kept (five rounds by default: on a shared machine a few seconds of contention can slow every
block of one round). Time is the process's CPU time (``time.process_time``), so other load on
a shared machine changes the figures less than wall-clock time would.

Usage::

    .venv/bin/python scripts/bench_fdm.py [--steps 5000] [--repeats 3] [--rounds 5]
    .venv/bin/python scripts/bench_fdm.py --accuracy

Prints both rates, the cost ratio (time per step of transport747 over the stock B747) and
exits with status 1 when the ratio exceeds the goal of 3.

``--accuracy`` instead measures the integrator choice documented in :mod:`icerisk.fdm.session`:
a 60 s free response of transport747 (trimmed at the study point, then alpha and theta 3 deg off
trim and body rates p, q, r = 0.05, 0.03, 0.02 rad/s) flown at 20 ms with each JSBSim
integrator set, against the same flight at 0.5 ms with AB4; it prints the largest error of
alpha, theta, phi, beta, airspeed and altitude (each integrator set in its own subprocess).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time

#: Goal: transport747 costs at most this many times the stock B747 per step.
MAX_COST_RATIO = 3.0
MODELS = ("transport747", "B747")
#: Integrator sets compared by ``--accuracy`` (JSBSim codes for rotational rate, translational
#: rate, rotational position, translational position: 1 Euler, 2 trapezoidal, 3-5 AB2-AB4).
INTEGRATOR_SETS = {"JSBSim default": "1,3,1,4", "Euler": "1,1,1,1", "trapezoidal": "2,2,2,2",
                   "AB2": "3,3,3,3", "AB3 (chosen)": "4,4,4,4", "AB4": "5,5,5,5"}
REFERENCE_SET, REFERENCE_DT_S = "5,5,5,5", 0.0005
RESPONSE = ("aero/alpha-deg", "attitude/theta-deg", "attitude/phi-deg", "aero/beta-deg",
            "velocities/vt-fps", "position/h-sl-ft")


def time_model(aircraft: str, steps: int, repeats: int) -> float:
    """Return the best steps per CPU second of ``repeats`` blocks of ``steps`` frames."""
    from icerisk.fdm.session import FDMSession, stock_jsbsim_root

    root = stock_jsbsim_root() if aircraft == "B747" else None
    session = FDMSession(root=root, aircraft=aircraft, dt_s=0.02)
    session.set_initial_conditions(altitude_ft=20_000.0, mach=0.5)
    run = session.exec.run
    best = 0.0
    for _ in range(repeats):
        session.reset()
        session.exec.do_trim(0)  # JSBSim longitudinal trim; raises TrimFailureError
        start = time.process_time()
        for _ in range(steps):
            run()
        best = max(best, steps / (time.process_time() - start))
    return best


def free_response(dt_s: float, integrators: str) -> list[list[float]]:
    """Fly the disturbed 60 s free response (this process); return samples every 0.5 s."""
    from icerisk import aircraft
    from icerisk.fdm.session import INTEGRATOR_PROPERTIES, FDMSession

    session = FDMSession(dt_s=dt_s)
    session.set_initial_conditions(aircraft.STUDY_ALTITUDE_M, aircraft.STUDY_AIRSPEED_MPS)
    session.reset(aircraft.configuration_properties())
    trim = session.trim()
    session.set_properties({"ic/alpha-deg": trim.alpha_deg + 3.0,
                            "ic/theta-deg": trim.theta_deg + 3.0, "ic/p-rad_sec": 0.05,
                            "ic/q-rad_sec": 0.03, "ic/r-rad_sec": 0.02})
    session.exec.run_ic()
    for name, code in zip(INTEGRATOR_PROPERTIES, integrators.split(","), strict=True):
        session.set(name, int(code))
    every = round(0.5 / dt_s)
    samples = []
    for frame in range(round(60.0 / dt_s)):
        session.step()
        if (frame + 1) % every == 0:
            samples.append([session.get(name) for name in RESPONSE])
    return samples


def accuracy_report() -> None:
    """Print the largest free-response errors of each integrator set at 20 ms."""
    def fly(dt_s: float, integrators: str) -> list[list[float]]:
        output = subprocess.run([sys.executable, __file__, "--response", str(dt_s), integrators],
                                check=True, capture_output=True, text=True).stdout
        return json.loads(output.strip().splitlines()[-1])

    reference = fly(REFERENCE_DT_S, REFERENCE_SET)
    print(f"largest error over 60 s against dt = {REFERENCE_DT_S} s (alpha, theta, phi, beta "
          "in deg; airspeed, altitude in ft/s, ft)")
    for label, integrators in INTEGRATOR_SETS.items():
        flown = fly(0.02, integrators)
        errors = [max(abs(a[i] - b[i]) for a, b in zip(flown, reference, strict=True))
                  for i in range(len(RESPONSE))]
        print(f"{label:<15}" + "".join(f"{error:10.5f}" for error in errors))


def measure_in_subprocess(aircraft: str, steps: int, repeats: int) -> float:
    """Run :func:`time_model` in a fresh interpreter and return its steps/s."""
    completed = subprocess.run(
        [sys.executable, __file__, "--worker", aircraft, "--steps", str(steps),
         "--repeats", str(repeats)], capture_output=True, text=True)
    if completed.returncode != 0:
        raise SystemExit(f"bench_fdm: the {aircraft} worker failed (status "
                         f"{completed.returncode}): {completed.stderr.strip()[-500:]}")
    return float(json.loads(completed.stdout.strip().splitlines()[-1])["steps_per_s"])


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark; return 0 if the cost ratio meets the goal, else 1."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=5000, help="frames per timed block")
    parser.add_argument("--repeats", type=int, default=3, help="timed blocks per subprocess")
    parser.add_argument("--rounds", type=int, default=5, help="alternating rounds of both models")
    parser.add_argument("--accuracy", action="store_true",
                        help="measure the integrator choice instead of the speed")
    parser.add_argument("--worker", choices=MODELS, help=argparse.SUPPRESS)
    parser.add_argument("--response", nargs=2, metavar=("DT_S", "SET"), help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.response:
        print(json.dumps(free_response(float(args.response[0]), args.response[1])))
        return 0
    if args.accuracy:
        accuracy_report()
        return 0
    for name in ("steps", "repeats", "rounds"):
        if getattr(args, name) < 1:
            parser.error(f"--{name} must be at least 1")
    if args.worker:
        print(json.dumps({"steps_per_s": time_model(args.worker, args.steps, args.repeats)}))
        return 0
    rates = {model: 0.0 for model in MODELS}
    for _ in range(args.rounds):
        for model in MODELS:
            rates[model] = max(rates[model], measure_in_subprocess(model, args.steps, args.repeats))
    ours, stock = rates["transport747"], rates["B747"]
    ratio = stock / ours
    for model in MODELS:
        print(f"{model:<13} {rates[model]:10.0f} steps per CPU second  "
              f"{1e6 / rates[model]:7.2f} us/step")
    verdict = "within" if ratio <= MAX_COST_RATIO else "ABOVE"
    print(f"cost ratio transport747 / B747 per step: {ratio:.2f} ({verdict} the goal of "
          f"{MAX_COST_RATIO:g})")
    return 0 if ratio <= MAX_COST_RATIO else 1


if __name__ == "__main__":
    sys.exit(main())
