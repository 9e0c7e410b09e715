"""Benchmark of the harness on this machine (prints figures; asserts nothing about time).

1. bare JSBSim stepping rate of the aircraft (normal law engaged, after a trim);
2. the harness's per-frame cost (pilot + property reads/writes + recording + checks, plus the
   extremes and stall limits at the end) over the same frames, as a ratio over bare stepping
   (goal: at most 1.25);
3. campaign throughput of the paper case with 1 and 2 worker processes: runs/min and
   simulated seconds per wall second, and the scaling from 1 to 2 workers (goal: >= 1.8);
4. the decomposition of that scaling: the fraction of the wall time the workers were busy
   (their CPU time over workers x wall; 100 % is an executor that loses nothing to start-up,
   scheduling or the database) and the CPU time per run with 2 workers over 1 worker (above 1
   when the machine's two CPUs slow each other down: a shared physical core or a contended
   host; no executor can change it). The scaling equals 2 x (busy fraction at 2 / at 1) /
   (CPU-per-run ratio); the first factor alone is what the executor would give on two
   independent cores. For comparison the same CPU-time ratio is measured on a reference kernel
   that touches no memory (a pure-Python integer loop, 1 process against 2 at once);
5. the projected wall time of a paper-size campaign (3000 runs) with 2 workers;
6. the backends side by side (``--backends``, default jsbsim, native): one campaign of
   ``--compare-runs`` paper-case runs (seed 1, the same draws) per backend on
   ``--compare-workers`` workers, each in a fresh child process: wall time, CPU time of the
   whole process tree (user + system), CPU per run, the ratios to the first backend and the
   peak memory (max RSS) of the largest worker. ``native`` runs twice: first with an empty
   kernel cache (one worker compiles the kernels, the other waits for them), then with the
   cache it left (workers load the machine code); then once more followed by the JSBSim
   spot-check of ``--spot-check K`` of its runs, as ``icerisk campaign --backend native``
   does (the row's figures include it). ``numpy-oracle`` is the numpy evaluator of the native
   model (the compiled kernels' test oracle). Campaigns run through
   :func:`icerisk.campaign.runner.run_campaign`.

Items 3 and 4 are repeated for ``--rounds`` rounds (the machine's contention changes from
minute to minute; 0 skips items 1-5); each round is printed, then the median of each figure.

Usage: ``python scripts/bench_campaign.py [--runs N] [--frames F] [--rounds R]
[--backends jsbsim,native,numpy-oracle] [--compare-runs N] [--compare-workers W]
[--spot-check K]``.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("JSBSIM_DEBUG", "0")

from icerisk import scenario as scenario_mod  # noqa: E402
from icerisk.campaign import sampling  # noqa: E402
from icerisk.campaign.runner import PoolExecutor, run_campaign  # noqa: E402
from icerisk.fdm.fly import CORE_CHANNELS, JSBSimBackend  # noqa: E402
from icerisk.flight.backend import NUMPY_ORACLE  # noqa: E402
from icerisk.flight.extremes import run_extremes  # noqa: E402
from icerisk.flight.run_properties import engage_properties, run_properties  # noqa: E402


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


def campaign_rate(workers: int, runs: int, folder: Path) -> tuple[float, float, float]:
    """Fly ``runs`` paper-case runs on ``workers`` processes.

    Returns (wall s, simulated s, CPU s of the worker processes, user + system).
    """
    scenario = scenario_mod.load("paper-case")
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    summary = run_campaign(scenario, runs, 1, folder, PoolExecutor("jsbsim", workers), "jsbsim",
                           stream=open(os.devnull, "w"))  # the pool is joined on return
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if summary.counts.get("ok", 0) + summary.counts.get("ground_impact", 0) < runs:
        print(f"  note: statuses {summary.counts}")
    simulated = sum(r.duration_s for r in sampling.resolved_runs(scenario, 1, runs))
    return wall, simulated, cpu


REFERENCE_KERNEL = """
import time
start = time.process_time()
total = 0
for i in range(15_000_000):
    total += i * i % 7
print(time.process_time() - start)
"""


def reference_cpu_ratio() -> float:
    """CPU time of a memory-free loop with 2 processes at once over 1 process alone.

    The single process runs before and after the pair (their mean is the reference), so a
    change of the machine's load during the measurement biases the ratio less.
    """
    def cpu_each(processes: int) -> list[float]:
        children = [subprocess.Popen([sys.executable, "-c", REFERENCE_KERNEL],
                                     stdout=subprocess.PIPE, text=True)
                    for _ in range(processes)]  # fmt: skip
        return [float(child.communicate()[0]) for child in children]

    alone_before = cpu_each(1)[0]
    pair = statistics.mean(cpu_each(2))
    return pair / statistics.mean([alone_before, cpu_each(1)[0]])


CAMPAIGN_PROBE = """
import json, os, resource, sys, time
from pathlib import Path
from icerisk import scenario
from icerisk.campaign import spotcheck
from icerisk.campaign.runner import PoolExecutor, run_campaign
backend, runs, workers, folder = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
checked = int(sys.argv[5])
start = time.perf_counter()
paper = scenario.load("paper-case")
executor = PoolExecutor(backend, workers)
summary = run_campaign(paper, runs, 1, Path(folder), executor, backend,
                       stream=open(os.devnull, "w"))
if checked:
    spotcheck.spot_check(Path(folder), paper, runs, 1, executor.with_backend("jsbsim"), k=checked)
wall = time.perf_counter() - start
own, children = (resource.getrusage(w) for w in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN))
print(json.dumps({"wall_s": wall, "counts": summary.counts,
                  "cpu_s": own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime,
                  "worker_max_rss_mb": children.ru_maxrss / 1024,
                  "parent_max_rss_mb": own.ru_maxrss / 1024}))
"""


#: Labels of backend specs the benchmark accepts besides the command line's names.
SPECS = {"numpy-oracle": NUMPY_ORACLE}


def backend_campaign(backend: str, runs: int, workers: int, folder: Path,
                     kernel_cache: Path | None = None, spot_check: int = 0) -> dict:
    """One paper-case campaign (seed 1) of ``backend`` in a fresh child process.

    Returns its figures: wall s, CPU s of the process tree (this child, its pool workers, and
    the interpreter start), statuses, max RSS (MB) of the largest worker and of the parent.
    ``kernel_cache``: the compiled kernels' cache folder (``ICERISK_KERNEL_CACHE``, and
    ``NUMBA_CACHE_DIR`` below it: an empty one compiles the scalar functions too).
    ``spot_check``: runs of the campaign flown again on JSBSim after it (0: none).
    """
    env = dict(os.environ)
    if kernel_cache is not None:  # the kernel module and all numba machine code
        env["ICERISK_KERNEL_CACHE"] = str(kernel_cache)
        env["NUMBA_CACHE_DIR"] = str(kernel_cache / "numba")
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    completed = subprocess.run(
        [sys.executable, "-c", CAMPAIGN_PROBE, SPECS.get(backend, backend), str(runs),
         str(workers), str(folder), str(spot_check)],
        capture_output=True, text=True, check=True, env=env,
    )  # fmt: skip
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    figures = json.loads(completed.stdout.strip().splitlines()[-1])
    figures["process_wall_s"] = wall  # with the interpreter start and imports
    figures["process_cpu_s"] = ((after.ru_utime - before.ru_utime)
                                + (after.ru_stime - before.ru_stime))  # fmt: skip
    return figures


def compare_backends(backends: list[str], runs: int, workers: int, spot_check: int) -> None:
    """Print item 6 of the module docstring, one row as each campaign ends."""
    print(f"backends side by side: paper case, {runs} runs (seed 1), {workers} worker(s), "
          f"load average {os.getloadavg()[0]:.2f}; wall and CPU of the whole process tree "
          "(interpreter start, imports, pool, kernels' compile or load, flights, store); "
          "ratios: the first row over each row")
    print(f"{'backend':<36}{'wall s':>9}{'CPU s':>9}{'CPU/run s':>11}{'wall x':>8}{'CPU x':>8}"
          f"{'worker RSS MB':>15}  statuses", flush=True)
    reference = None
    with tempfile.TemporaryDirectory() as tmp:
        cache = Path(tmp) / "kernels"
        for backend in backends:
            passes = ([("empty kernel cache", cache, 0), ("warm kernel cache", cache, 0),
                       (f"+ spot-check of {spot_check}", cache, spot_check)]
                      if backend == "native" else [("", None, 0)])  # fmt: skip
            for index, (label, folder_cache, checked) in enumerate(passes):
                folder = Path(tmp) / f"{backend}-{index}"
                f = backend_campaign(backend, runs, workers, folder, folder_cache, checked)
                reference = reference or f
                print(f"{f'{backend} {label}'.strip():<36}{f['process_wall_s']:>9.1f}"
                      f"{f['process_cpu_s']:>9.1f}{f['process_cpu_s'] / runs:>11.4f}"
                      f"{reference['process_wall_s'] / f['process_wall_s']:>8.1f}"
                      f"{reference['process_cpu_s'] / f['process_cpu_s']:>8.1f}"
                      f"{f['worker_max_rss_mb']:>15.0f}  {f['counts']}", flush=True)
    print(f"load average at the end {os.getloadavg()[0]:.2f}")


def main() -> None:
    """Run the benchmark and print the figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=16, help="runs per campaign (default 16)")
    parser.add_argument("--frames", type=int, default=5_000,
                        help="frames for the per-frame timing (default 5000)")
    parser.add_argument("--rounds", type=int, default=3,
                        help="rounds of the scaling measurement (default 3; 0: skip items 1-5)")
    parser.add_argument("--backends", default="jsbsim,native",
                        help="comma-separated backends of item 6, the first is the reference "
                             "of the ratios; numpy-oracle: the native model's numpy evaluator "
                             "('' skips it)")
    parser.add_argument("--compare-runs", type=int, default=200,
                        help="runs per campaign of item 6 (default 200)")
    parser.add_argument("--compare-workers", type=int, default=2,
                        help="workers per campaign of item 6 (default 2)")
    parser.add_argument("--spot-check", type=int, default=10,
                        help="JSBSim spot-check runs of the last native campaign of item 6 "
                             "(default 10, as icerisk campaign)")
    args = parser.parse_args()
    if args.rounds > 0:
        jsbsim_harness(args)
    backends = [b for b in args.backends.split(",") if b]
    if backends:
        compare_backends(backends, args.compare_runs, args.compare_workers, args.spot_check)


def jsbsim_harness(args) -> None:
    """Print items 1-5 of the module docstring (the JSBSim backend's harness and scaling)."""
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
            wall, cpu = {}, {}
            for workers in (1, 2):
                folder = Path(tmp) / f"r{round_index}w{workers}"
                wall[workers], simulated, cpu[workers] = campaign_rate(workers, args.runs, folder)
                print(f"round {round_index + 1}: campaign, {workers} worker(s): {args.runs} runs "
                      f"in {wall[workers]:.1f} s = {60 * args.runs / wall[workers]:.1f} runs/min, "
                      f"{simulated / wall[workers]:,.0f} simulated s per wall s (includes pool "
                      f"start-up); workers busy {cpu[workers] / (workers * wall[workers]):.1%} "
                      f"of the wall time, {cpu[workers] / args.runs:.3f} CPU s per run")
            figures = {"scaling": wall[1] / wall[2],
                       "busy_1": cpu[1] / wall[1], "busy_2": cpu[2] / (2 * wall[2]),
                       "cpu_ratio": cpu[2] / cpu[1], "runs_per_min_2": 60 * args.runs / wall[2],
                       "reference_ratio": reference_cpu_ratio()}
            rounds.append(figures)
            print(f"round {round_index + 1}: scaling 1 -> 2 workers {figures['scaling']:.2f}x = "
                  f"2 x {figures['busy_2']:.3f} / {figures['busy_1']:.3f} (busy fractions) / "
                  f"{figures['cpu_ratio']:.3f} (CPU per run, 2 workers over 1); reference "
                  f"kernel CPU ratio {figures['reference_ratio']:.3f}")
    median = {key: statistics.median(r[key] for r in rounds) for key in rounds[0]}
    executor = 2 * median["busy_2"] / median["busy_1"]
    print(f"median over {args.rounds} rounds: scaling 1 -> 2 workers {median['scaling']:.2f}x "
          f"(goal >= 1.8x); workers busy {median['busy_2']:.1%} of the wall time with 2 workers "
          f"({median['busy_1']:.1%} with 1), so the executor alone gives {executor:.2f}x; each "
          f"run costs {median['cpu_ratio']:.2f}x the CPU time when two fly at once, a memory-free "
          f"reference loop {median['reference_ratio']:.2f}x (the machine)")
    print(f"projected paper-size campaign (3000 runs of 420 s) with 2 workers at the median "
          f"rate: {3000 / median['runs_per_min_2']:.1f} min")
    print(f"load average at the end: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
