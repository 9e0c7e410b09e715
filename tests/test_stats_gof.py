"""Goodness-of-fit statistics and the calibration of the bootstrap p-values (icerisk.stats.gof)."""

import numpy as np
import pytest
from scipy import stats as sps

from icerisk.stats import gof, marginals


def test_ks_statistic_matches_scipy():
    rng = np.random.default_rng(1)
    x = rng.normal(0.2, 1.1, 500)
    ours = gof.ks_statistic(sps.norm.cdf(x))
    ref = sps.kstest(x, "norm").statistic
    assert abs(ours - ref) < 1e-14, f"K-S {ours} vs scipy {ref}"


def test_ad_statistic_matches_scipy_anderson():
    rng = np.random.default_rng(2)
    x = rng.normal(3.0, 2.0, 300)
    # scipy.stats.anderson fits mean and the ddof=1 standard deviation, then computes A^2
    ref = sps.anderson(x, "norm", method="interpolate").statistic
    ours = gof.ad_statistic(sps.norm.cdf(x, x.mean(), x.std(ddof=1)))
    assert abs(ours - ref) < 1e-10 * ref, f"A-D {ours} vs scipy {ref}"


def test_chi2_matches_scipy_chisquare_with_reduced_dof():
    rng = np.random.default_rng(3)
    u = rng.random(1000)
    stat, k, dof, p = gof.chi2_test(u, n_fitted=2, bins=10)
    counts = np.bincount(np.floor(u * 10).astype(int), minlength=10)
    ref = sps.chisquare(counts, ddof=2)  # dof = 10 - 1 - 2
    assert (k, dof) == (10, 7)
    assert abs(stat - ref.statistic) < 1e-10 and abs(p - ref.pvalue) < 1e-12
    # Moore's rule, k = 2 n^(2/5) rounded, by hand: 2 x 6.31 = 12.6, 2 x 15.85 = 31.7,
    # 2 x 24.50 = 49.0 cells for n = 100, 1000, 3000
    assert [gof.chi2_bins(n) for n in (100, 1000, 3000)] == [13, 32, 49]


def test_fit_and_test_ranks_the_true_family_first_and_flags_support():
    rng = np.random.default_rng(4)
    x = marginals.sample("gev", (0.25, 10.0, 2.0), 2000, rng)
    recs = {r["family"]: r for r in gof.fit_and_test(x, n_boot=49, seed=1)}
    assert recs["gev"]["rank"] == 1
    assert recs["gev"]["ks_p"] > 0.01 and recs["normal"]["ks_p"] == 1 / 50  # smallest possible
    shifted = x - 20.0  # negative values: positive-support families are not applicable
    recs = {r["family"]: r for r in gof.fit_and_test(shifted, n_boot=19, seed=1)}
    for fam in ("lognormal", "weibull", "exponential"):
        assert not recs[fam]["applicable"] and "strictly positive" in recs[fam]["reason"]
    assert recs["gev"]["rank"] == 1


def test_bootstrap_is_reproducible_from_the_seed():
    x = marginals.sample("gumbel", (0.0, 1.0), 200, np.random.default_rng(5))
    a = gof.fit_and_test(x, n_boot=29, seed=np.random.SeedSequence(7))
    b = gof.fit_and_test(x, n_boot=29, seed=np.random.SeedSequence(7))
    assert a == b


@pytest.mark.slow
@pytest.mark.parametrize("family,params", [("gev", (0.1, 0.0, 1.0)), ("normal", (0.0, 1.0))])
def test_bootstrap_pvalues_are_calibrated_under_the_null(family, params):
    """Under the null the K-S and A-D tests reject 5 % of samples at the 5 % level.

    R = 300 samples of n = 60 from the fitted family, each tested with 99 bootstrap refits. The
    number of rejections is Binomial(300, 0.05) (mean 15, SD 3.8) if the p-values are valid;
    [4, 28] holds it with probability 0.998. The naive p-value (scipy's K-S table with the
    parameters treated as known) is far too conservative, which the last assertion shows.
    """
    rng = np.random.default_rng(2024)
    r_samples, n, n_boot = 300, 60, 99
    rej_ks = rej_ad = rej_naive = 0
    for _ in range(r_samples):
        x = marginals.sample(family, params, n, rng)
        fitted = marginals.fit_params(family, x)
        res = gof.bootstrap_pvalues(family, fitted, x, n_boot, rng)
        rej_ks += res["ks_p"] <= 0.05
        rej_ad += res["ad_p"] <= 0.05
        rej_naive += sps.kstwo.sf(res["ks"], n) <= 0.05
    assert 4 <= rej_ks <= 28, f"K-S rejected {rej_ks}/300 (expected ~15)"
    assert 4 <= rej_ad <= 28, f"A-D rejected {rej_ad}/300 (expected ~15)"
    assert rej_naive <= 3, f"naive K-S rejected {rej_naive}/300; expected almost none"


@pytest.mark.slow
def test_anderson_darling_p_value_is_calibrated_for_a_heavy_gev_tail():
    """A GEV with xi = 0.4 (heavy tail): 1000 samples of n = 100, 99 refitted replicates each.

    Rejections at 5 % are Binomial(1000, 0.05) if the p-values are valid (mean 50, SD 6.9);
    [30, 70] holds them with probability 0.995, and a liberal test rejecting 7.8 % (78
    expected) falls outside with probability about 0.87.
    """
    rng = np.random.default_rng(11)
    rej_ad = failed = 0
    for _ in range(1000):
        x = marginals.sample("gev", (0.4, 0.0, 1.0), 100, rng)
        res = gof.bootstrap_pvalues("gev", marginals.fit_params("gev", x), x, 99, rng)
        rej_ad += res["ad_p"] <= 0.05
        failed += res["n_boot_failed"]
    assert 30 <= rej_ad <= 70, f"A-D rejected {rej_ad}/1000 at 5 % (expected ~50)"
    assert failed == 0
