"""Risk probabilities, intervals and levels (icerisk.stats.risk) against exact known values."""

import numpy as np
import pytest
from scipy import stats as sps

from icerisk.stats import marginals, risk


def clayton_cdf(u, v, theta):
    """Closed-form Clayton copula (rotation 0), written independently of icerisk.stats.copulas."""
    return (u ** -theta + v ** -theta - 1.0) ** (-1.0 / theta)


def clayton_sample(n, theta, rng):
    """Marshall-Olkin (gamma frailty) sampler of the Clayton copula."""
    frailty = rng.gamma(1.0 / theta, 1.0, size=(n, 1))
    e = rng.exponential(size=(n, 2))
    uv = (1.0 + e / frailty) ** (-1.0 / theta)
    return uv[:, 0], uv[:, 1]


# Known raw model: V_min ~ N(90, 6) m/s, alpha_max ~ Gumbel(10, 1.5) deg, and (V_min, alpha_max)
# has the Clayton copula rotated by 90 deg, i.e. it is the law of (1 - U, W) with (U, W) Clayton:
# low speed comes with high angle of attack.
THETA, V_C, ALPHA_C = 2.0, 80.0, 13.0
U_C = sps.norm.cdf(V_C, 90.0, 6.0)  # P(V_min < V_c)
W_C = sps.gumbel_r.cdf(ALPHA_C, 10.0, 1.5)  # P(alpha_max <= alpha_c)
# P(V_min >= V_c, alpha_max <= alpha_c) = P(U <= 1 - U_C, W <= W_C) = C(1 - U_C, W_C)
EXACT = 1.0 - clayton_cdf(1.0 - U_C, W_C, THETA)


def test_joint_risk_equals_the_exact_probability_on_a_known_model():
    # Oriented pair (V_c / V_min, alpha_max): the first coordinate reverses V_min, so its
    # copula is the Clayton copula itself and F_v(1) = P(V_min >= V_c) = 1 - U_C.
    oriented = risk.joint_risk(lambda u, v: clayton_cdf(u, v, THETA), 1.0 - U_C, W_C)
    assert abs(oriented - EXACT) < 1e-14, f"{oriented} vs exact {EXACT}"

    def raw_copula(u, v):  # C90(u, v) = v - C(1 - u, v)
        return v - clayton_cdf(1.0 - u, v, THETA)

    raw = risk.joint_risk_raw(raw_copula, U_C, W_C)
    assert abs(raw - EXACT) < 1e-14, f"{raw} vs exact {EXACT}"
    # The test discriminates: ignoring the rotation (raw copula with the oriented margins)
    # gives a clearly different number.
    wrong = risk.joint_risk(raw_copula, 1.0 - U_C, W_C)
    assert abs(wrong - EXACT) > 0.01  # 0.015 here, 25 times the MC SE of the next test


def test_exact_joint_risk_agrees_with_monte_carlo_frequency():
    rng = np.random.default_rng(99)
    n = 400_000
    u, w = clayton_sample(n, THETA, rng)
    v_min = sps.norm.ppf(1.0 - u, 90.0, 6.0)
    alpha = sps.gumbel_r.ppf(w, 10.0, 1.5)
    freq = np.mean((v_min < V_C) | (alpha > ALPHA_C))
    se = np.sqrt(EXACT * (1 - EXACT) / n)
    assert abs(freq - EXACT) < 4 * se, f"MC {freq:.5f} vs exact {EXACT:.5f} (4 SE = {4 * se:.5f})"


def test_exceedance_probability_is_the_survival_function():
    p = risk.exceedance_probability("gev", (0.1, 0.85, 0.06), [1.0])
    ref = sps.genextreme.sf(1.0, -0.1, 0.85, 0.06)
    assert abs(p - ref) < 1e-14


@pytest.mark.parametrize("p,level", [(0.5, "A"), (0.1000001, "A"), (0.1, "B"), (0.0974, "B"),
                                     (0.0793, "B"), (0.01, "C"), (0.005, "C"), (1e-3, "D"),
                                     (1e-5, "D"), (1e-6, "E"), (0.0, "E")])
def test_mil_std_882_levels(p, level):
    # boundaries from ../shared/reference/icing-pilot-risk.md: A is P > 1e-1, B 1e-2 < P <= 1e-1 ...
    assert risk.risk_level(p) == level


def test_level_rejects_non_probabilities():
    with pytest.raises(ValueError, match="probability must be in"):
        risk.risk_level(1.2)


def test_empirical_intervals_match_closed_forms():
    events = np.zeros(3000, dtype=bool)
    events[:300] = True
    r = risk.empirical_risk(events)
    k, n, z = 300, 3000, sps.norm.ppf(0.975)
    cp = (sps.beta.ppf(0.025, k, n - k + 1), sps.beta.ppf(0.975, k + 1, n - k))
    ph = k / n
    centre = (ph + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * np.sqrt(ph * (1 - ph) / n + z * z / (4 * n * n))
    assert r["p"] == 0.1 and r["level"] == "B" and r["level_upper"] == "A"  # ci_high 0.111
    np.testing.assert_allclose([r["clopper_pearson_low"], r["clopper_pearson_high"]], cp,
                               rtol=1e-10)
    np.testing.assert_allclose([r["wilson_low"], r["wilson_high"]],
                               [centre - half, centre + half], rtol=1e-10)
    assert (r["ci_low"], r["ci_high"]) == (r["clopper_pearson_low"], r["clopper_pearson_high"])


def test_bootstrap_risks_cover_the_truth_and_are_seeded():
    rng = np.random.default_rng(3)
    n = 1500
    u, w = clayton_sample(n, THETA, rng)
    gev_v, gev_a = (-0.1, 0.85, 0.06), (0.05, 0.75, 0.1)
    y_v, y_a = marginals.ppf("gev", gev_v, u), marginals.ppf("gev", gev_a, w)
    f_v = marginals.cdf("gev", gev_v, [1.0])[0]
    f_a = marginals.cdf("gev", gev_a, [1.0])[0]
    exact = 1.0 - clayton_cdf(f_v, f_a, THETA)

    def gev_at_one(start):  # the GEV family held fixed: isolates the refits and the resampling
        return lambda yb: marginals.cdf("gev", marginals.fit_params("gev", yb, start=start),
                                        np.ones((len(yb), 1)))[:, 0]

    models = (gev_at_one(np.array(gev_v)), gev_at_one(np.array(gev_a)))

    def refit(a, b):  # the true copula
        return lambda uu, vv: clayton_cdf(uu, vv, THETA)

    out1 = risk.bootstrap_risks(y_v, y_a, *models, refit, 60, np.random.default_rng(1))
    out2 = risk.bootstrap_risks(y_v, y_a, *models, refit, 60, np.random.default_rng(1))
    for a, b in zip(out1, out2, strict=True):
        np.testing.assert_array_equal(a, b)
    p_j = out1[2]
    # the bootstrap distribution is centred within a few of its SDs of the truth
    assert abs(p_j.mean() - exact) < 4 * p_j.std(), (p_j.mean(), p_j.std(), exact)
    rec = risk.model_risk_record(exact, p_j)
    assert rec["ci_low"] < rec["ci_high"] and rec["n_boot"] == 60
    assert rec["level_upper"] == risk.risk_level(rec["ci_high"])


def test_no_exceedance_gives_level_e_with_a_conservative_upper_level():
    r = risk.empirical_risk(np.zeros(40, dtype=bool))
    # Clopper-Pearson upper bound for 0 of 40 is 1 - 0.025^(1/40) = 0.0881
    assert r["p"] == 0.0 and r["level"] == "E" and r["level_upper"] == "B"
    assert abs(r["ci_high"] - (1 - 0.025 ** (1 / 40))) < 1e-12
