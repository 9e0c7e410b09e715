"""Coverage of the risk intervals on samples of known truth (GEV marginals, Gumbel copula).

Each replicate draws ``n`` runs whose oriented pair ``(Y_v, Y_a) = (V_c / V_min,
alpha_max / alpha_c)`` has GEV marginals and a Gumbel copula, runs the whole analysis
(``icerisk.stats.analysis.analyze``: fits, selection, bootstrap with re-selection) and records
whether each nominal 95 % interval holds the exact risk. The exact risks are computed here
independently of ``icerisk.stats.marginals`` and ``icerisk.stats.copulas`` (scipy's
``genextreme`` and the Gumbel copula's closed form). Run as a module to print the coverage table::

    python -m icerisk.stats.coverage --n 300 3000 --reps 200 --boot 200 --seed 0
"""

from __future__ import annotations

import argparse
import math
import sys

import numpy as np
from scipy import stats as sps

from icerisk.stats import analysis, copulas, marginals

#: GEV ``(xi, mu, sigma)`` of the oriented speed and angle of attack, and the Gumbel theta
#: (Kendall tau 1/3) of the truth. ``xi_v = +0.1`` is the case where a Gumbel marginal is
#: often selected; the exact risks are about 0.034 (speed), 0.013 (angle), 0.044 (joint).
GEV_V: tuple[float, float, float] = (0.1, 0.80, 0.05)
GEV_A: tuple[float, float, float] = (-0.1, 0.72, 0.08)
THETA: float = 1.5
V_C_MPS, ALPHA_C_DEG = 80.0, 14.0
RISKS = ("v_min", "alpha_max", "joint")


def exact_risks(gev_v=GEV_V, gev_a=GEV_A, theta: float = THETA) -> dict[str, float]:
    """Exact one-parameter and joint risks of the truth, ``{v_min, alpha_max, joint}``.

    ``F = genextreme(c = -xi).cdf`` at the critical value 1 of each oriented variable and
    ``P_joint = 1 - exp(-((-ln F_v)^theta + (-ln F_a)^theta)^(1/theta))``.
    """
    f_v = sps.genextreme.cdf(1.0, -gev_v[0], loc=gev_v[1], scale=gev_v[2])
    f_a = sps.genextreme.cdf(1.0, -gev_a[0], loc=gev_a[1], scale=gev_a[2])
    c = math.exp(-((-math.log(f_v)) ** theta + (-math.log(f_a)) ** theta) ** (1.0 / theta))
    return {"v_min": 1.0 - f_v, "alpha_max": 1.0 - f_a, "joint": 1.0 - c}


def known_sample(n: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """``(v_min_mps, alpha_max_deg)`` of ``n`` runs drawn from the truth."""
    uv = copulas.Copula("gumbel", 0, THETA).sample(n, rng)
    y_v = marginals.ppf("gev", GEV_V, uv[:, 0])
    y_a = marginals.ppf("gev", GEV_A, uv[:, 1])
    return V_C_MPS / y_v, ALPHA_C_DEG * y_a


def coverage_study(n: int, n_rep: int, n_boot_risk: int, seed: int = 0,
                   progress=None, risk_families=None) -> dict:
    """Fraction of replicates whose interval holds the exact risk, for each risk.

    Parameters
    ----------
    n : int
        Runs per replicate.
    n_rep : int
        Replicates (independent samples of the truth).
    n_boot_risk : int
        Bootstrap resamples behind each interval.
    seed : int, optional
        Root seed: replicate ``r`` draws from and analyses with the ``r``-th child of
        ``numpy.random.SeedSequence(seed)`` (so the first replicates of a longer study are
        those of a shorter one with the same seed).
    risk_families : sequence of str, optional
        Passed to ``icerisk.stats.analysis.analyze`` (candidates of the risk model).
    progress : callable, optional
        ``progress(r, outcome)`` after each replicate, ``outcome[risk]`` one of ``"covered"``,
        ``"below"``, ``"above"``.

    Returns
    -------
    dict
        ``n``, ``n_rep``, ``n_boot_risk``, ``exact`` and per risk ``covered`` (count),
        ``coverage`` (fraction), ``mc_se`` (its binomial standard error
        ``sqrt(c (1 - c) / n_rep)``), ``below`` and ``above`` (truth below the interval / above)
        and ``median_width`` (median of ``ci_high - ci_low`` over the replicates, to compare
        interval methods by length as well as coverage).
    """
    exact = exact_risks()
    counts = {k: {"covered": 0, "below": 0, "above": 0} for k in RISKS}
    widths = {k: [] for k in RISKS}
    for rep, child in enumerate(np.random.SeedSequence(seed).spawn(n_rep)):
        sample_ss, analysis_ss = child.spawn(2)
        v, a = known_sample(n, np.random.default_rng(sample_ss))
        res = analysis.analyze(v, a, V_C_MPS, ALPHA_C_DEG, n_boot_gof=1,
                               n_boot_risk=n_boot_risk,
                               seed=int(analysis_ss.generate_state(1)[0]),
                               risk_families=risk_families)
        outcome = {}
        for k in RISKS:
            r = res.summary["risk"][k]
            outcome[k] = ("below" if exact[k] < r["ci_low"] else
                          "above" if exact[k] > r["ci_high"] else "covered")
            counts[k][outcome[k]] += 1
            widths[k].append(r["ci_high"] - r["ci_low"])
        if progress is not None:
            progress(rep, outcome)
    out = {"n": n, "n_rep": n_rep, "n_boot_risk": n_boot_risk, "exact": exact}
    for k in RISKS:
        c = counts[k]["covered"] / n_rep
        out[k] = {**counts[k], "coverage": c, "mc_se": math.sqrt(c * (1.0 - c) / n_rep),
                  "median_width": float(np.median(widths[k]))}
    return out


def main(argv=None) -> int:
    """Print the coverage table (Markdown) of :func:`coverage_study` for each ``--n``."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n", type=int, nargs="+", default=[300, 3000], help="runs per replicate")
    p.add_argument("--reps", type=int, default=200, help="replicates per sample size")
    p.add_argument("--boot", type=int, default=200, help="bootstrap resamples per interval")
    p.add_argument("--seed", type=int, default=0, help="root seed")
    p.add_argument("--risk-families", nargs="+", metavar="FAMILY",
                   help="candidates of the risk model (default: every applicable family)")
    args = p.parse_args(argv)
    print("| n | replicates | resamples | risk | exact | coverage | MC s.e. | truth below | "
          "truth above | median width |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for n in args.n:
        def report(rep, outcome, n=n):
            print(f"n = {n}, replicate {rep}: "
                  + ", ".join(f"{k} {v}" for k, v in outcome.items()), file=sys.stderr,
                  flush=True)

        res = coverage_study(n, args.reps, args.boot, args.seed, report, args.risk_families)
        for k in RISKS:
            r = res[k]
            print(f"| {n} | {args.reps} | {args.boot} | {k} | {res['exact'][k]:.4f} | "
                  f"{100 * r['coverage']:.1f} % | {100 * r['mc_se']:.1f} % | {r['below']} | "
                  f"{r['above']} | {r['median_width']:.4f} |", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
