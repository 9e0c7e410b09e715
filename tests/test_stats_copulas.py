"""Known-answer tests of icerisk.stats.copulas: closed forms, second implementations, truth."""

import math
import time

import numpy as np
import pytest
from scipy import special
from scipy import stats as sps
from statsmodels.distributions.copula.api import (
    ClaytonCopula,
    FrankCopula,
    GaussianCopula,
    GumbelCopula,
)

from icerisk.stats import copulas as cop

ROOT_ENTROPY = 20261214
STREAMS = ("recover", "sample", "select", "ties", "tau")


def _rng(name, index=0):
    """Generator of an independent, order-free stream: child (name, index) of one root seed."""
    seq = np.random.SeedSequence(ROOT_ENTROPY, spawn_key=(STREAMS.index(name), index))
    return np.random.default_rng(seq)


def _rect(c, a, b, cc, d):
    """P(a < U <= b, cc < V <= d) from the cdf."""
    return float(c.cdf(b, d) - c.cdf(a, d) - c.cdf(b, cc) + c.cdf(a, cc))


# --------------------------------------------------------------------------- closed forms


def _tau_by_integration(c):
    """tau = 1 - 4 int int C_u C_v du dv (equal to 4 E[C(U, V)] - 1 by parts).

    C_u and C_v by central differences of the cdf, integrated with a 400 x 400 Gauss-Legendre
    rule: the integrand is bounded by 1 and smooth inside the square.
    """
    x, w = np.polynomial.legendre.leggauss(400)
    x, w = (x + 1.0) / 2.0, w / 2.0
    uu, vv = np.meshgrid(x, x, indexing="ij")
    h = 1e-6
    c_u = (c.cdf(uu + h, vv) - c.cdf(uu - h, vv)) / (2.0 * h)
    c_v = (c.cdf(uu, vv + h) - c.cdf(uu, vv - h)) / (2.0 * h)
    return 1.0 - 4.0 * float(np.sum(w[:, None] * w[None, :] * c_u * c_v))


@pytest.mark.parametrize(
    ("family", "theta"),
    [("gaussian", 0.6), ("gaussian", -0.4), ("frank", 7.0), ("frank", -4.0), ("frank", 0.005),
     ("clayton", 3.0), ("clayton", 0.3), ("gumbel", 2.5), ("gumbel", 1.2), ("joe", 2.0),
     ("joe", 4.0), ("joe", 1.3)],
)
def test_kendall_tau_closed_form_matches_integrated_copula(family, theta):
    c = cop.Copula(family, 0, theta)
    numeric = _tau_by_integration(c)
    # Quadrature + difference error measured below 3e-7 on these parameters (the Gaussian
    # with a negative rho is the worst case); 1e-6 leaves a margin.
    err = abs(c.kendall_tau() - numeric)
    assert err < 1e-6, f"{family} theta={theta}: tau {c.kendall_tau()} vs {numeric} (err {err})"


def test_kendall_tau_known_values():
    # Independent closed forms: Joe tau = 1 + 2/(2 - theta) (psi(2) - psi(1 + 2/theta)),
    # theta = 2: 2 - pi^2/6; Frank with the Debye function by its series; Gaussian 2/pi asin.
    for theta in (1.5, 3.0, 7.0):
        psi = special.digamma(2.0) - special.digamma(1.0 + 2.0 / theta)
        ref = 1.0 + 2.0 / (2.0 - theta) * psi
        assert cop.Copula("joe", 0, theta).kendall_tau() == pytest.approx(ref, rel=1e-10)
    assert cop.Copula("joe", 0, 2.0).kendall_tau() == pytest.approx(2.0 - math.pi**2 / 6.0,
                                                                    rel=1e-10)
    assert cop.Copula("gaussian", 0, 0.5).kendall_tau() == pytest.approx(1.0 / 3.0, rel=1e-14)
    assert cop.Copula("clayton", 0, 2.0).kendall_tau() == pytest.approx(0.5, rel=1e-14)
    assert cop.Copula("gumbel", 0, 4.0).kendall_tau() == pytest.approx(0.75, rel=1e-14)
    # Frank is odd in theta (statsmodels 0.15 gets the negative side wrong by 2e-4).
    for theta in (0.5, 4.0, 30.0):
        pos = cop.Copula("frank", 0, theta).kendall_tau()
        assert cop.Copula("frank", 0, -theta).kendall_tau() == pytest.approx(-pos, rel=1e-14)
        assert pos == pytest.approx(FrankCopula(theta=theta).tau(), rel=1e-9)
    # the small-theta series used below |theta| = 0.01 equals the quadrature form there
    a = 0.0099999
    quadrature = 1.0 - 4.0 / a * (1.0 - cop._debye1(a))
    assert cop._frank_tau(a) == pytest.approx(quadrature, rel=1e-8)  # quad cancels ~1e-11


@pytest.mark.parametrize("family", cop.FAMILIES)
def test_theta_from_tau_inverts_tau(family):
    for tau in (0.1, 0.45, 0.8):
        theta = cop.theta_from_tau(family, tau)
        assert cop.Copula(family, 0, theta).kendall_tau() == pytest.approx(tau, abs=1e-9)
    lo, hi = cop.THETA_BOUNDS[family]
    assert cop.theta_from_tau(family, 0.9999) == hi
    if family in ("clayton", "gumbel", "joe"):  # negative tau: lower bound (independence)
        assert cop.theta_from_tau(family, -0.3) == lo


# --------------------------------------------------------------------------- second implementations


@pytest.mark.parametrize(
    ("family", "theta", "reference"),
    [("gaussian", 0.6, GaussianCopula(corr=0.6)), ("gaussian", -0.7, GaussianCopula(corr=-0.7)),
     ("frank", 4.0, FrankCopula(theta=4.0)), ("frank", -6.0, FrankCopula(theta=-6.0)),
     ("frank", 0.5, FrankCopula(theta=0.5)), ("frank", -0.5, FrankCopula(theta=-0.5)),
     ("clayton", 2.5, ClaytonCopula(theta=2.5)), ("gumbel", 1.8, GumbelCopula(theta=1.8))],
)
def test_pdf_and_cdf_match_statsmodels(family, theta, reference):
    uv = np.random.default_rng(11).uniform(0.02, 0.98, size=(200, 2))
    c = cop.Copula(family, 0, theta)
    # Both sides are closed forms in double precision: agreement to 1e-9 relative.
    np.testing.assert_allclose(c.pdf(uv[:, 0], uv[:, 1]), reference.pdf(uv), rtol=1e-9)
    np.testing.assert_allclose(c.cdf(uv[:, 0], uv[:, 1]), reference.cdf(uv), rtol=1e-9)


def test_gaussian_cdf_matches_scipy_including_median_lines():
    rho = 0.55
    pts = np.array([[0.5, 0.5], [0.5, 0.2], [0.9, 0.5], [0.1, 0.7], [0.3, 0.3], [0.95, 0.05]])
    ref = sps.multivariate_normal(mean=[0, 0], cov=[[1, rho], [rho, 1]])
    expected = [ref.cdf(special.ndtri(p)) for p in pts]
    got = cop.Copula("gaussian", 0, rho).cdf(pts[:, 0], pts[:, 1])
    # scipy's Genz integration is accurate to about 1e-8 absolute by default.
    np.testing.assert_allclose(got, expected, atol=1e-7)
    assert got[0] == pytest.approx(0.25 + math.asin(rho) / (2 * math.pi), rel=1e-14)


def _integrate_pdf(c, a, b, lo, hi, nodes=40):
    """int_a^b int_lo^hi c(u, v) dv du by a nodes x nodes Gauss-Legendre rule (smooth inside)."""
    x, w = np.polynomial.legendre.leggauss(nodes)
    xu, wu = a + (b - a) * (x + 1.0) / 2.0, (b - a) * w / 2.0
    xv, wv = lo + (hi - lo) * (x + 1.0) / 2.0, (hi - lo) * w / 2.0
    return float(np.sum(wu[:, None] * wv[None, :] * c.pdf(xu[:, None], xv[None, :])))


@pytest.mark.parametrize("family", cop.FAMILIES)
@pytest.mark.parametrize("rotation", cop.ROTATIONS)
def test_cdf_rectangles_equal_integrated_pdf(family, rotation):
    theta = cop.theta_from_tau(family, 0.4)
    c = cop.Copula(family, rotation, theta)
    # Rectangles inside the square, where every density is analytic: a 40-point rule is exact
    # to ~1e-13; with the exact edges C(u, 0) = 0, C(u, 1) = u these pin down the cdf.
    for a, b, lo, hi in ((0.05, 0.3, 0.1, 0.6), (0.2, 0.5, 0.3, 0.6), (0.6, 0.95, 0.55, 0.9),
                         (0.1, 0.9, 0.7, 0.98)):
        assert _rect(c, a, b, lo, hi) == pytest.approx(_integrate_pdf(c, a, b, lo, hi),
                                                       abs=1e-10)
    edge = np.array([0.0, 0.3, 0.8, 1.0])
    np.testing.assert_array_equal(c.cdf(edge, 1.0), edge)
    np.testing.assert_array_equal(c.cdf(1.0, edge), edge)
    np.testing.assert_array_equal(c.cdf(edge, 0.0), 0.0)
    np.testing.assert_array_equal(c.cdf(0.0, edge), 0.0)


def test_joe_pdf_is_the_mixed_derivative_of_its_cdf_and_stable_at_large_theta():
    # Joe is not in statsmodels: check c = d2C/du dv by central differences.
    c = cop.Copula("joe", 0, 3.0)
    h = 1e-4
    for u, v in ((0.2, 0.3), (0.7, 0.9), (0.95, 0.5)):
        mixed = (c.cdf(u + h, v + h) - c.cdf(u + h, v - h) - c.cdf(u - h, v + h)
                 + c.cdf(u - h, v - h)) / (4 * h * h)
        # O(h^2) truncation and 1e-16/h^2 rounding: about 1e-7 relative
        assert float(c.pdf(u, v)) == pytest.approx(float(mixed), rel=1e-5)
    # densities stay finite in logs where the naive forms under/overflow
    for family in cop.FAMILIES:
        hi = cop.THETA_BOUNDS[family][1]
        for rotation in cop.ROTATIONS:
            x = np.array([1e-12, 1e-6, 0.5, 1 - 1e-6, 1 - 1e-12])
            lp = cop.Copula(family, rotation, hi).logpdf(x[:, None], x[None, :])
            assert np.all(np.isfinite(lp)), (family, rotation)


# --------------------------------------------------------------------------- rotations and tails


def _corner_ratio(c, corner, t):
    """P(U and V both within t of the corner) / t: the tail coefficient of that corner."""
    cu, cv = corner
    a, b = (0.0, t) if cu == 0 else (1.0 - t, 1.0)
    lo, hi = (0.0, t) if cv == 0 else (1.0 - t, 1.0)
    return _rect(c, a, b, lo, hi) / t


BASE_TAIL = {  # corner of the rotation-0 tail and its coefficient at theta = 2
    "clayton": ((0, 0), 2.0 ** -0.5),
    "gumbel": ((1, 1), 2.0 - 2.0**0.5),
    "joe": ((1, 1), 2.0 - 2.0**0.5),
}
MOVE = {0: lambda a, b: (a, b), 90: lambda a, b: (1 - a, b),
        180: lambda a, b: (1 - a, 1 - b), 270: lambda a, b: (a, 1 - b)}


@pytest.mark.parametrize("family", sorted(BASE_TAIL))
@pytest.mark.parametrize("rotation", cop.ROTATIONS)
def test_rotation_moves_the_tail_and_flips_tau(family, rotation):
    c = cop.Copula(family, rotation, 2.0)
    corner, lam = BASE_TAIL[family]
    tail = MOVE[rotation](*corner)
    t = 1e-7
    # Clayton: exact ratio (2 - t^theta)^(-1/theta); Gumbel and Joe converge as O(t); the
    # cancellation near (1, 1) costs 1e-16 / t.
    assert _corner_ratio(c, tail, t) == pytest.approx(lam, abs=1e-5)
    for other in ((0, 0), (0, 1), (1, 0), (1, 1)):
        if other != tail:
            # no tail: the ratio tends to 0 like t^(2^(1/theta) - 1) (Gumbel, 1.3e-3 here) or
            # faster; the tail coefficients are >= 0.58
            assert _corner_ratio(c, other, t) < 1e-2, other
    sign = -1.0 if rotation in (90, 270) else 1.0
    assert c.kendall_tau() == pytest.approx(sign * cop.Copula(family, 0, 2.0).kendall_tau())


@pytest.mark.parametrize("family", ["gaussian", "frank"])
def test_radially_symmetric_rotations_are_reparametrisations(family):
    theta = cop.theta_from_tau(family, 0.4)
    u, v = np.meshgrid(np.linspace(0.05, 0.95, 7), np.linspace(0.05, 0.95, 7))
    c0 = cop.Copula(family, 0, theta)
    np.testing.assert_allclose(cop.Copula(family, 180, theta).cdf(u, v), c0.cdf(u, v),
                               atol=1e-14)
    neg = cop.Copula(family, 0, -theta)
    for rot in (90, 270):
        np.testing.assert_allclose(cop.Copula(family, rot, theta).pdf(u, v), neg.pdf(u, v),
                                   rtol=1e-12)


# --------------------------------------------------------------------------- sampling


@pytest.mark.parametrize("family", cop.FAMILIES)
@pytest.mark.parametrize("rotation", cop.ROTATIONS)
def test_samples_reproduce_cdf_and_tau(family, rotation):
    n = 20000
    c = cop.Copula(family, rotation, cop.theta_from_tau(family, 0.5))
    x = c.sample(n, _rng("sample", cop.FAMILIES.index(family) * 4 + rotation // 90))
    assert x.shape == (n, 2) and np.all((x > 0) & (x < 1))
    g = np.array([0.1, 0.3, 0.5, 0.7, 0.9])
    for a in g:
        for b in g:
            model = float(c.cdf(a, b))
            emp = np.mean((x[:, 0] <= a) & (x[:, 1] <= b))
            se = math.sqrt(model * (1.0 - model) / n)  # binomial standard error
            assert abs(emp - model) < 4.5 * se, (a, b, emp, model)
    # margins uniform: Kolmogorov-Smirnov at the 1e-4 level
    assert sps.kstest(x[:, 0], "uniform").pvalue > 1e-4
    assert sps.kstest(x[:, 1], "uniform").pvalue > 1e-4
    tau_hat = sps.kendalltau(x[:, 0], x[:, 1]).statistic
    tau = c.kendall_tau()
    # var(tau_hat) <= 2 (1 - tau^2) / n (Kendall & Gibbons); 4 of those standard errors
    assert abs(tau_hat - tau) < 4.0 * math.sqrt(2.0 * (1.0 - tau**2) / n), (tau_hat, tau)


@pytest.mark.parametrize("family", ["gaussian", "frank"])
@pytest.mark.parametrize("tau", [0.2, -0.35])
def test_samples_reproduce_tau_away_from_one_half(family, tau):
    """At tau = 0.5 the Gaussian's rho = sin(pi / 4) equals sqrt(1 - rho^2), so a sampler that
    pairs the wrong normal with the mixture passes the test above; here it gives tau 0.80
    (at 0.2) instead of the model's."""
    n = 20000
    c = cop.Copula(family, 0, cop.theta_from_tau(family, tau))
    x = c.sample(n, _rng("tau", 2 * (tau < 0) + (family == "frank")))
    tau_hat = sps.kendalltau(x[:, 0], x[:, 1]).statistic
    # 4 standard errors of Kendall's tau, as above
    assert abs(tau_hat - tau) < 4.0 * math.sqrt(2.0 * (1.0 - tau**2) / n), (tau_hat, tau)


def test_sampling_is_reproducible_from_the_generator():
    c = cop.Copula("joe", 90, 2.5)
    a = c.sample(50, np.random.default_rng(5))
    b = c.sample(50, np.random.default_rng(5))
    np.testing.assert_array_equal(a, b)


# --------------------------------------------------------------------------- fits


def _observed_se(u, v, f):
    """Standard error from the observed information of the pseudo-log-likelihood."""
    h = 1e-4 * max(1.0, abs(f.theta))

    def ll(t):
        return float(np.sum(cop.Copula(f.family, f.rotation, t).logpdf(u, v)))

    return 1.0 / math.sqrt(-(ll(f.theta + h) - 2.0 * ll(f.theta) + ll(f.theta - h)) / h**2)


def _reference_loglik(family, rotation, theta, u, v):
    """Pseudo-log-likelihood from statsmodels' copula densities (Joe's from Joe 1997, eq. 5.2,
    by hand), rotated by the module's convention: densities c(1-u, v), c(1-u, 1-v), c(u, 1-v)."""
    from statsmodels.distributions.copula import api as smc

    u, v = {0: (u, v), 90: (1 - u, v), 180: (1 - u, 1 - v), 270: (u, 1 - v)}[rotation]
    if family == "joe":
        a, b = (1 - u) ** theta, (1 - v) ** theta
        s = a + b - a * b
        log_c = ((1 / theta - 2) * np.log(s) + (theta - 1) * np.log((1 - u) * (1 - v))
                 + np.log(theta - 1 + s))
        return float(np.sum(log_c))
    model = {"gaussian": lambda t: smc.GaussianCopula(corr=t),
             "frank": smc.FrankCopula, "clayton": smc.ClaytonCopula,
             "gumbel": smc.GumbelCopula}[family](theta)
    return float(np.sum(model.logpdf(np.column_stack([u, v]))))


@pytest.mark.parametrize("family", cop.FAMILIES)
@pytest.mark.parametrize("rotation", cop.ROTATIONS)
def test_fit_recovers_theta(family, rotation):
    theta = cop.theta_from_tau(family, 0.5)
    truth = cop.Copula(family, rotation, theta)
    x = truth.sample(2000, _rng("recover", cop.FAMILIES.index(family) * 4 + rotation // 90))
    u = cop.pseudo_observations(x)
    f = cop.fit(u[:, 0], u[:, 1], family, rotation)
    # The rank-based MLE has a larger variance than the inverse observed information
    # (Genest, Ghoudi & Rivest 1995): over 150 replications at n = 2000, tau = 0.5 the ratio
    # empirical SD / observed SE was 1.04 (Frank) to 1.48 (Joe).  Tolerance: 4 x 1.6 x SE.
    se = _observed_se(u[:, 0], u[:, 1], f)
    err = abs(f.theta - theta)
    assert err < 4.0 * 1.6 * se, f"theta {f.theta} vs {theta}: error {err}, SE {se}"
    assert f.n == 2000 and f.rank == 0 and not f.at_bound
    # the log-likelihood from a second implementation of the density, and AIC / BIC by their
    # definitions (one parameter, n = 2000)
    reference = _reference_loglik(family, rotation, f.theta, u[:, 0], u[:, 1])
    assert f.loglik == pytest.approx(reference, rel=1e-9, abs=1e-9)
    assert f.aic == pytest.approx(2.0 - 2.0 * reference, rel=1e-9)
    assert f.bic == pytest.approx(math.log(2000) - 2.0 * reference, rel=1e-9)
    # the optimum: the log-likelihood is lower a little to either side
    for step in (-0.2 * se, 0.2 * se):
        t = f.theta + step
        assert np.sum(cop.Copula(family, rotation, t).logpdf(u[:, 0], u[:, 1])) < f.loglik


def test_fit_with_start_gives_the_same_optimum():
    x = cop.Copula("clayton", 180, 1.5).sample(1000, np.random.default_rng(3))
    u = cop.pseudo_observations(x)
    a = cop.fit(u[:, 0], u[:, 1], "clayton", 180)
    b = cop.fit(u[:, 0], u[:, 1], "clayton", 180, start=4.0)
    # Brent tolerance 1e-9 on the z scale: thetas agree far inside the SE (~0.06)
    assert b.theta == pytest.approx(a.theta, abs=1e-6)
    c = cop.fit(u[:, 0], u[:, 1], "clayton", 180, start=a.theta, gof=False)
    assert c.theta == pytest.approx(a.theta, abs=1e-6) and c.loglik == pytest.approx(a.loglik)
    assert math.isnan(c.chi2) and math.isnan(c.p)
    assert c.to_dict()["chi2"] is None and c.to_dict()["p"] is None


def test_pseudo_observations_are_ranks_over_n_plus_one():
    x = np.array([[3.0, 10.0], [1.0, 30.0], [2.0, 20.0], [2.0, 40.0]])
    expected = np.array([[4.0, 1.0], [1.0, 3.0], [2.5, 2.0], [2.5, 4.0]]) / 5.0
    np.testing.assert_array_equal(cop.pseudo_observations(x), expected)


# --------------------------------------------------------------------------- chi-square


def test_chi_square_statistic_by_independent_counting():
    c = cop.Copula("frank", 0, 3.0)  # bounded density: Gauss-Legendre cell integrals are exact
    x = cop.pseudo_observations(c.sample(600, np.random.default_rng(8)))
    stat, _, dof = cop.chi_square_gof(x[:, 0], x[:, 1], c, k=3)
    edges = np.linspace(0.0, 1.0, 4)
    obs, _, _ = np.histogram2d(x[:, 0], x[:, 1], bins=[edges, edges])
    expected = 600 * np.array([[_integrate_pdf(c, edges[i], edges[i + 1], edges[j], edges[j + 1])
                                for j in range(3)] for i in range(3)])
    assert expected.min() > cop.MIN_EXPECTED  # no merging in this set-up
    ref = float(np.sum((obs - expected) ** 2 / expected))
    assert stat == pytest.approx(ref, rel=1e-9)
    # the dof is below the 3 of a fixed-margin 3 x 3 table with one fitted parameter (the
    # p-value's law is tested against the contingency value in the next test)
    assert 0.5 < dof <= 3.0


def test_chi_square_dof_under_independence_is_the_contingency_value():
    # Independence, no merging: the rank-cell covariance is the fixed-margin projection, so the
    # Satterthwaite dof is exactly (k - 1)^2 - 1 (one fitted parameter).
    x = np.random.default_rng(9).random((3000, 2))
    u = cop.pseudo_observations(x)
    for k in (3, 5, 10):
        stat, p, dof = cop.chi_square_gof(u[:, 0], u[:, 1], cop.Copula("frank", 0, 1e-8), k=k)
        assert dof == pytest.approx((k - 1) ** 2 - 1, rel=1e-6)
        ref = sps.chi2.sf(stat, (k - 1) ** 2 - 1)
        assert p == pytest.approx(ref, rel=1e-4)


def test_merged_cells_have_enough_expected_count_and_stay_connected():
    c = cop.Copula("clayton", 0, 8.0)
    prob = cop._cell_probabilities(c, 10)
    labels = cop._merge_cells(300 * prob)
    for g in np.unique(labels):
        assert 300 * prob[labels == g].sum() >= cop.MIN_EXPECTED
    assert np.unique(labels).size < 100  # the corners off the diagonal had to be merged


# --------------------------------------------------------------------------- fit_all and ranking


def test_fit_all_ranks_by_aic_and_selects_the_truth():
    truths = [("clayton", 90), ("gumbel", 180), ("joe", 270), ("clayton", 0)]
    for idx, (family, rotation) in enumerate(truths):
        c = cop.Copula(family, rotation, cop.theta_from_tau(family, 0.5))
        u = cop.pseudo_observations(c.sample(3000, _rng("select", idx)))
        fits = cop.fit_all(u[:, 0], u[:, 1])
        assert [f.rank for f in fits] == list(range(1, 21))
        aic = np.array([f.aic for f in fits])
        assert np.all(np.diff(aic) >= -cop.AIC_TIE)
        assert (fits[0].family, fits[0].rotation) == (family, rotation)
        # rotations of the wrong sign end at the independence bound, below every right-sign fit
        sign = 1 if rotation in (0, 180) else -1
        wrong = [f for f in fits if f.family in ("clayton", "gumbel", "joe")
                 and (1 if f.rotation in (0, 180) else -1) != sign]
        # loglik at the bound: 0 for Gumbel/Joe (theta = 1 is independence); theta = 1e-6 times
        # the score sum (about -0.5 per pair here) for Clayton, so |loglik| < 1e-2 at n = 3000
        assert len(wrong) == 6 and all(f.at_bound and abs(f.loglik) < 1e-2 for f in wrong)
        assert min(f.rank for f in wrong) > max(f.rank for f in fits if f not in wrong)


def test_ties_of_equivalent_rotations_are_broken_in_documented_order():
    c = cop.Copula("gaussian", 0, 0.5)
    u = cop.pseudo_observations(c.sample(800, _rng("ties")))
    fits = cop.fit_all(u[:, 0], u[:, 1], families=("frank", "gaussian"))
    top = fits[:4]
    assert [(f.family, f.rotation) for f in top] == [("gaussian", r) for r in cop.ROTATIONS]
    assert top[0].theta == pytest.approx(-top[1].theta, abs=1e-4)
    assert max(f.aic for f in top) - min(f.aic for f in top) < cop.AIC_TIE


def test_fit_all_is_fast_and_to_dict_is_the_json_record():
    c = cop.Copula("gumbel", 180, 1.6)
    u = cop.pseudo_observations(c.sample(3000, np.random.default_rng(4)))
    t0 = time.perf_counter()
    fits = cop.fit_all(u[:, 0], u[:, 1])
    elapsed = time.perf_counter() - t0
    assert elapsed < 10.0, f"fit_all on 3000 pairs took {elapsed:.1f} s"  # measured ~0.5 s
    rec = fits[0].to_dict()
    assert list(rec) == ["family", "rotation", "theta", "loglik", "aic", "bic", "chi2", "p",
                         "rank", "at_bound"]
    assert rec["rank"] == 1 and isinstance(rec["theta"], float)


# --------------------------------------------------------------------------- bad input


def _good(n=100):
    return cop.pseudo_observations(np.random.default_rng(1).random((n, 2))).T


@pytest.mark.parametrize(
    ("mutate", "match"),
    [(lambda u, v: (np.r_[u[:-1], np.nan], v), r"'u' holds 1 non-finite"),
     (lambda u, v: (u, np.r_[v[:-1], 1.0]), r"'v' holds 1 value\(s\) outside the open interval"),
     (lambda u, v: (np.r_[u[:-1], -0.1], v), r"outside the open interval \(0, 1\)"),
     (lambda u, v: (u[:29], v[:29]), r"29 pairs given; a copula fit needs at least 30"),
     (lambda u, v: (u, v[:-1]), r"same length"),
     (lambda u, v: (np.full_like(u, 0.5), v), r"'u' is constant")],
)
def test_bad_samples_are_rejected_with_clear_errors(mutate, match):
    u, v = mutate(*_good())
    with pytest.raises(cop.CopulaInputError, match=match):
        cop.fit(u, v, "frank")
    with pytest.raises(cop.CopulaInputError, match=match):
        cop.fit_all(u, v)


def test_bad_names_and_parameters_are_rejected():
    u, v = _good()
    with pytest.raises(cop.CopulaInputError, match=r"family 'student' is unknown; allowed: "
                                                   r"gaussian, frank, clayton, gumbel, joe"):
        cop.fit(u, v, "student")
    with pytest.raises(cop.CopulaInputError, match=r"rotation 45 .* allowed \(degrees\): 0, 90"):
        cop.fit(u, v, "clayton", 45)
    with pytest.raises(cop.CopulaInputError, match=r"theta of the clayton copula is -2.0; "
                                                   r"allowed range \[1e-06, 100.0\]"):
        cop.fit(u, v, "clayton", start=-2.0)
    with pytest.raises(cop.CopulaInputError, match=r"theta of the gumbel copula is 0.5"):
        cop.Copula("gumbel", 0, 0.5)
    with pytest.raises(cop.CopulaInputError, match=r"'families' must be non-empty without"):
        cop.fit_all(u, v, families=("joe", "joe"))
    with pytest.raises(cop.CopulaInputError, match=r"'v' holds 1 value\(s\) outside \[0, 1\]"):
        cop.Copula("joe", 0, 2.0).cdf(0.5, 1.5)
    with pytest.raises(cop.CopulaInputError, match=r"'rng' must be a numpy.random.Generator"):
        cop.Copula("joe", 0, 2.0).sample(10, 42)
    with pytest.raises(cop.CopulaInputError, match=r"'x' holds 1 non-finite value\(s\) "
                                                   r"\(first in row 2\)"):
        cop.pseudo_observations([[1, 2], [3, 4], [np.nan, 5]])



def _frank_cdf_by_formula(u, v, theta):
    """Frank's C(u, v) as in Nelsen (2006, eq. 4.2.5), in the textbook form (theta != 0)."""
    return -np.log1p(np.expm1(-theta * u) * np.expm1(-theta * v) / np.expm1(-theta)) / theta


@pytest.mark.parametrize("theta", [-1.0, -0.5, 0.5, 1.0, 3.0])
def test_frank_cdf_matches_the_textbook_formula_near_and_at_theta_one(theta):
    # both branches of the evaluation (negative-parameter form, and the reflection used for
    # theta > 0) against the closed form; no cancellation at these theta and points, 1e-13
    u, v = np.meshgrid(np.linspace(0.05, 0.95, 7), np.linspace(0.1, 0.9, 5))
    np.testing.assert_allclose(cop.Copula("frank", 0, theta).cdf(u, v),
                               _frank_cdf_by_formula(u, v, theta), rtol=0, atol=1e-13)


def test_frank_at_theta_zero_is_independence():
    u, v = np.meshgrid(np.linspace(0.05, 0.95, 7), np.linspace(0.1, 0.9, 5))
    c = cop.Copula("frank", 0, 0.0)
    np.testing.assert_allclose(c.cdf(u, v), u * v, rtol=0, atol=1e-15)
    np.testing.assert_allclose(c.pdf(u, v), 1.0, rtol=0, atol=1e-15)
    assert c.kendall_tau() == 0.0


def test_theta_from_tau_accepts_the_closed_range_and_names_a_value_outside():
    # tau = +-1 are admissible (the comonotone / countermonotone limits): the nearest bound
    for family in ("gaussian", "frank", "clayton"):
        lo, hi = cop.THETA_BOUNDS[family]
        assert cop.theta_from_tau(family, 1.0) == hi
        assert cop.theta_from_tau(family, -1.0) == lo
    for tau in (-1.5, 1.5):
        with pytest.raises(cop.CopulaInputError, match=r"^icerisk.stats.copulas: tau is "
                                                       rf"{tau}; allowed range \[-1, 1\]$"):
            cop.theta_from_tau("gumbel", tau)


@pytest.mark.parametrize(("family", "rotation", "theta"), [
    ("gaussian", 0, -0.9999), ("frank", 0, -100.0), ("clayton", 90, 100.0),
    ("gumbel", 90, 100.0), ("joe", 270, 100.0), ("gaussian", 0, 0.9999), ("clayton", 0, 100.0),
])
def test_cdf_stays_within_the_frechet_hoeffding_bounds_near_the_extremes(family, rotation, theta):
    # Every copula has max(u + v - 1, 0) <= C(u, v) <= min(u, v) (Nelsen 2006, thm 2.2.3).
    # Near counter- or comonotonicity the formulas land on a bound up to rounding (2e-16 past
    # it, unclipped); the returned cdf must not cross it, or a grid cell gets a negative mass.
    u, v = np.meshgrid(np.linspace(0.001, 0.999, 201), np.linspace(0.001, 0.999, 201))
    c = cop.Copula(family, rotation, theta).cdf(u, v)
    assert np.all(c >= np.maximum(u + v - 1.0, 0.0)) and np.all(c <= np.minimum(u, v))


def test_cdf_names_the_argument_outside_the_unit_interval():
    with pytest.raises(cop.CopulaInputError, match=r"^icerisk.stats.copulas: argument 'u' holds "
                                                   r"1 value\(s\) outside \[0, 1\]"):
        cop.Copula("joe", 0, 2.0).cdf(1.5, 0.5)


def test_sample_checks_its_arguments_with_exact_messages():
    c = cop.Copula("clayton", 0, 2.0)
    with pytest.raises(cop.CopulaInputError, match=r"^icerisk.stats.copulas: argument 'rng' "
                                                   r"must be a numpy.random.Generator, got int$"):
        c.sample(10, 42)
    for bad in (0, -3, True, 2.5):
        with pytest.raises(cop.CopulaInputError, match=r"^icerisk.stats.copulas: argument 'n' "
                                                       rf"must be an integer >= 1, got {bad!r}$"):
            c.sample(bad, np.random.default_rng(0))
    assert c.sample(np.int64(1), np.random.default_rng(0)).shape == (1, 2)  # numpy integer, n = 1


def test_ranked_fits_carry_their_chi_square_test():
    # fit_distinct / fit_all report each model's goodness of fit: the same statistic,
    # p-value and dof as chi_square_gof on that model (its own tests count the cells by hand)
    x = cop.Copula("gumbel", 0, 2.0).sample(400, _rng("select", 7))
    u, v = cop.pseudo_observations(x).T
    for f in cop.fit_distinct(u, v, models=(("gumbel", 0), ("frank", 0))):
        stat, p, dof = cop.chi_square_gof(u, v, cop.Copula(f.family, f.rotation, f.theta))
        assert (f.chi2, f.p, f.dof) == (stat, p, dof) and math.isfinite(f.p)


def test_a_fit_on_the_upper_bound_is_flagged():
    # Comonotone pseudo-observations (tau = 1): the likelihood keeps rising with theta, so the
    # fit ends on the upper bound of THETA_BOUNDS and must say so (as it does at the lower one)
    u = np.arange(1, 201) / 201.0
    for family in ("clayton", "gaussian"):
        f = cop.fit(u, u, family, gof=False)
        assert f.theta == cop.THETA_BOUNDS[family][1] and f.at_bound
    x = cop.Copula("clayton", 0, 2.0).sample(300, _rng("select", 8))
    u, v = cop.pseudo_observations(x).T
    assert not cop.fit(u, v, "clayton", gof=False).at_bound  # inside: tau 0.5, theta near 2


def test_frank_samples_near_independence_keep_their_sign():
    """Frank at theta = +-0.5 (tau = +-0.055) and 0: the sampler's flip for positive theta
    is taken for every theta > 0, not only above 1; theta = 0 is exact independence."""
    n = 20000
    for i, theta in enumerate((0.5, -0.5, 0.0)):
        c = cop.Copula("frank", 0, theta)
        x = c.sample(n, _rng("tau", 10 + i))
        assert np.all(np.isfinite(x))
        tau_hat = sps.kendalltau(x[:, 0], x[:, 1]).statistic
        tau = c.kendall_tau()
        # 4 standard errors of Kendall's tau, as above (0.019 here, against a gap of 0.11)
        assert abs(tau_hat - tau) < 4.0 * math.sqrt(2.0 * (1.0 - tau**2) / n), (theta, tau_hat)


def test_a_fit_carries_its_chi_square_test_by_default():
    uv = cop.Copula("gumbel", 0, 1.5).sample(300, _rng("tau", 20))
    u, v = cop.pseudo_observations(uv[:, 0]), cop.pseudo_observations(uv[:, 1])
    fit = cop.fit(u, v, "gumbel", 0)
    assert np.isfinite(fit.chi2) and 0.0 <= fit.p <= 1.0 and fit.dof > 0
