"""The fits never crash on valid data, and one bad bootstrap resample never kills an analysis."""

import numpy as np
import pytest

from icerisk.stats import marginals, risk
from icerisk.stats.marginals import _solve


def test_batched_solve_survives_a_singular_row():
    rng = np.random.default_rng(0)
    a = rng.normal(size=(5, 3, 3)) + 3 * np.eye(3)
    a[2] = np.outer([1.0, 2.0, 3.0], [1.0, 2.0, 3.0])  # rank one: numpy.linalg.solve raises
    b = rng.normal(size=(5, 3, 1))
    out = _solve(a, b)
    assert np.all(np.isnan(out[2]))
    for i in (0, 1, 3, 4):  # the other rows equal their own solve to rounding
        np.testing.assert_allclose(out[i], np.linalg.solve(a[i], b[i]), rtol=1e-12)


def test_gev_fit_of_bounded_tails_never_raises_and_beats_the_truth():
    """About 2 % of n = 300 samples with xi = -0.3 used to raise ``LinAlgError: Singular matrix``.

    The seed gives 4 such samples among 200 (rows 31, 76, 160, 193), fitted as one batch as the
    bootstrap does. A maximum-likelihood fit is at least as likely as the true parameters, so
    each row's log-likelihood must reach that of the truth (a strict, independent floor).
    """
    truth = (-0.3, 1.0, 0.1)
    x = marginals.sample("gev", truth, 300, np.random.default_rng(0), n_rep=200)
    fitted = marginals.fit_gev(x)
    assert np.all(np.isfinite(fitted))
    ll_fit = marginals.loglik("gev", fitted, x)
    ll_true = marginals.loglik("gev", np.array(truth), x)
    assert np.all(ll_fit >= ll_true - 1e-6), np.flatnonzero(ll_fit < ll_true - 1e-6)


def test_gev_fit_of_a_near_constant_column_never_raises():
    x = np.full(300, 1.2)
    x[::7] += 1e-9  # spread 1e-9: valid, but the old start sat on the support boundary
    fitted = marginals.fit_gev(x)
    # the GEV nests the Gumbel law (xi = 0), one of its starts: it must be at least as likely
    assert marginals.loglik("gev", fitted, x) >= marginals.loglik("gumbel",
                                                                   marginals.fit_gumbel(x), x)


def test_one_failed_resample_is_counted_not_raised():
    rng = np.random.default_rng(1)
    y_v, y_a = rng.uniform(0.5, 1.1, 100), rng.uniform(0.5, 1.1, 100)
    calls = []

    def refit_v(yb):  # resample 3 has a marginal refit that failed (NaN)
        f = np.full(len(yb), 0.9)
        f[3] = np.nan
        return f

    def refit_copula(a, b):  # resample 5 has a copula refit that raises
        calls.append(1)
        if len(calls) == 5:
            raise ValueError("refit failed")
        return lambda u, v: u * v

    p_v, p_a, p_j = risk.bootstrap_risks(y_v, y_a, refit_v, lambda yb: np.full(len(yb), 0.8),
                                         refit_copula, 10, np.random.default_rng(2))
    assert np.isnan(p_v[3]) and np.isnan(p_j[3]) and np.isnan(p_j[5])
    assert np.sum(np.isnan(p_j)) == 2
    np.testing.assert_allclose(p_j[0], 1 - 0.9 * 0.8, rtol=1e-12)  # independence: 1 - F_v F_a
    rec = risk.model_risk_record(0.28, p_j)
    assert rec["n_boot"] == 8 and rec["n_boot_failed"] == 2


@pytest.mark.parametrize("xi", [-0.45, -0.2])
def test_gev_bootstrap_refits_of_bounded_tails_never_raise(xi):
    """The warm-started batch refit (as in the bootstrap) of many bounded-tail resamples."""
    rng = np.random.default_rng(3)
    x = marginals.sample("gev", (xi, 0.0, 1.0), 300, rng)
    start = marginals.fit_gev(x)
    xb = x[rng.integers(0, x.size, (300, x.size))]
    fitted = marginals.fit_gev(xb, start=start)
    ll_fit = marginals.loglik("gev", fitted, xb)
    # a refit from the full-sample parameters never ends below its own start
    assert np.all(ll_fit >= marginals.loglik("gev", start, xb) - 1e-6)
