"""Coverage of the nominal 95 % risk intervals on samples of known truth (stats/coverage.py)."""

import numpy as np
import pytest

from icerisk.stats import analysis, copulas, coverage, marginals


def test_exact_risks_agree_with_the_package_implementations():
    """scipy's genextreme and the closed Gumbel form against icerisk.stats marginals and copulas."""
    exact = coverage.exact_risks()
    f_v = marginals.cdf("gev", coverage.GEV_V, [1.0])[0]
    f_a = marginals.cdf("gev", coverage.GEV_A, [1.0])[0]
    joint = 1.0 - float(copulas.Copula("gumbel", 0, coverage.THETA).cdf(f_v, f_a))
    assert abs(exact["v_min"] - (1 - f_v)) < 1e-12 and abs(exact["alpha_max"] - (1 - f_a)) < 1e-12
    assert abs(exact["joint"] - joint) < 1e-12
    assert 0.01 < exact["alpha_max"] < exact["v_min"] < exact["joint"] < 0.1  # level B


@pytest.mark.slow
def test_coverage_study_counts_and_widths_are_those_of_the_replicate_analyses():
    """The bookkeeping of a tiny study (3 replicates of 100 runs, 20 resamples) against the same
    analyses run one by one with the seeds the study documents: outcome counts and median
    interval width are equal exactly, and the progress callback sees the same outcomes.
    About 17 s on this machine under load (the marginal and copula fits of each analysis)."""
    n, n_rep, n_boot, seed = 100, 3, 20, 5
    seen = []
    res = coverage.coverage_study(n, n_rep, n_boot, seed, lambda r, o: seen.append(o))
    exact = coverage.exact_risks()
    widths, outcomes = {k: [] for k in coverage.RISKS}, []
    for child in np.random.SeedSequence(seed).spawn(n_rep):
        sample_ss, analysis_ss = child.spawn(2)
        v, a = coverage.known_sample(n, np.random.default_rng(sample_ss))
        rec = analysis.analyze(v, a, coverage.V_C_MPS, coverage.ALPHA_C_DEG, n_boot_gof=1,
                               n_boot_risk=n_boot,
                               seed=int(analysis_ss.generate_state(1)[0])).summary["risk"]
        outcomes.append({k: "below" if exact[k] < rec[k]["ci_low"] else
                         "above" if exact[k] > rec[k]["ci_high"] else "covered"
                         for k in coverage.RISKS})
        for k in coverage.RISKS:
            widths[k].append(rec[k]["ci_high"] - rec[k]["ci_low"])
    assert seen == outcomes
    for k in coverage.RISKS:
        assert res[k]["median_width"] == np.median(widths[k])
        for w in ("covered", "below", "above"):
            assert res[k][w] == sum(o[k] == w for o in outcomes)
        assert res[k]["coverage"] == res[k]["covered"] / n_rep


@pytest.mark.slow
@pytest.mark.parametrize("n,n_rep,n_boot,seed", [
    (300, 100, 200, 0), (3000, 30, 100, 1)])
def test_risk_intervals_cover_the_truth(n, n_rep, n_boot, seed):
    """At least 92 % of nominal 95 % intervals hold the exact risk, for each risk.

    The one-parameter intervals are the hull of the bootstrap percentile and the GEV profile
    likelihood (icerisk.stats.risk.with_profile_interval); the joint one is the percentile.
    Cost on one core: about 2 s per replicate at n = 300 with 200 resamples and 3 s at
    n = 3000 with 100, so about 200 + 90 s. The price is precision: the Monte-Carlo standard
    error of a 95 % coverage is sqrt(0.95 * 0.05 / R) = 2.2 % for R = 100 and 4.0 % for
    R = 30, so the test catches an undercoverage like the percentile interval's alone at
    n = 300 (the first 100 replicates: 93 / 91 / 94 covered, alpha_max below 92 %) or the old
    fixed-family bootstrap (79-90 %), but cannot tell 93 % from 95 %; the table in
    docs/statistics.md (R = 200 and 100, the same seeds, these replicates first) is the
    measurement. 100 resamples put the percentile bounds on the 3rd and 98th order
    statistics, which widens the interval's own noise but not its nominal level.
    """
    res = coverage.coverage_study(n, n_rep, n_boot, seed)
    for k in coverage.RISKS:
        r = res[k]
        assert r["coverage"] >= 0.92, (f"n = {n}: {k} interval held the truth in "
                                       f"{r['covered']}/{n_rep} (below {r['below']}, above "
                                       f"{r['above']})")
    assert np.isclose(sum(res["joint"][w] for w in ("covered", "below", "above")), n_rep)
