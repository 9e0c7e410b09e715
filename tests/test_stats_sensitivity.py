"""Sobol' indices against closed forms: the Ishigami function and a linear model."""

import numpy as np
import pytest
from scipy import stats as sps

from icerisk.stats import sensitivity as sens

A, B = 7.0, 0.1
PI_INPUTS = [sps.uniform(-np.pi, 2 * np.pi)] * 3


def ishigami(x):
    return np.sin(x[:, 0]) + A * np.sin(x[:, 1]) ** 2 + B * x[:, 2] ** 4 * np.sin(x[:, 0])


def ishigami_indices():
    """Analytic first- and total-order indices (Ishigami & Homma 1990; Sobol' & Levitan 1999)."""
    v1 = 0.5 * (1 + B * np.pi ** 4 / 5) ** 2
    v2 = A ** 2 / 8
    v13 = B ** 2 * np.pi ** 8 * (1 / 18 - 1 / 50)
    v = v1 + v2 + v13
    return np.array([v1, v2, 0.0]) / v, np.array([v1 + v13, v2, v13]) / v


def test_ishigami_indices_by_hand():
    # Known values: S = (0.3139, 0.4424, 0), ST = (0.5576, 0.4424, 0.2437).
    s1, st = ishigami_indices()
    np.testing.assert_allclose(s1, [0.3139, 0.4424, 0.0], atol=1e-4)
    np.testing.assert_allclose(st, [0.5576, 0.4424, 0.2437], atol=1e-4)


def test_saltelli_indices_of_ishigami():
    design = sens.saltelli_design(PI_INPUTS, 4096, names=["x1", "x2", "x3"], seed=1)
    assert design.x.shape == (4096 * 5, 3)
    assert np.all(np.abs(design.x) <= np.pi)
    res = sens.sobol_indices(design, ishigami(design.x))
    s1, st = ishigami_indices()
    # The truth lies within the stated 95 % intervals, and these are narrow enough (half-width
    # < 0.05 at N = 4096) for the check to tell a wrong index from a right one.
    assert np.all((res.first_low <= s1) & (s1 <= res.first_high)), (res.first, s1)
    assert np.all((res.total_low <= st) & (st <= res.total_high)), (res.total, st)
    assert np.all(res.first_high - res.first < 0.05) and np.all(res.total_high - res.total < 0.05)
    assert res.n_evaluations == 4096 * 5 and res.names == ("x1", "x2", "x3")


def test_given_data_first_order_of_ishigami():
    rng = np.random.default_rng(3)
    x = rng.uniform(-np.pi, np.pi, (5000, 3))
    res = sens.given_data_first_order(x, ishigami(x), seed=2)
    s1, _ = ishigami_indices()
    # Half-widths ~0.02 at n = 5000; the binning bias (35 bins) is < 0.01 for x2's sin^2.
    assert np.all((res.first_low <= s1) & (s1 <= res.first_high)), (res.first, s1)
    assert np.all(res.first_high - res.first < 0.03)
    assert np.all(np.isnan(res.total))


def test_linear_model_indices_both_routes():
    # y = sum c_i x_i with independent inputs of sd s_i: S_i = ST_i = c_i^2 s_i^2 / sum.
    marg = [sps.norm(0, 1), sps.norm(5, 2), sps.lognorm(0.25)]
    coef = np.array([1.0, 0.5, 2.0])
    var = coef ** 2 * np.array([m.var() for m in marg])
    truth = var / var.sum()
    design = sens.saltelli_design(marg, 2048, seed=4)
    res = sens.sobol_indices(design, design.x @ coef)
    np.testing.assert_allclose(res.first, truth, atol=0.03)  # about twice the half-widths
    np.testing.assert_allclose(res.total, truth, atol=0.03)
    rng = np.random.default_rng(5)
    x = np.column_stack([m.rvs(8000, random_state=rng) for m in marg])
    gd = sens.given_data_first_order(x, x @ coef, seed=6)
    np.testing.assert_allclose(gd.first, truth, atol=0.03)


def test_given_data_is_invariant_to_monotone_input_maps_and_seeded():
    rng = np.random.default_rng(7)
    x = rng.uniform(-np.pi, np.pi, (2000, 3))
    y = ishigami(x)
    a = sens.given_data_first_order(x, y, seed=1)
    x2 = x.copy()
    x2[:, 2] = np.exp(x2[:, 2])  # ranks unchanged
    b = sens.given_data_first_order(x2, y, seed=1)
    np.testing.assert_array_equal(a.first, b.first)
    np.testing.assert_array_equal(a.first_low, b.first_low)
    assert sens.given_data_first_order(x, y, seed=2).first_low[0] != a.first_low[0]


def test_no_effect_gives_an_index_near_zero():
    # Pure noise output: the ANOVA correction centres the index on 0 (uncorrected it would be
    # about (M - 1) / n = 0.011 here); sd of the corrected index ~ sqrt(2 (M - 1)) / n = 0.0024.
    rng = np.random.default_rng(8)
    x, y = rng.random((2000, 2)), rng.standard_normal(2000)
    res = sens.given_data_first_order(x, y, n_bins=23, seed=0)
    assert np.all(np.abs(res.first) < 0.01)


def test_design_is_seeded():
    a = sens.saltelli_design(PI_INPUTS, 64, seed=10)
    b = sens.saltelli_design(PI_INPUTS, 64, seed=10)
    np.testing.assert_array_equal(a.x, b.x)
    assert not np.array_equal(a.x, sens.saltelli_design(PI_INPUTS, 64, seed=11).x)


@pytest.mark.parametrize("call, match", [
    (lambda: sens.saltelli_design(PI_INPUTS, 1000), "power of 2"),
    (lambda: sens.saltelli_design(PI_INPUTS, 64, names=["a", "a", "b"]), "distinct"),
    (lambda: sens.sobol_indices(sens.saltelli_design(PI_INPUTS, 64), np.ones(10)),
     r"shape \(320,\)"),
    (lambda: sens.sobol_indices(sens.saltelli_design(PI_INPUTS, 64), np.ones(320)), "constant"),
    (lambda: sens.given_data_first_order(np.ones((100, 2)), np.arange(100.0), n_bins=50),
     r"n_bins must be an integer in \[2, 10\]"),
    (lambda: sens.given_data_first_order(np.ones((10, 2)), np.arange(10.0)), "at least 40"),
])
def test_bad_input_is_named(call, match):
    with pytest.raises(ValueError, match=match):
        call()


@pytest.mark.parametrize("n_base", [True, 64.0, 1, 0, -4, 48])
def test_a_base_size_that_is_not_a_power_of_two_is_refused_by_value(n_base):
    with pytest.raises(ValueError) as error:
        sens.saltelli_design(PI_INPUTS, n_base)
    assert str(error.value) == f"n_base must be a power of 2 >= 2, got {n_base!r}"


def test_the_smallest_base_size_is_accepted():
    design = sens.saltelli_design(PI_INPUTS, 2, seed=1)
    assert design.x.shape == (2 * (3 + 2), 3)  # N (d + 2) points of d = 3 inputs


def test_outputs_that_do_not_fit_the_design_are_refused_by_value():
    design = sens.saltelli_design(PI_INPUTS, 64, seed=2)  # 64 (3 + 2) = 320 points
    with pytest.raises(ValueError) as error:
        sens.sobol_indices(design, np.ones(10))
    assert str(error.value) == ("y must have shape (320,) (one output per design point), "
                                "got (10,)")
    y = np.arange(320.0)
    y[[3, 7, 8, 100, 200, 300]] = np.nan
    with pytest.raises(ValueError) as error:
        sens.sobol_indices(design, y)
    assert str(error.value) == "y is not finite at rows [3, 7, 8, 100, 200]"  # the first five


def test_the_default_bootstrap_has_500_resamples():
    """Same design, same seed: the default intervals are those of n_bootstrap = 500."""
    design = sens.saltelli_design(PI_INPUTS, 64, seed=3)
    y = ishigami(design.x)
    default, explicit = sens.sobol_indices(design, y), sens.sobol_indices(design, y,
                                                                          n_bootstrap=500)
    np.testing.assert_array_equal(default.first_low, explicit.first_low)
    other = sens.sobol_indices(design, y, n_bootstrap=501)
    assert not np.array_equal(default.first_low, other.first_low)


def test_the_options_of_the_indices_are_checked_at_their_edges():
    design = sens.saltelli_design(PI_INPUTS, 64, seed=4)
    y = ishigami(design.x)
    for confidence in (0.0, 1.0):
        with pytest.raises(ValueError) as error:
            sens.sobol_indices(design, y, confidence=confidence)
        assert str(error.value) == f"confidence must be in (0, 1), got {confidence!r}"
    with pytest.raises(ValueError) as error:
        sens.sobol_indices(design, y, n_bootstrap=1)
    assert str(error.value) == "n_bootstrap must be >= 2, got 1"
    with pytest.raises(ValueError) as error:
        sens.sobol_indices(design, np.full(320, 2.0))
    assert str(error.value) == "y is constant: Sobol' indices are undefined"
    two = sens.sobol_indices(design, y, n_bootstrap=2, confidence=0.5)
    assert (two.method, two.confidence, two.n_evaluations) == ("saltelli", 0.5, 320)
