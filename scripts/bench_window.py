"""Benchmark of the safety windows on this machine (prints figures; asserts nothing about time).

For each shipped window (or the ones named), fly its whole grid twice into fresh folders:

1. a single-process loop (:class:`icerisk.campaign.runner.SerialExecutor`, this process flies and
   colours every cell);
2. the process pool with ``--workers`` processes (as ``icerisk window`` does);

and print the wall time and the cell throughput (cells/s) of each, and the speed-up.
The machine may be shared: repeat the run to see the spread.

Usage: ``python scripts/bench_window.py [--grid N] [--workers W] [window-case1 ...]``.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

os.environ.setdefault("JSBSIM_DEBUG", "0")
os.environ.setdefault("MPLBACKEND", "Agg")

from icerisk.campaign.runner import PoolExecutor, SerialExecutor  # noqa: E402
from icerisk.window.run import WINDOW_BACKENDS, load_spec, run_window, shipped_windows  # noqa: E402


def timed(spec, executor, grid: int | None, folder: Path) -> tuple[int, float]:
    """Fly the whole window into ``folder``; return (cells, wall time in s)."""
    start = time.perf_counter()
    outcome = run_window(spec, folder, executor, "jsbsim", grid=grid)
    return outcome.flown, time.perf_counter() - start


def main() -> None:
    """Run the benchmark (see the module docstring)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("windows", nargs="*", help="window names (default: all shipped)")
    parser.add_argument("--grid", type=int, help="N (default: each spec's)")
    parser.add_argument("--workers", type=int, default=2, help="pool size (default 2)")
    args = parser.parse_args()
    backend = WINDOW_BACKENDS["jsbsim"]
    for name in args.windows or shipped_windows():
        spec = load_spec(name)
        with tempfile.TemporaryDirectory() as tmp:
            n_serial, t_serial = timed(spec, SerialExecutor(backend), args.grid,
                                       Path(tmp) / "serial")
            n_pool, t_pool = timed(spec, PoolExecutor(backend, args.workers), args.grid,
                                   Path(tmp) / "pool")
        print(f"{name}: {n_serial} cells (grid {args.grid or spec.grid}, forecast "
              f"{spec.forecast_s:g} s)")
        print(f"  single-process loop : {t_serial:7.1f} s wall, {n_serial / t_serial:6.2f} cells/s")
        print(f"  pool of {args.workers} workers   : {t_pool:7.1f} s wall, "
              f"{n_pool / t_pool:6.2f} cells/s, speed-up {t_serial / t_pool:.2f}")


if __name__ == "__main__":
    main()
