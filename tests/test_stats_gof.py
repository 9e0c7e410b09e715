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


def test_chi2_bins_floor_of_five_cells_and_five_expected_per_cell():
    # by hand: n = 10: Moore's 2 x 10^0.4 = 5.02 -> 5, capped at n // 5 = 2, floored at 5 cells;
    # n = 30: 2 x 30^0.4 = 7.80 -> 8 cells, capped at 30 // 5 = 6 (5 expected per cell);
    # n = 60: 2 x 60^0.4 = 10.3 -> 10, below 60 // 5 = 12
    assert [gof.chi2_bins(n) for n in (10, 30, 60)] == [5, 6, 10]


def test_chi2_test_needs_one_degree_of_freedom():
    rng = np.random.default_rng(12)
    u = rng.random(400)
    # 4 cells, 2 fitted parameters: dof = 1, the smallest accepted; scipy's chisquare with
    # ddof = 2 is the reference (1e-10: one sum of 4 squares in either)
    stat, k, dof, p = gof.chi2_test(u, n_fitted=2, bins=4)
    ref = sps.chisquare(np.bincount(np.floor(u * 4).astype(int), minlength=4), ddof=2)
    assert (k, dof) == (4, 1)
    assert abs(stat - ref.statistic) < 1e-10 and abs(p - ref.pvalue) < 1e-12
    with pytest.raises(ValueError, match="^chi-square with 3 cells and 2 fitted parameters "
                                         "has no dof$"):
        gof.chi2_test(u, n_fitted=2, bins=3)


def test_chi2_test_puts_a_cdf_of_one_in_the_last_cell():
    # u = 1 (a value at or above the fitted law's upper end) belongs to the last cell [0.8, 1]:
    # counts by hand 1, 1, 0, 0, 3 against 1 expected per cell
    stat, k, dof, _ = gof.chi2_test([0.1, 0.3, 0.9, 1.0, 1.0], n_fitted=0, bins=5)
    assert (k, dof) == (5, 4)
    assert stat == pytest.approx((0 + 0 + 1 + 1 + 4) / 1.0, abs=1e-12)


def test_ad_statistic_is_finite_at_a_cdf_of_exactly_zero_or_one():
    # A fitted cdf of exactly 0 or 1 (a value outside the fitted support) must not turn the
    # statistic into inf or NaN: the cdf is clipped to the open interval (0, 1) first.
    u = np.linspace(0.05, 0.95, 19)
    for edge in ([0.0], [1.0], [0.0, 1.0]):
        value = gof.ad_statistic(np.concatenate([u, edge]))
        assert np.isfinite(value) and value > gof.ad_statistic(u)


def test_fit_and_test_record_of_the_normal_family_matches_scipy():
    rng = np.random.default_rng(13)
    x = rng.normal(2.0, 0.5, 200)
    (rec,) = gof.fit_and_test(x, n_boot=19, seed=3, families=("normal",))
    mu, sd = x.mean(), x.std()  # the normal MLE in closed form (ddof = 0)
    law = sps.norm(mu, sd)
    ll = law.logpdf(x).sum()
    # 1e-9: the same sums in another order; 2 parameters, n = 200
    assert rec["params"] == pytest.approx({"mu": mu, "sigma": sd}, rel=1e-12)
    assert rec["loglik"] == pytest.approx(ll, abs=1e-9)
    assert rec["aic"] == pytest.approx(2 * 2 - 2 * ll, abs=1e-9)
    assert rec["bic"] == pytest.approx(2 * np.log(200) - 2 * ll, abs=1e-9)
    assert rec["ks"] == pytest.approx(sps.kstest(x, law.cdf).statistic, abs=1e-14)
    f = np.sort(law.cdf(x))  # A^2 by its textbook formula (Stephens 1974)
    i = np.arange(1, 201)
    ad = -200 - np.mean((2 * i - 1) * (np.log(f) + np.log(1 - f[::-1])))
    assert rec["ad"] == pytest.approx(ad, rel=1e-10)
    # Moore's rule: 2 x 200^0.4 = 16.7 -> 17 cells, 17 - 1 - 2 = 14 dof; scipy's chisquare
    counts = np.bincount(np.floor(law.cdf(x) * 17).astype(int), minlength=17)
    ref = sps.chisquare(counts, ddof=2)
    assert (rec["chi2_bins"], rec["chi2_dof"]) == (17, 14)
    assert rec["chi2"] == pytest.approx(ref.statistic, abs=1e-10)
    assert rec["chi2_p"] == pytest.approx(ref.pvalue, abs=1e-12)
    # The bootstrap done again by hand from the same stream (the family's child of the seed):
    # 19 samples drawn by inversion with scipy's quantile, refitted in closed form, tested
    # with scipy's K-S and the textbook A^2; p = (1 + #{T_b >= T}) / 20 (exact counts)
    rng_b = np.random.default_rng(np.random.SeedSequence(3).spawn(1)[0])
    xb = sps.norm.ppf(rng_b.random((19, 200)), mu, sd)
    ks_b, ad_b = [], []
    for row in xb:
        law_b = sps.norm(row.mean(), row.std())
        ks_b.append(sps.kstest(row, law_b.cdf).statistic)
        fb = np.sort(law_b.cdf(row))
        ad_b.append(-200 - np.mean((2 * i - 1) * (np.log(fb) + np.log(1 - fb[::-1]))))
    assert rec["ks_p"] == (1 + np.sum(np.array(ks_b) >= rec["ks"])) / 20
    assert rec["ad_p"] == (1 + np.sum(np.array(ad_b) >= rec["ad"])) / 20
    assert rec["n_boot"] == 19 and rec["n_boot_failed"] == 0 and rec["rank"] == 1
    assert rec["applicable"] and rec["reason"] == "" and rec["family"] == "normal"


def test_fit_and_test_default_bootstrap_size_gives_p_on_a_grid_of_1_over_500():
    x = np.random.default_rng(14).normal(0.0, 1.0, 50)
    (rec,) = gof.fit_and_test(x, seed=1, families=("normal",))
    assert rec["n_boot"] == 499 and rec["n_boot_failed"] == 0
    for key in ("ks_p", "ad_p"):
        assert rec[key] * 500 == pytest.approx(round(rec[key] * 500), abs=1e-9)


def test_ranks_follow_aic_and_best_returns_rank_one():
    rng = np.random.default_rng(15)
    x = marginals.sample("gumbel", (5.0, 1.0), 300, rng)
    recs = gof.fit_and_test(x, n_boot=9, seed=2)
    applicable = [r for r in recs if r["applicable"]]
    by_aic = sorted(applicable, key=lambda r: r["aic"])
    assert [r["rank"] for r in by_aic] == list(range(1, len(applicable) + 1))
    assert gof.best(recs) is by_aic[0]
    with pytest.raises(ValueError, match="^no applicable marginal family$"):
        gof.best([r for r in recs if r["rank"] != 1])


def test_positive_support_families_need_every_value_above_zero():
    rng = np.random.default_rng(16)
    small = rng.uniform(0.1, 0.9, 100)  # positive values below 1: every family applies
    recs = {r["family"]: r for r in gof.fit_and_test(small, n_boot=9, seed=4)}
    assert all(r["applicable"] for r in recs.values())
    with_zero = np.concatenate([small, [0.0]])  # one zero: not strictly positive
    recs = {r["family"]: r for r in gof.fit_and_test(with_zero, n_boot=9, seed=4)}
    for fam in ("lognormal", "weibull", "exponential"):
        assert recs[fam] == {"family": fam, "applicable": False, "rank": None,
                             "reason": f"{fam} needs a strictly positive variable; min is 0"}
    assert recs["normal"]["applicable"] and recs["gev"]["applicable"]


def test_a_failed_fit_is_recorded_and_the_next_family_still_fitted():
    # A constant sample: the normal fit has sigma = 0 and no finite likelihood; the
    # exponential fit is scale = 2 with log-likelihood -n (log 2 + 1) (by hand)
    x = np.full(40, 2.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        normal, expo = gof.fit_and_test(x, n_boot=9, seed=5, families=("normal", "exponential"))
    assert normal == {"family": "normal", "applicable": False, "rank": None,
                      "reason": "maximum-likelihood fit failed"}
    assert expo["applicable"] and expo["rank"] == 1
    assert expo["loglik"] == pytest.approx(-40 * (np.log(2.0) + 1.0), abs=1e-10)
