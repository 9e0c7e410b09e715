"""Known-truth tests of the six marginal families (icerisk.stats.marginals).

Each recovery tolerance is a multiple of the estimator's asymptotic standard error (SE) at the
sample size used, so a correct MLE fails with probability < 1e-4 per parameter (4 SE, normal
approximation); the SEs come from the Fisher information of each family (closed forms cited
inline, or the numerical Hessian of scipy's independent log-density for the GEV).
"""

from decimal import Decimal, getcontext

import numpy as np
import pytest
from scipy import stats as sps

from icerisk.stats import marginals

N = 4000
Z = 4.0  # standard errors allowed: two-sided normal tail 6e-5


def _check(name, est, true, se):
    err = abs(est - true)
    assert err < Z * se, f"{name}: estimate {est:.6g}, truth {true:.6g}, error {err:.3g} > {Z} SE"


def _scipy_gev_se(x, xi, mu, sigma):
    """SE of (xi, mu, sigma) from the observed information of scipy's genextreme log-density."""
    theta = np.array([xi, mu, sigma])

    def ll(t):
        return sps.genextreme.logpdf(x, -t[0], t[1], t[2]).sum()

    h = np.array([1e-4, 1e-4 * sigma, 1e-4 * sigma])
    hess = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            ei, ej = np.eye(3)[i] * h[i], np.eye(3)[j] * h[j]
            hess[i, j] = (ll(theta + ei + ej) - ll(theta + ei - ej) - ll(theta - ei + ej)
                          + ll(theta - ei - ej)) / (4 * h[i] * h[j])
    return np.sqrt(np.diag(np.linalg.inv(-hess)))


@pytest.mark.parametrize("xi", [-0.25, 0.0, 0.2])
def test_gev_recovers_truth_and_matches_scipy(xi):
    rng = np.random.default_rng(11)
    mu, sigma = 1.2, 0.08
    x = sps.genextreme.rvs(-xi, loc=mu, scale=sigma, size=N, random_state=rng)
    est = marginals.fit_params("gev", x)
    se = _scipy_gev_se(x, xi, mu, sigma)
    for name, e, t, s in zip(("xi", "mu", "sigma"), est, (xi, mu, sigma), se, strict=True):
        _check(name, e, t, s)
    # Second implementation: scipy's own MLE. Ours must reach at least its likelihood
    # (1e-6 absolute: both optimisers stop on relative tolerances of about 1e-9 * |loglik|).
    c, loc, scale = sps.genextreme.fit(x)
    ll_scipy = sps.genextreme.logpdf(x, c, loc, scale).sum()
    ll_ours = sps.genextreme.logpdf(x, -est[0], est[1], est[2]).sum()
    assert ll_ours >= ll_scipy - 1e-6, f"loglik {ll_ours} below scipy's {ll_scipy}"


def test_gev_batch_fit_equals_row_fits():
    rng = np.random.default_rng(5)
    xb = marginals.sample("gev", [0.1, 0.0, 1.0], 500, rng, n_rep=4)
    batch = marginals.fit_params("gev", xb)
    rows = np.array([marginals.fit_params("gev", row) for row in xb])
    # same algorithm and starts per row; differences come only from stopping tolerances
    np.testing.assert_allclose(batch, rows, rtol=0, atol=1e-6)


def test_lmoment_start_is_close_to_truth():
    rng = np.random.default_rng(2)
    x = sps.genextreme.rvs(-0.1, loc=10.0, scale=2.0, size=20000, random_state=rng)
    xi, mu, sigma = marginals.gev_lmoment_start(x)
    # L-moment estimators have SEs within ~20 % of the MLE's (Hosking et al. 1985, Table 3):
    # at n = 20000 the MLE SEs are about 0.006 (xi), 0.017 (mu), 0.012 (sigma).
    assert abs(xi - 0.1) < 0.03 and abs(mu - 10.0) < 0.08 and abs(sigma - 2.0) < 0.06


def test_gev_with_xi_to_zero_equals_gumbel():
    x = np.linspace(-3.0, 8.0, 200)
    gum = (0.5, 1.3)
    for xi in (0.0, 1e-9, -1e-9):
        gev = (xi, *gum)
        # identical formulas up to O(xi): 1e-12 leaves room for rounding only
        np.testing.assert_allclose(marginals.cdf("gev", gev, x), marginals.cdf("gumbel", gum, x),
                                   atol=1e-12)
        np.testing.assert_allclose(marginals.logpdf("gev", gev, x),
                                   marginals.logpdf("gumbel", gum, x), atol=1e-9)
    u = np.linspace(0.001, 0.999, 99)
    np.testing.assert_allclose(marginals.ppf("gev", (0.0, *gum), u),
                               marginals.ppf("gumbel", gum, u), atol=1e-12)
    # continuity: at xi = 1e-4 the cdf differs from Gumbel's by O(xi z^2) only
    diff = np.abs(marginals.cdf("gev", (1e-4, *gum), x) - marginals.cdf("gumbel", gum, x))
    assert diff.max() < 1e-3
    # A GEV fitted to a Gumbel sample nests the Gumbel: likelihood at least as high, xi near 0.
    rng = np.random.default_rng(8)
    y = rng.gumbel(0.5, 1.3, N)
    p_gev, p_gum = marginals.fit_params("gev", y), marginals.fit_params("gumbel", y)
    assert marginals.loglik("gev", p_gev, y) >= marginals.loglik("gumbel", p_gum, y) - 1e-8
    # SE(xi) at xi = 0 is 0.69 / sqrt(n) (inverse observed information of scipy's GEV
    # log-density on 1e5 Gumbel values, computed with _scipy_gev_se)
    assert abs(p_gev[0]) < Z * 0.69 / np.sqrt(N)


def test_normal_lognormal_exponential_recover_truth():
    rng = np.random.default_rng(3)
    mu, sd = 5.0, 0.7
    m, s = marginals.fit_params("normal", rng.normal(mu, sd, N))
    _check("normal mu", m, mu, sd / np.sqrt(N))  # SE = sigma / sqrt(n)
    _check("normal sigma", s, sd, sd / np.sqrt(2 * N))  # SE = sigma / sqrt(2 n)
    ml, sl = marginals.fit_params("lognormal", rng.lognormal(0.3, 0.2, N))
    _check("lognormal mu_log", ml, 0.3, 0.2 / np.sqrt(N))
    _check("lognormal sigma_log", sl, 0.2, 0.2 / np.sqrt(2 * N))
    (scale,) = marginals.fit_params("exponential", rng.exponential(2.5, N))
    _check("exponential scale", scale, 2.5, 2.5 / np.sqrt(N))  # SE = scale / sqrt(n)


def test_weibull_and_gumbel_recover_truth_and_match_scipy():
    rng = np.random.default_rng(4)
    k, lam = 3.5, 1.1
    x = lam * rng.weibull(k, N)
    k_hat, lam_hat = marginals.fit_params("weibull", x)
    # Weibull MLE: var(k) = 0.608 k^2 / n, var(lambda) = 1.109 lambda^2 / (k^2 n)
    _check("weibull shape", k_hat, k, np.sqrt(0.608 / N) * k)
    _check("weibull scale", lam_hat, lam, np.sqrt(1.109 / N) * lam / k)
    c, _, sc = sps.weibull_min.fit(x, floc=0)
    np.testing.assert_allclose([k_hat, lam_hat], [c, sc], rtol=1e-4)  # scipy's optimiser tol
    mu, sigma = 2.0, 0.4
    y = rng.gumbel(mu, sigma, N)
    m, s = marginals.fit_params("gumbel", y)
    # Gumbel MLE: var(mu) = 1.1087 sigma^2 / n, var(sigma) = 0.6079 sigma^2 / n
    _check("gumbel mu", m, mu, np.sqrt(1.1087 / N) * sigma)
    _check("gumbel sigma", s, sigma, np.sqrt(0.6079 / N) * sigma)
    np.testing.assert_allclose([m, s], sps.gumbel_r.fit(y), rtol=1e-5)


@pytest.mark.parametrize("family,params,frozen", [
    ("gev", (0.2, 1.0, 0.5), sps.genextreme(-0.2, 1.0, 0.5)),
    ("gev", (-0.3, 1.0, 0.5), sps.genextreme(0.3, 1.0, 0.5)),
    ("normal", (1.0, 0.5), sps.norm(1.0, 0.5)),
    ("lognormal", (0.1, 0.3), sps.lognorm(0.3, scale=np.exp(0.1))),
    ("weibull", (2.5, 1.2), sps.weibull_min(2.5, scale=1.2)),
    ("exponential", (0.8,), sps.expon(scale=0.8)),
    ("gumbel", (1.0, 0.5), sps.gumbel_r(1.0, 0.5)),
])
def test_distribution_functions_match_scipy(family, params, frozen):
    x = np.linspace(-1.0, 4.0, 301)
    np.testing.assert_allclose(marginals.cdf(family, params, x), frozen.cdf(x), atol=1e-13)
    np.testing.assert_allclose(marginals.logpdf(family, params, x), frozen.logpdf(x),
                               rtol=1e-10, atol=1e-12)
    u = np.linspace(0.01, 0.99, 50)
    np.testing.assert_allclose(marginals.ppf(family, params, u), frozen.ppf(u), rtol=1e-10)


def test_bad_family_and_support_errors():
    with pytest.raises(ValueError, match="unknown marginal family 'frechet'"):
        marginals.fit_params("frechet", np.ones(40))
    with pytest.raises(ValueError, match="weibull family needs strictly positive"):
        marginals.fit_params("weibull", np.linspace(-1, 1, 40))


def _gev_50_digits(xi, mu, sigma, x):
    """GEV cdf and log-density at one point in 50-digit decimal arithmetic (no series)."""
    getcontext().prec = 50
    xi_d, z = Decimal(xi), (Decimal(x) - Decimal(mu)) / Decimal(sigma)
    y = (1 + xi_d * z).ln() / xi_d
    return float((-(-y).exp()).exp()), float(-Decimal(sigma).ln() - (1 + xi_d) * y - (-y).exp())


def _gev_ppf_50_digits(xi, mu, sigma, u):
    getcontext().prec = 50
    xi_d, a = Decimal(xi), -(-(Decimal(u).ln())).ln()
    return float(Decimal(mu) + Decimal(sigma) * ((xi_d * a).exp() - 1) / xi_d)


@pytest.mark.parametrize("xi", [1e-9, -1e-9, 5e-7, -5e-7])
def test_gev_series_near_xi_zero_matches_exact_decimal_arithmetic(xi):
    # |xi| < 1e-6 takes the series log1p(xi z) / xi = z - xi z^2 / 2 + O(xi^2 z^3); the exact
    # formula in 50 digits is the reference. The dropped term is below 5e-7^2 x 6^3 / 3 = 2e-11
    # on this grid (|z| < 6), hence 1e-12 on the cdf (a probability; the Gumbel limit itself
    # is 2.4e-10 away at xi = 1e-9) and 1e-10 on the log-density and the quantile.
    mu, sigma = 0.5, 1.3
    x = np.linspace(-3.0, 8.0, 56)
    ref = np.array([_gev_50_digits(xi, mu, sigma, v) for v in x])
    np.testing.assert_allclose(marginals.cdf("gev", (xi, mu, sigma), x), ref[:, 0],
                               rtol=0, atol=1e-12)
    np.testing.assert_allclose(marginals.logpdf("gev", (xi, mu, sigma), x), ref[:, 1],
                               rtol=0, atol=1e-10)
    u = np.linspace(0.001, 0.999, 37)
    q_ref = [_gev_ppf_50_digits(xi, mu, sigma, p) for p in u]
    np.testing.assert_allclose(marginals.ppf("gev", (xi, mu, sigma), u), q_ref, rtol=0,
                               atol=1e-10)


def test_gev_batch_mixing_a_near_zero_and_an_ordinary_xi_matches_scipy_row_by_row():
    # A batch of fits (bootstrap refits) can hold a row with |xi| < 1e-6 next to ordinary ones;
    # each row must be its own GEV. scipy's genextreme (c = -xi) is the reference (as in
    # test_distribution_functions_match_scipy; 1e-10 relative on the log-density and quantile).
    params = np.array([[1e-9, 0.5, 1.3], [0.2, 1.0, 0.5], [-0.3, 1.0, 0.5]])
    x = np.linspace(-1.0, 2.5, 71)  # inside every row's support
    cdf = marginals.cdf("gev", params, x)
    logpdf = marginals.logpdf("gev", params, x)
    u = np.linspace(0.01, 0.99, 25)
    q = marginals.ppf("gev", params, u)
    for row, (xi, mu, sigma) in enumerate(params):
        ref = sps.genextreme(-xi, mu, sigma)
        np.testing.assert_allclose(cdf[row], ref.cdf(x), rtol=0, atol=1e-13)
        np.testing.assert_allclose(logpdf[row], ref.logpdf(x), rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(q[row], ref.ppf(u), rtol=1e-10)


@pytest.mark.parametrize("xi,endpoint,cdf_there", [(0.5, -2.0, 0.0), (-0.5, 2.0, 1.0)])
def test_gev_at_the_end_of_its_support(xi, endpoint, cdf_there):
    # mu = 0, sigma = 1: the support ends at -1/xi, where 1 + xi z is exactly 0; scipy's
    # genextreme gives density 0 (log -inf) and cdf 0 at a lower end, 1 at an upper end
    ref = sps.genextreme(-xi)
    assert (ref.logpdf(endpoint), ref.cdf(endpoint)) == (-np.inf, cdf_there)
    x = np.array([endpoint, endpoint - 1.0, endpoint + 1.0])
    inside = np.isfinite(ref.logpdf(x))
    out = marginals.logpdf("gev", (xi, 0.0, 1.0), x)
    assert out[0] == -np.inf and np.all(out[~inside] == -np.inf)
    np.testing.assert_allclose(out[inside], ref.logpdf(x[inside]), rtol=1e-12)
    np.testing.assert_array_equal(marginals.cdf("gev", (xi, 0.0, 1.0), x), ref.cdf(x))


def test_messages_of_an_unknown_family_and_a_value_at_zero():
    with pytest.raises(ValueError, match="^unknown marginal family 'frechet'; allowed: gev, "
                                         "normal, lognormal, weibull, exponential, gumbel$"):
        marginals.check_family("frechet")
    positive_but_one = np.append(np.linspace(0.5, 2.0, 39), 0.0)  # zero is not > 0
    for family in ("lognormal", "weibull", "exponential"):
        with pytest.raises(ValueError, match=f"^the {family} family needs strictly positive "
                                             "values$"):
            marginals.fit_params(family, positive_but_one)


@pytest.mark.parametrize("family", ["gumbel", "weibull"])
def test_batch_fits_equal_row_fits_and_solve_the_likelihood_equations(family):
    """The resampling code fits (B, n) batches: each row equals its own fit (to the solvers'
    1e-12 stopping tolerance), and each fit is a stationary point of scipy's log-likelihood
    (central differences: relative gradient below 1e-6)."""
    rng = np.random.default_rng(13)
    xb = (1.1 * rng.weibull(3.5, (4, 400)) if family == "weibull"
          else rng.gumbel(2.0, 0.4, (4, 400)))
    batch = marginals.fit_params(family, xb)
    rows = np.array([marginals.fit_params(family, row) for row in xb])
    np.testing.assert_allclose(batch, rows, rtol=1e-10)
    frozen = {"weibull": lambda t, x: sps.weibull_min.logpdf(x, t[0], scale=t[1]),
              "gumbel": lambda t, x: sps.gumbel_r.logpdf(x, t[0], t[1])}[family]
    for theta, x in zip(batch, xb, strict=True):
        for j in range(2):
            h = 1e-6 * abs(theta[j])
            up, down = theta.copy(), theta.copy()
            up[j] += h
            down[j] -= h
            grad = (frozen(up, x).sum() - frozen(down, x).sum()) / (2 * h)
            assert abs(grad * theta[j]) < 1e-6 * x.size, (family, j, grad)
