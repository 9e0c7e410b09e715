"""Model selection repeated on each bootstrap resample (icerisk.stats.selection)."""

import numpy as np
import pytest
from scipy import stats as sps

from icerisk.stats import copulas, marginals, selection


def test_resamples_reselect_the_marginal_family():
    """A GEV with xi = +0.1 is close to a Gumbel at n = 300: resamples must not all agree.

    With the family held fixed (the old bootstrap) every resample has the same family; here
    each resample's choice is its own lowest AIC, checked against a direct per-row AIC.
    """
    rng = np.random.default_rng(7)
    x = marginals.sample("gev", (0.1, 0.8, 0.05), 300, rng)
    xb = x[rng.integers(0, x.size, (60, x.size))]
    families = ["gev", "gumbel", "lognormal", "weibull", "normal"]
    f, pick, failed = selection.select_marginals(xb, families, 1.0,
                                                 gev_start=marginals.fit_gev(x))
    assert not failed.any() and len(set(pick)) >= 2, np.bincount(pick)
    for b in (0, 17, 59):  # the choice and the cdf of a row, recomputed row by row
        aic = [2 * marginals.n_params(fam) - 2 * marginals.loglik(
            fam, marginals.fit_params(fam, xb[b]), xb[b]) for fam in families]
        j = int(np.argmin(aic))
        assert pick[b] == j
        p = marginals.fit_params(families[j], xb[b])
        np.testing.assert_allclose(f[b], marginals.cdf(families[j], p, [1.0])[0], rtol=1e-5)


#: scipy's log-density of each family, in icerisk.stats.marginals' parameters (genextreme's
#: c = -xi; lognormal: s = sigma_log, scale = exp(mu_log); weibull: c = shape)
SCIPY_LOGPDF = {
    "gev": lambda p, x: sps.genextreme.logpdf(x, -p[0], p[1], p[2]),
    "gumbel": lambda p, x: sps.gumbel_r.logpdf(x, p[0], p[1]),
    "normal": lambda p, x: sps.norm.logpdf(x, p[0], p[1]),
    "lognormal": lambda p, x: sps.lognorm.logpdf(x, p[1], scale=np.exp(p[0])),
    "weibull": lambda p, x: sps.weibull_min.logpdf(x, p[0], scale=p[1]),
}


def test_every_resample_picks_the_lowest_aic_by_scipys_densities():
    """On 200 resamples the pick of each row is the argmin of AIC = 2k - 2 log L, with log L
    summed from scipy's densities at the fitted parameters and k the family's parameter count:
    a wrong penalty (3k) or likelihood weight (3 log L) moves the pick of the rows whose GEV
    and Gumbel AIC differ by less than one parameter's penalty."""
    rng = np.random.default_rng(7)
    x = marginals.sample("gev", (0.1, 0.8, 0.05), 300, rng)
    xb = x[rng.integers(0, x.size, (200, x.size))]
    families = list(SCIPY_LOGPDF)
    _, pick, failed = selection.select_marginals(xb, families, 1.0,
                                                 gev_start=marginals.fit_gev(x))
    aic = np.array([2 * len(marginals.PARAM_NAMES[fam]) - 2 * np.array(
        [SCIPY_LOGPDF[fam](marginals.fit_params(fam, row), row).sum() for row in xb])
        for fam in families])
    assert not failed.any()
    # the fits are the same in both; the densities agree to 1e-12 relative, far below the
    # AIC gaps that decide a pick (rows within 1e-6 of a tie are left out)
    decided = np.sort(aic, axis=0)[1] - np.min(aic, axis=0) > 1e-6
    assert decided.sum() > 190
    np.testing.assert_array_equal(pick[decided], np.argmin(aic, axis=0)[decided])


def test_a_family_whose_fit_is_nan_loses_to_one_that_fits(monkeypatch):
    """A Gumbel fit that fails (NaN parameters) on one resample, listed before the normal: that
    resample takes the normal and its cdf at the limit stays finite (a NaN AIC must not be
    compared, as numpy's argmin would pick it)."""
    rng = np.random.default_rng(8)
    xb = rng.normal(5.0, 1.0, (3, 100))
    real = marginals.fit_params

    def failing(family, x, start=None):
        p = real(family, x, start)
        if family == "gumbel":
            p[1] = np.nan
        return p

    monkeypatch.setattr(selection.marginals, "fit_params", failing)
    f, pick, failed = selection.select_marginals(xb, ["gumbel", "normal"], 6.0)
    assert not failed.any() and pick[1] == 1 and np.isfinite(f).all()
    p = real("normal", xb[1])
    assert f[1] == pytest.approx(sps.norm.cdf(6.0, p[0], p[1]), rel=1e-9)


def test_a_family_whose_fit_fails_is_not_selected():
    rng = np.random.default_rng(8)
    xb = rng.normal(5.0, 1.0, (4, 100))
    xb[2, :] = np.nan  # a resample with no finite fit at all
    f, pick, failed = selection.select_marginals(xb, ["normal", "gumbel"], 6.0)
    assert failed.tolist() == [False, False, True, False] and np.isnan(f[2])
    assert np.all(np.isfinite(f[[0, 1, 3]]))


@pytest.mark.parametrize("family,rotation,theta", [
    ("gumbel", 0, 1.6), ("clayton", 90, 1.5), ("frank", 0, -4.0), ("joe", 180, 1.8)])
def test_sign_compatible_selection_equals_selection_among_all_models(family, rotation, theta):
    """Leaving out the models of the wrong sign of dependence changes no choice."""
    uv = copulas.Copula(family, rotation, theta).sample(400, np.random.default_rng(9))
    u, v = copulas.pseudo_observations(uv[:, 0]), copulas.pseudo_observations(uv[:, 1])
    full = copulas.fit_distinct(u, v)[0]
    chosen = selection.select_copula(u, v)
    assert (chosen.family, chosen.rotation) == (full.family, full.rotation)
    assert abs(chosen.theta - full.theta) < 1e-5 * max(1.0, abs(full.theta))


def test_distinct_models_lose_nothing_of_the_rotations():
    """Frank and Gaussian rotations are reparametrisations: their best fits equal rotation 0."""
    uv = copulas.Copula("frank", 0, -3.0).sample(300, np.random.default_rng(10))
    u, v = copulas.pseudo_observations(uv[:, 0]), copulas.pseudo_observations(uv[:, 1])
    every = {(f.family, f.rotation): f for f in copulas.fit_all(u, v)}
    distinct = {(f.family, f.rotation): f for f in copulas.fit_distinct(u, v)}
    assert len(distinct) == 14 and set(distinct) <= set(every)
    for fam in ("frank", "gaussian"):
        best = max(every[(fam, r)].loglik for r in copulas.ROTATIONS)
        assert abs(distinct[(fam, 0)].loglik - best) < 1e-6
