"""Evaluations that subset simulation and importance sampling need against plain Monte-Carlo.

On the linear limit state ``g = beta - a . u`` in ``d`` standard normals (``p = Phi(-beta)``),
each estimator is run over several seeds at its default settings; the evaluations it would need
for a CoV of 0.3 are ``n * (cov / 0.3)^2`` (CoV falls as ``1 / sqrt(n)`` at a fixed number of
levels), with ``cov`` the spread of the estimates over the seeds, and plain Monte-Carlo needs
``(1 - p) / (p 0.3^2)`` (binomial). The ratio is the figure. ``--coverage`` also prints the
coverage of the stated 95 % interval and stated-vs-spread CoV on every test case of
tests/test_stats_reliability.py. Prints figures; no timing, no assertion.

The ``n(CoV 0.3)`` scaling assumes the CoV falls as ``1 / sqrt(n)`` over the whole run, which
holds for subset simulation (a fixed number of levels) but not below the fixed cost of the
cross-entropy steps of importance sampling. The row ``is-200`` therefore runs importance sampling
with 200 points per step and 200 final points, and the last column divides Monte-Carlo's
``n(CoV 0.3)`` by the evaluations actually made, printed where the spread is at most 0.3.

    python scripts/bench_reliability.py [--runs R] [--dim D] [--seed S] [--coverage]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
from scipy import stats as sps

from icerisk.stats import reliability as rel

TARGET_COV = 0.3


def linear(beta: float, d: int):
    a = np.ones(d) / np.sqrt(d)
    return (lambda x: beta - x @ a), [sps.norm()] * d, float(sps.norm.sf(beta))


#: Estimator of each method label: the defaults, and importance sampling with small samples.
METHODS = {
    "subset": rel.subset_simulation,
    "is": rel.importance_sampling,
    "is-200": lambda g, m, seed: rel.importance_sampling(g, m, seed=seed, n_per_step=200,
                                                         n_final=200),
}


def repeat(method, g, marginals, p_true, runs, seed):
    res = [METHODS[method](g, marginals, seed=child)
           for child in np.random.SeedSequence(seed).spawn(runs)]
    p = np.array([r.p for r in res])
    return {"n": float(np.mean([r.n_evaluations for r in res])),
            "spread": float(p.std(ddof=1) / p_true), "stated": float(np.mean([r.cov for r in res])),
            "bias": float(p.mean() / p_true - 1),
            "cover": float(np.mean([r.ci_low <= p_true <= r.ci_high for r in res]))}


def efficiency(runs: int, d: int, seed: int) -> None:
    print(f"Evaluations for CoV {TARGET_COV} on g = beta - a.u, d = {d}, {runs} seeded runs each")
    print(f"{'p':>8} {'method':>7} {'n/run':>8} {'CoV':>6} {'n(CoV 0.3)':>11} "
          f"{'MC n(CoV 0.3)':>14} {'MC / method':>12} {'MC / n/run':>11} {'cover':>6}")
    for p in (1e-4, 1e-6):
        beta = float(sps.norm.isf(p))
        g, marg, p_true = linear(beta, d)
        n_mc = (1 - p_true) / (p_true * TARGET_COV ** 2)
        for method in METHODS:
            r = repeat(method, g, marg, p_true, runs, seed)
            n_needed = r["n"] * (r["spread"] / TARGET_COV) ** 2
            direct = f"{n_mc / r['n']:11.0f}" if r["spread"] <= TARGET_COV else f"{'-':>11}"
            print(f"{p_true:8.1e} {method:>7} {r['n']:8.0f} {r['spread']:6.3f} {n_needed:11.0f} "
                  f"{n_mc:14.3g} {n_mc / n_needed:12.0f} {direct} {r['cover']:6.3f}")


def coverage(runs: int, seed: int) -> None:
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
    from test_stats_reliability import CASES  # the reference cases of the tests

    print(f"\nCoverage of the stated 95 % interval over {runs} seeded runs")
    print(f"{'case':>13} {'method':>7} {'p':>9} {'n/run':>7} {'cover':>6} {'spread':>7} "
          f"{'stated':>7} {'bias':>7}")
    for case, make in CASES.items():
        g, marg, p_true = make()
        for method in ("subset", "is"):
            r = repeat(method, g, marg, p_true, runs, seed)
            print(f"{case:>13} {method:>7} {p_true:9.2e} {r['n']:7.0f} {r['cover']:6.3f} "
                  f"{r['spread']:7.3f} {r['stated']:7.3f} {r['bias']:+7.3f}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=40, help="seeded runs per figure (>= 2)")
    ap.add_argument("--dim", type=int, default=10, help="number of standard normal inputs")
    ap.add_argument("--seed", type=int, default=0, help="root seed")
    ap.add_argument("--coverage", action="store_true", help="also print the coverage table")
    args = ap.parse_args(argv)
    if args.runs < 2 or args.dim < 1:
        ap.error("--runs must be >= 2 and --dim >= 1")
    efficiency(args.runs, args.dim, args.seed)
    if args.coverage:
        coverage(args.runs, args.seed)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
