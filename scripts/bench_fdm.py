"""Speed benchmark: bare ``FGFDMExec.run()`` steps per second of transport747 vs the stock B747.

Each model is flown in its own subprocess (one FGFDMExec per process) at dt = 20 ms from a
longitudinal trim at 20,000 ft, Mach 0.5 (Heffley condition 5). Each subprocess times
``--repeats`` blocks of ``--steps`` frames, re-trimming before every block, and reports its
fastest block (least disturbed by other load on the machine); the models alternate for
``--rounds`` rounds and the fastest rate of each is kept.

Usage::

    .venv/bin/python scripts/bench_fdm.py [--steps 5000] [--repeats 3] [--rounds 2]

Prints both rates, the cost ratio (time per step of transport747 over the stock B747) and
exits with status 1 when the ratio exceeds the goal of 3.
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


def time_model(aircraft: str, steps: int, repeats: int) -> float:
    """Return the best steps/s of ``repeats`` timed blocks of ``steps`` frames (this process)."""
    from harness.fdm import FDMSession, stock_jsbsim_root

    root = stock_jsbsim_root() if aircraft == "B747" else None
    session = FDMSession(root=root, aircraft=aircraft, dt_s=0.02)
    session.set_initial_conditions(altitude_ft=20_000.0, mach=0.5)
    run = session.exec.run
    best = 0.0
    for _ in range(repeats):
        session.reset()
        session.set("simulation/do_simple_trim", 0)  # JSBSim longitudinal trim
        start = time.perf_counter()
        for _ in range(steps):
            run()
        best = max(best, steps / (time.perf_counter() - start))
    return best


def measure_in_subprocess(aircraft: str, steps: int, repeats: int) -> float:
    """Run :func:`time_model` in a fresh interpreter and return its steps/s."""
    output = subprocess.run(
        [sys.executable, __file__, "--worker", aircraft, "--steps", str(steps),
         "--repeats", str(repeats)],
        check=True, capture_output=True, text=True).stdout
    return float(json.loads(output.strip().splitlines()[-1])["steps_per_s"])


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark; return 0 if the cost ratio meets the goal, else 1."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=5000, help="frames per timed block")
    parser.add_argument("--repeats", type=int, default=3, help="timed blocks per subprocess")
    parser.add_argument("--rounds", type=int, default=2, help="alternating rounds of both models")
    parser.add_argument("--worker", choices=MODELS, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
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
        print(f"{model:<13} {rates[model]:10.0f} steps/s  {1e6 / rates[model]:7.2f} us/step")
    verdict = "within" if ratio <= MAX_COST_RATIO else "ABOVE"
    print(f"cost ratio transport747 / B747 per step: {ratio:.2f} ({verdict} the goal of "
          f"{MAX_COST_RATIO:g})")
    return 0 if ratio <= MAX_COST_RATIO else 1


if __name__ == "__main__":
    sys.exit(main())
