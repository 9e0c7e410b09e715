"""Benchmark of the harness on this machine (prints figures; asserts nothing about time).

1. bare JSBSim stepping rate of the aircraft (normal law engaged, after a trim);
2. the harness's per-frame cost (pilot + property reads/writes + recording + checks, plus the
   extremes and stall limits at the end) over the same frames, as a ratio over bare stepping
   (goal: at most 1.25);
3. campaign throughput of the paper case with 1 and 2 worker processes: runs/min and
   simulated seconds per wall second, and the scaling from 1 to 2 workers (goal: >= 1.8);
4. the machine's own ceiling for that scaling, measured in the same round: the throughput of
   two independent processes stepping the bare aircraft at once over one such process. On a
   machine whose two CPUs slow each other down (shared physical core, host contention) no
   executor can scale beyond it; the campaign's parallel efficiency is its scaling over this
   ceiling;
5. the projected wall time of a paper-size campaign (3000 runs) with 2 workers.

Items 3 and 4 are repeated for ``--rounds`` rounds (the machine's contention changes from
minute to minute); each round is printed and the best scaling is reported with its round's
ceiling.

Usage: ``python scripts/bench_campaign.py [--runs N] [--frames F] [--rounds R]``.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("JSBSIM_DEBUG", "0")

from harness import sampling  # noqa: E402
from harness import scenario as scenario_mod  # noqa: E402
from harness.campaign import PoolExecutor, run_campaign  # noqa: E402
from harness.extremes import run_extremes  # noqa: E402
from harness.flight import CORE_CHANNELS, JSBSimBackend  # noqa: E402
from harness.run_properties import engage_properties, run_properties  # noqa: E402


def trimmed(backend: JSBSimBackend, resolved) -> float:
    """Reset and trim for ``resolved``, engage the law; return the trim pitch attitude (deg)."""
    fdm = backend.fdm
    fdm.set_initial_conditions(altitude_m=resolved.initial.altitude_m,
                               speed_mps=resolved.initial.airspeed_mps)
    fdm.reset(run_properties(resolved))
    theta = fdm.trim().theta_deg
    fdm.set_properties(engage_properties(resolved))
    return theta


def frame_costs(frames: int, repeats: int = 9) -> tuple[float, float]:
    """Return the best-of-``repeats`` CPU time per frame (s): bare stepping, harness loop.

    CPU time of this process (``time.process_time``), so that other jobs on the machine change
    the figures less than they change wall-clock time.
    """
    backend = JSBSimBackend()
    resolved = scenario_mod.load("paper-case", [f"scenario.duration_s={frames * 0.02}"]).resolve()
    bare, harness = [], []
    for _ in range(repeats):
        trimmed(backend, resolved)
        start = time.process_time()
        backend.fdm.run(frames)
        bare.append((time.process_time() - start) / frames)
        theta = trimmed(backend, resolved)
        start = time.process_time()
        rows, status, _ = backend._fly_frames(resolved, theta, CORE_CHANNELS)
        run_extremes(backend._series(rows, CORE_CHANNELS, resolved.dt_s), resolved, status)
        harness.append((time.process_time() - start) / (frames + 1))
    return min(bare), min(harness)


def harness_only_cost(frames: int, repeats: int = 9) -> float:
    """Return the CPU time per frame (s) of the harness's own work, JSBSim's step left out.

    The frame loop runs with the step replaced by a no-op (the property reads, the pilot, the
    column write, the recording and the checks cost the same), plus the extremes at the end.
    This isolates the harness's cost from the run-to-run noise of the stepping itself.
    """
    backend = JSBSimBackend()
    resolved = scenario_mod.load("paper-case", [f"scenario.duration_s={frames * 0.02}"]).resolve()
    costs = []
    for _ in range(repeats):
        theta = trimmed(backend, resolved)
        backend.fdm.step = lambda: True  # instance attribute shadows FDMSession.step
        try:
            start = time.process_time()
            rows, status, _ = backend._fly_frames(resolved, theta, CORE_CHANNELS)
            run_extremes(backend._series(rows, CORE_CHANNELS, resolved.dt_s), resolved, status)
            costs.append((time.process_time() - start) / (frames + 1))
        finally:
            del backend.fdm.step
    return min(costs)


def cpu_per_run(repeats: int = 3) -> float:
    """Return the CPU time (s) of one full paper-case flight in this process (best of a few)."""
    backend = JSBSimBackend()
    resolved = sampling.resolved_runs(scenario_mod.load("paper-case"), 1, 1)[0]
    times = []
    for _ in range(repeats):
        start = time.process_time()
        backend.fly([resolved])
        times.append(time.process_time() - start)
    return min(times)


def campaign_rate(workers: int, runs: int, folder: Path) -> tuple[float, float]:
    """Fly ``runs`` paper-case runs on ``workers`` processes; return (wall s, simulated s)."""
    scenario = scenario_mod.load("paper-case")
    start = time.perf_counter()
    summary = run_campaign(scenario, runs, 1, folder, PoolExecutor("jsbsim", workers), "jsbsim",
                           stream=open(os.devnull, "w"))
    wall = time.perf_counter() - start
    if summary.counts.get("ok", 0) + summary.counts.get("ground_impact", 0) < runs:
        print(f"  note: statuses {summary.counts}")
    simulated = sum(r.duration_s for r in sampling.resolved_runs(scenario, 1, runs))
    return wall, simulated


STEPPING_PROBE = """
import sys, time
from harness import aircraft
from harness.fdm import FDMSession
session = FDMSession()
session.set_initial_conditions(altitude_m=3000.0, speed_mps=120.0)
session.reset(aircraft.configuration_properties())
session.trim()
print("ready", flush=True)
sys.stdin.readline()
session.run(int(sys.argv[1]))
"""


def stepping_wall_s(processes: int, frames: int) -> float:
    """Wall time (s) for ``processes`` independent processes each stepping ``frames`` frames.

    Each process loads and trims first, then all are released at once, so the time covers the
    stepping only.
    """
    env = {**os.environ, "JSBSIM_DEBUG": "0", "OPENBLAS_NUM_THREADS": "1"}
    children = [subprocess.Popen([sys.executable, "-c", STEPPING_PROBE, str(frames)],
                                 stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True,
                                 env=env) for _ in range(processes)]  # fmt: skip
    for child in children:
        if child.stdout.readline().strip() != "ready":
            raise RuntimeError("stepping probe failed to start")
    start = time.perf_counter()
    for child in children:
        child.stdin.write("go\n")
        child.stdin.flush()
    for child in children:
        if child.wait() != 0:
            raise RuntimeError("stepping probe failed")
    return time.perf_counter() - start


def machine_ceiling(frames: int = 100_000) -> float:
    """Throughput of 2 concurrent bare-stepping processes over 1 (2.0 on two free cores)."""
    return 2.0 * stepping_wall_s(1, frames) / stepping_wall_s(2, frames)


def main() -> None:
    """Run the benchmark and print the figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=16, help="runs per campaign (default 16)")
    parser.add_argument("--frames", type=int, default=5_000,
                        help="frames for the per-frame timing (default 5000)")
    parser.add_argument("--rounds", type=int, default=2,
                        help="rounds of the scaling measurement (default 2)")
    args = parser.parse_args()
    print(f"machine: {os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f} at start "
          "(other processes share the cores: figures below are then pessimistic)")
    cpu = cpu_per_run()
    print(f"one paper-case run (420 s simulated) in this process: {cpu:.2f} CPU s -> "
          f"3000 runs on 2 idle cores would take {3000 * cpu / 2 / 60:.1f} min")
    bare, harness = frame_costs(args.frames)
    print(f"bare JSBSim stepping: {1 / bare:,.0f} frames per CPU s ({bare * 1e6:.1f} us/frame, "
          f"{0.02 / bare:,.0f}x real time at 50 Hz)")
    print(f"harness per frame: {harness * 1e6:.1f} CPU us/frame = {harness / bare:.3f} x bare "
          f"(+{(harness / bare - 1) * 100:.1f} %; goal <= +25 %)")
    own = harness_only_cost(args.frames)
    print(f"harness's own work (step left out): {own * 1e6:.2f} CPU us/frame = "
          f"+{own / bare * 100:.1f} % over bare stepping")
    rounds = []
    with tempfile.TemporaryDirectory() as tmp:
        for round_index in range(args.rounds):
            rates = {}
            for workers in (1, 2):
                folder = Path(tmp) / f"r{round_index}w{workers}"
                wall, simulated = campaign_rate(workers, args.runs, folder)
                rates[workers] = args.runs / wall
                print(f"round {round_index + 1}: campaign, {workers} worker(s): {args.runs} runs "
                      f"in {wall:.1f} s = {60 * args.runs / wall:.1f} runs/min, "
                      f"{simulated / wall:,.0f} simulated s per wall s (includes pool start-up)")
            ceiling = machine_ceiling()
            scaling = rates[2] / rates[1]
            rounds.append((scaling, ceiling, rates[2]))
            print(f"round {round_index + 1}: scaling 1 -> 2 workers {scaling:.2f}x; machine "
                  f"ceiling (2 bare-stepping processes over 1) {ceiling:.2f}x; parallel "
                  f"efficiency {scaling / ceiling:.0%} of the ceiling")
    scaling, ceiling, rate = max(rounds)
    print(f"best scaling 1 -> 2 workers: {scaling:.2f}x (goal >= 1.8x), machine ceiling in that "
          f"round {ceiling:.2f}x; over all rounds the campaign reached "
          f"{min(s / c for s, c, _ in rounds):.0%}-{max(s / c for s, c, _ in rounds):.0%} of the "
          "ceiling")
    print(f"projected paper-size campaign (3000 runs of 420 s) with 2 workers at the best measured "
          f"rate: {3000 / rate / 60:.1f} min")
    print(f"load average at the end: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
