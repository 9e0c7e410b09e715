"""Time the whole statistical analysis of 3000 synthetic run extremes (target: < 60 s, 2 cores).

The synthetic sample resembles the seed paper's case: the relative velocity V_c / V_min and
alpha_max / alpha_c follow GEV laws coupled by a Gumbel copula (upper-tail dependence: low speed
comes with high angle of attack). Bootstrap p-values and risk intervals are included.

    .venv/bin/python scripts/bench_stats.py [--n 3000] [--out DIR]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time

import numpy as np

from icerisk.stats import analysis, copulas, gof, marginals

V_C_MPS = 80.0
ALPHA_C_DEG = 14.0
GEV_V = (-0.1, 0.85, 0.06)  # (xi, mu, sigma) of V_c / V_min
GEV_ALPHA = (0.05, 10.0 / ALPHA_C_DEG, 1.6 / ALPHA_C_DEG)  # of alpha_max / alpha_c
COPULA = copulas.Copula("gumbel", 0, 1.5)


def synthetic_sample(n: int, seed: int):
    """Paired ``(v_min_mps, alpha_max_deg)`` of ``n`` runs from the known model above."""
    uv = COPULA.sample(n, np.random.default_rng(seed))
    y_v = marginals.ppf("gev", GEV_V, uv[:, 0])
    y_a = marginals.ppf("gev", GEV_ALPHA, uv[:, 1])
    return V_C_MPS / y_v, ALPHA_C_DEG * y_a


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=3000, help="number of runs (default 3000)")
    parser.add_argument("--seed", type=int, default=2020)
    parser.add_argument("--out", help="write tables, figures and JSON here as well")
    args = parser.parse_args(argv)
    v, a = synthetic_sample(args.n, args.seed)
    t0, c0 = time.perf_counter(), time.process_time()
    result = analysis.analyze(v, a, V_C_MPS, ALPHA_C_DEG, seed=args.seed)
    t_fit = time.perf_counter() - t0
    with tempfile.TemporaryDirectory() as tmp:
        analysis.write_outputs(result, args.out or tmp)
    t_all, cpu = time.perf_counter() - t0, time.process_time() - c0
    s = result.summary
    print(f"runs: {args.n}; GOF bootstrap: {s['n_boot_gof']} per family and variable; "
          f"risk bootstrap: {s['n_boot_risk']} resamples")
    f_v = marginals.cdf("gev", GEV_V, [1.0])[0]
    f_a = marginals.cdf("gev", GEV_ALPHA, [1.0])[0]
    exact = {"v_min": 1.0 - f_v, "alpha_max": 1.0 - f_a,
             "joint": float(1.0 - COPULA.cdf(f_v, f_a))}
    exact["empirical"] = exact["joint"]
    for key in ("v_min", "alpha_max", "joint", "empirical"):
        r = s["risk"][key]
        print(f"risk {key:9s} p = {r['p']:.4f}  [{r['ci_low']:.4f}, {r['ci_high']:.4f}]  "
              f"level {r['level']}  exact {exact[key]:.4f}  "
              f"({r.get('model', 'exceedance fraction')})")
    best = {k: gof.best(s["marginals"][k].values())["family"] for k in analysis.VARIABLES}
    print(f"best marginals: {best}; best copula: {s['copulas'][0]['family']} "
          f"{s['copulas'][0]['rotation']} deg")
    print(f"analysis: {t_fit:.1f} s; with tables, figures and JSON: {t_all:.1f} s wall, "
          f"{cpu:.1f} s CPU of this process (target < 60 s)")
    return 0 if t_all < 60.0 else 1


if __name__ == "__main__":
    sys.exit(main())
