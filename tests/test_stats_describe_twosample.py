"""Descriptive statistics (Table 1), input checks and two-sample credibility tests."""

import numpy as np
import pytest
from scipy import stats as sps

from icerisk.stats import twosample
from icerisk.stats.describe import SampleError, describe, validate_sample


def test_describe_matches_textbook_formulas():
    x = np.array([1.0, 2.0, 2.0, 3.0, 7.0, 9.0, 4.0, 4.5, 5.0, 10.0] * 4)
    n = x.size
    m = x.mean()
    m2, m3, m4 = (np.mean((x - m) ** k) for k in (2, 3, 4))
    g1, g2 = m3 / m2**1.5, m4 / m2**2 - 3.0
    skew = np.sqrt(n * (n - 1)) / (n - 2) * g1  # adjusted Fisher-Pearson G1
    kurt = ((n + 1) * g2 + 6.0) * (n - 1) / ((n - 2) * (n - 3)) + 3.0  # G2 + 3 (Pearson)
    d = describe(x, "x")
    assert d["n"] == 40 and d["median"] == 4.25
    assert d["variance"] == pytest.approx(np.sum((x - m) ** 2) / (n - 1), rel=1e-14)
    assert d["skewness"] == pytest.approx(skew, rel=1e-12)
    assert d["kurtosis"] == pytest.approx(kurt, rel=1e-12)


def test_normal_kurtosis_is_three():
    x = np.random.default_rng(0).normal(size=20000)
    # SE of the sample kurtosis of a normal sample is sqrt(24 / n) = 0.035; 4 SE allowed
    assert abs(describe(x)["kurtosis"] - 3.0) < 4 * np.sqrt(24 / x.size)


@pytest.mark.parametrize("x,message", [
    (np.r_[np.ones(39), np.inf], "column 'v' has 1 non-finite value"),
    (np.arange(10.0), "column 'v' has 10 value"),
    (np.full(50, 3.0), "column 'v' is constant"),
    (None, "column 'v' is missing"),
    (np.ones((40, 2)), "column 'v' must be 1-D"),
])
def test_validate_sample_names_file_and_column(x, message):
    with pytest.raises(SampleError, match=message) as info:
        validate_sample(x, "v", "runs.csv")
    assert str(info.value).startswith("runs.csv:")


def test_two_sample_tests_accept_same_law_and_reject_shift():
    rng = np.random.default_rng(1)
    a, b = rng.gumbel(0, 1, 3000), rng.gumbel(0, 1, 300)
    same = twosample.compare(a, b, "x", seed=1)
    # both tests are exact-size under the null; p > 0.01 fails 1 % of seeds, this seed passes
    assert same["ks_p"] > 0.01 and same["ad_p"] > 0.01
    assert same["ks"] == pytest.approx(sps.ks_2samp(a, b).statistic, rel=1e-14)
    shifted = twosample.compare(a, b + 0.5, "x", seed=1)  # a shift of half a scale unit
    assert shifted["ks_p"] < 1e-6 and shifted["ad_p"] == 1 / (twosample.AD_PERMUTATIONS + 1)
    prob, qa, qb = twosample.qq_points(a, b)
    np.testing.assert_allclose(qa, np.quantile(a, (np.arange(1, 301) - 0.5) / 300))
    assert prob.size == 300 and np.all(np.diff(qb) >= 0)


def test_two_sample_rejects_bad_second_sample():
    with pytest.raises(SampleError, match="second sample: column 'alpha_max_deg' has 5"):
        twosample.compare(np.arange(40.0), np.arange(5.0), "alpha_max_deg")


def test_describe_record_against_the_standard_library():
    import statistics

    x = [1.0, 2.0, 2.0, 3.0, 7.0, 9.0, 4.0, 4.5, 5.0, 10.0] * 3
    d = describe(np.array(x))
    assert d["mean"] == pytest.approx(statistics.fmean(x), rel=1e-15)
    assert d["std"] == pytest.approx(statistics.stdev(x), rel=1e-14)  # n - 1 divisor
    assert (d["min"], d["max"], d["n"]) == (1.0, 10.0, 30)


def test_sample_size_limit_and_default_names():
    assert validate_sample(np.arange(30.0), "v").size == 30  # 30 runs are enough
    with pytest.raises(SampleError, match=r"^input: column 'x' has 29 value\(s\); at least 30 "
                                          r"are needed$"):
        describe(np.arange(29.0))
    with pytest.raises(SampleError, match=r"^runs\.csv: column 'v' has 2 non-finite value\(s\) "
                                          r"\(first at row 3\); all values must be finite "
                                          r"numbers$"):
        validate_sample(np.r_[np.ones(3), np.nan, np.ones(30), np.inf], "v", "runs.csv")


def test_two_sample_record_against_scipy():
    rng = np.random.default_rng(2)
    a, b = rng.normal(0.0, 1.0, 200), rng.normal(0.1, 1.0, 60)
    rec = twosample.compare(a, b, "v_min_mps", seed=3)
    # the A-D permutation p-value recomputed with scipy from the same seed: 199 permutations
    reference = sps.anderson_ksamp(
        [a, b], variant="midrank",
        method=sps.PermutationMethod(n_resamples=199, random_state=np.random.default_rng(3)))
    assert rec["ad"] == pytest.approx(reference.statistic, rel=1e-12)
    assert rec["ad_p"] == reference.pvalue and 0.05 < rec["ad_p"] < 0.95
    assert (rec["variable"], rec["n_a"], rec["n_b"], rec["ad_permutations"]) == (
        "v_min_mps", 200, 60, 199)
    prob, qa, qb = twosample.qq_points(a, b)
    assert (rec["qq_prob"], rec["qq_a"], rec["qq_b"]) == (prob.tolist(), qa.tolist(),
                                                          qb.tolist())
    # the smallest permutation p-value: 1 / (199 + 1)
    assert twosample.compare(a, b + 3.0, "v_min_mps", seed=3)["ad_p"] == 0.005
    with pytest.raises(SampleError, match=r"^first sample: column 'v_min_mps' has 5 value"):
        twosample.compare(a[:5], b, "v_min_mps")
