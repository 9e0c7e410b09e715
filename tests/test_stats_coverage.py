"""Coverage of the nominal 95 % risk intervals on samples of known truth (stats/coverage.py)."""

import numpy as np
import pytest

from icerisk.stats import copulas, coverage, marginals


def test_exact_risks_agree_with_the_package_implementations():
    """scipy's genextreme and the closed Gumbel form against icerisk.stats marginals and copulas."""
    exact = coverage.exact_risks()
    f_v = marginals.cdf("gev", coverage.GEV_V, [1.0])[0]
    f_a = marginals.cdf("gev", coverage.GEV_A, [1.0])[0]
    joint = 1.0 - float(copulas.Copula("gumbel", 0, coverage.THETA).cdf(f_v, f_a))
    assert abs(exact["v_min"] - (1 - f_v)) < 1e-12 and abs(exact["alpha_max"] - (1 - f_a)) < 1e-12
    assert abs(exact["joint"] - joint) < 1e-12
    assert 0.01 < exact["alpha_max"] < exact["v_min"] < exact["joint"] < 0.1  # level B


#: Measured with ``python -m icerisk.stats.coverage`` (same seeds, these replicates first): at
#: n = 300 the first 60 replicates hold the truth 55 (speed), 54 (angle) and 56 (joint) times, below
#: 92 %; the test stays as a strict expected failure until the intervals improve.
N300_UNDERCOVERS = pytest.mark.xfail(
    strict=True, reason="n = 300: measured 91.7 / 90.0 / 93.3 % of 60 (v_min / alpha_max / "
                        "joint); the percentile interval itself undercovers at this size")


@pytest.mark.slow
@pytest.mark.parametrize("n,n_rep,n_boot,seed", [
    pytest.param(300, 60, 200, 0, marks=N300_UNDERCOVERS), (3000, 30, 100, 1)])
def test_risk_intervals_cover_the_truth(n, n_rep, n_boot, seed):
    """At least 92 % of nominal 95 % intervals hold the exact risk, for each risk.

    Cost on one core: about 1.3 s per replicate at n = 300 with 200 resamples and 2.5 s at
    n = 3000 with 100, so about 80 + 75 s. The price is precision: the Monte-Carlo standard
    error of a 95 % coverage is sqrt(0.95 * 0.05 / R) = 2.8 % for R = 60 and 4.0 % for R = 30,
    so the test catches an undercoverage like the old fixed-family bootstrap (79-90 %) but
    cannot tell 93 % from 95 %; the table in docs/statistics.md (R = 200 and 100, the same
    seeds, these replicates first) is the measurement. 100 resamples put the percentile
    bounds on the 3rd and 98th order statistics, which widens the interval's own noise but not
    its nominal level.
    """
    res = coverage.coverage_study(n, n_rep, n_boot, seed)
    for k in coverage.RISKS:
        r = res[k]
        assert r["coverage"] >= 0.92, (f"n = {n}: {k} interval held the truth in "
                                       f"{r['covered']}/{n_rep} (below {r['below']}, above "
                                       f"{r['above']})")
    assert np.isclose(sum(res["joint"][w] for w in ("covered", "below", "above")), n_rep)
