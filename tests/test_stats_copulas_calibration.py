"""Calibration and power of the copula chi-square tests (the null-uniformity test: 20-40 s)."""

import math

import numpy as np
import pytest
from scipy import stats as sps

from icerisk.stats import copulas as cop

REPLICATIONS = 100  # per family; 500 p-values in all


def _null_p_values(n):
    """p-values of the true family and rotation, refitted to samples of known truth."""
    root = np.random.SeedSequence(5050)
    out = []
    for family, seq in zip(cop.FAMILIES, root.spawn(len(cop.FAMILIES)), strict=True):
        theta = cop.theta_from_tau(family, 0.4)
        for r, child in enumerate(seq.spawn(REPLICATIONS)):
            rotation = cop.ROTATIONS[r % 4]
            x = cop.Copula(family, rotation, theta).sample(n, np.random.default_rng(child))
            u = cop.pseudo_observations(x)
            out.append(cop.fit(u[:, 0], u[:, 1], family, rotation).p)
    return np.array(out)


@pytest.mark.slow
def test_chi_square_p_values_are_uniform_under_the_null():
    p = _null_p_values(1000)
    rej5, rej10 = float(np.mean(p < 0.05)), float(np.mean(p < 0.10))
    ks = sps.kstest(p, "uniform").pvalue
    print(f"n=1000, {p.size} fits: rejection at 5 % {rej5:.3f}, at 10 % {rej10:.3f}, "
          f"mean p {p.mean():.3f}, KS p {ks:.3g}")
    # Binomial standard errors over 500 fits: 0.0097 at 5 %, 0.0134 at 10 %; bands of 3.5 SE.
    assert abs(rej5 - 0.05) < 3.5 * math.sqrt(0.05 * 0.95 / p.size), rej5
    assert abs(rej10 - 0.10) < 3.5 * math.sqrt(0.10 * 0.90 / p.size), rej10
    # mean of 500 uniforms: SE 0.289 / sqrt(500) = 0.013; 3.5 SE
    assert abs(p.mean() - 0.5) < 3.5 * 0.289 / math.sqrt(p.size), p.mean()


def test_chi_square_rejects_a_wrong_family():
    # Clayton (lower tail) data fitted by Gumbel (upper tail), n = 1000, tau = 0.5: the
    # misfit is gross (loglik difference > 100), every seed rejects at 1e-6.
    rng = np.random.default_rng(77)
    x = cop.Copula("clayton", 0, 2.0).sample(1000, rng)
    u = cop.pseudo_observations(x)
    wrong = cop.fit(u[:, 0], u[:, 1], "gumbel", 0)
    right = cop.fit(u[:, 0], u[:, 1], "clayton", 0)
    assert wrong.p < 1e-6 < right.p


def test_bootstrap_p_agrees_with_the_asymptotic_p_where_that_is_calibrated():
    rng = np.random.default_rng(2024)
    c = cop.Copula("frank", 270, 4.0)
    u = cop.pseudo_observations(c.sample(1000, rng))
    f = cop.fit(u[:, 0], u[:, 1], "frank", 270)
    p_boot = cop.chi_square_bootstrap_p(u[:, 0], u[:, 1], f, 99, np.random.default_rng(1))
    # Monte-Carlo SE of a 99-replicate p-value <= 0.05; 3 SE plus the asymptotic error
    assert abs(p_boot - f.p) < 0.2, (p_boot, f.p)
    again = cop.chi_square_bootstrap_p(u[:, 0], u[:, 1], f, 99, np.random.default_rng(1))
    assert again == p_boot


def test_bootstrap_p_rejects_a_wrong_family_and_checks_its_input():
    rng = np.random.default_rng(31)
    u = cop.pseudo_observations(cop.Copula("clayton", 0, 2.0).sample(300, rng))
    wrong = cop.fit(u[:, 0], u[:, 1], "gumbel", 0)
    # every replicate of the Gumbel fit stays far below the observed misfit: the smallest p
    assert cop.chi_square_bootstrap_p(u[:, 0], u[:, 1], wrong, 19, rng) == 1.0 / 20.0
    untested = cop.fit(u[:, 0], u[:, 1], "gumbel", 0, gof=False)
    with pytest.raises(cop.CopulaInputError, match="'fitted' must be the CopulaFit"):
        cop.chi_square_bootstrap_p(u[:, 0], u[:, 1], untested, 19, rng)
    with pytest.raises(cop.CopulaInputError, match="'n_boot' must be an integer >= 1"):
        cop.chi_square_bootstrap_p(u[:, 0], u[:, 1], wrong, 0, rng)
