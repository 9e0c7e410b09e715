"""Warnings, excluded runs, table hygiene and MIL-STD-882 levels of an analysis."""

import numpy as np
import pytest
from scipy import stats as sps

from icerisk.stats import analysis, caveats, copulas, marginals, risk
from icerisk.stats.describe import SampleError

V_C, ALPHA_C = 80.0, 14.0
GEV_V, GEV_A = (-0.1, 0.85, 0.06), (0.05, 0.72, 0.11)


def known_sample(n, seed):
    uv = copulas.Copula("gumbel", 0, 1.5).sample(n, np.random.default_rng(seed))
    return (V_C / marginals.ppf("gev", GEV_V, uv[:, 0]),
            ALPHA_C * marginals.ppf("gev", GEV_A, uv[:, 1]))


def codes(summary):
    return [(w["code"], w["subject"]) for w in summary["warnings"]]


@pytest.fixture(scope="module")
def excluded_result():
    v, a = known_sample(200, 1)
    return analysis.analyze(v, a, V_C, ALPHA_C, n_boot_gof=19, n_boot_risk=40, seed=2,
                            excluded={"ground_impact": 3, "failed": 1})


def test_excluded_runs_count_as_events_in_the_empirical_and_joint_risks(excluded_result):
    s = excluded_result.summary
    assert s["excluded_runs"]["n_excluded"] == 4 and s["excluded_runs"]["n_total"] == 204
    assert s["excluded_runs"]["by_reason"] == {"ground_impact": 3, "failed": 1}
    y_v, y_a = excluded_result.oriented["v_min_mps"], excluded_result.oriented["alpha_max_deg"]
    k = int(np.sum((y_v > 1) | (y_a > 1))) + 4
    emp = s["risk"]["empirical"]
    assert (emp["k"], emp["n"], emp["n_excluded"]) == (k, 204, 4)
    # Clopper-Pearson bounds from the beta quantiles (closed form)
    assert abs(emp["ci_high"] - sps.beta.ppf(0.975, k + 1, 204 - k)) < 1e-9
    j = s["risk"]["joint"]
    assert abs(j["p"] - (4 + 200 * j["p_fitted_runs"]) / 204) < 1e-15
    assert j["ci_low"] >= 4 / 204 * 0.2  # a lower bound can never ignore the sure failures
    assert ("excluded_runs", "runs") in codes(s)
    # the one-parameter risks are of the fitted runs only
    assert s["risk"]["v_min"]["event"].endswith("(fitted runs)")


def test_no_excluded_runs_leave_the_joint_risk_unchanged():
    v, a = known_sample(100, 3)
    s = analysis.analyze(v, a, V_C, ALPHA_C, n_boot_gof=9, n_boot_risk=10, seed=1).summary
    assert s["risk"]["joint"]["p"] == s["risk"]["joint"]["p_fitted_runs"]
    assert "excluded_runs" not in [c for c, _ in codes(s)]


@pytest.mark.parametrize("bad,match", [
    ({"ground_impact": -1}, "must be an integer >= 0"),
    ({"failed": 1.5}, "must be an integer >= 0"),
    ([3], "must be a mapping of reason to run count"),
])
def test_bad_excluded_counts_are_refused(bad, match):
    v, a = known_sample(60, 4)
    with pytest.raises(SampleError, match=match):
        analysis.analyze(v, a, V_C, ALPHA_C, excluded=bad)


def test_tables_never_print_none_or_nan(excluded_result):
    summary = dict(excluded_result.summary)
    cops = [dict(c) for c in summary["copulas"]]
    cops[-1]["p"] = cops[-1]["chi2"] = None  # a merged grid with no degree of freedom left
    summary["copulas"] = cops
    built = analysis.tables(summary)
    for name, (_, rows) in built.items():
        for row in rows:
            for cell in map(analysis._fmt, row):
                assert "None" not in cell and "nan" not in cell.lower(), (name, row)
    last = built["table5_copulas"][1][-1]
    assert analysis._fmt(last[7]) == "n/a (no degree of freedom left after merging sparse cells)"


def test_fits_at_a_bound_are_flagged_in_table_5_and_when_selected():
    uv = copulas.Copula("clayton", 90, 2.0).sample(300, np.random.default_rng(5))  # tau < 0
    u, v = copulas.pseudo_observations(uv[:, 0]), copulas.pseudo_observations(uv[:, 1])
    fits = copulas.fit_distinct(u, v)
    one = {"n": 1, "median": 1.0, "variance": 1.0, "skewness": 0.0, "kurtosis": 3.0}
    rows = analysis.tables({
        "copulas": [f.to_dict() for f in fits], "risk": None,
        "describe": {k: one for k in analysis.VARIABLES},
        "marginals": {k: {} for k in analysis.VARIABLES},
        "variables": {k: {"fitted_variable": k} for k in analysis.VARIABLES},
    })["table5_copulas"][1]
    gumbel0 = next(r for r in rows if (r[0], r[1]) == ("gumbel", 0))
    assert gumbel0[2] == 1.0 and gumbel0[-1] == "theta on a bound of its range"
    assert next(r for r in rows if r[8] == 1)[-1] == ""  # the selected fit is inside
    at_bound = [f for f in fits if (f.family, f.rotation) == ("gumbel", 0)]
    summary = {"marginals": {}, "excluded_runs": {"n_excluded": 0}, "risk": None}
    warned = caveats.collect(summary, {}, at_bound)
    # independence against a negative dependence also fails its chi-square test
    assert [w["code"] for w in warned] == ["copula_gof_fail", "fit_at_bound"]


def test_selected_family_failing_its_test_and_a_bimodal_sample_are_warned():
    rng = np.random.default_rng(6)
    n = 400
    a = np.where(rng.random(n) < 0.5, rng.normal(6.0, 0.6, n), rng.normal(11.0, 0.6, n))
    v = rng.normal(100.0, 3.0, n)
    s = analysis.analyze(v, a, V_C, ALPHA_C, n_boot_gof=49, n_boot_risk=10, seed=1).summary
    found = codes(s)
    assert ("marginal_gof_fail", "alpha_max_deg") in found
    assert ("mixed_sample", "alpha_max_deg") in found
    assert ("mixed_sample", "v_min_mps") not in found


@pytest.mark.parametrize("xi", [-0.2, 0.1, 0.5])
def test_no_mixture_warning_on_a_gev_sample(xi):
    x = marginals.sample("gev", (xi, 1.0, 0.1), 3000, np.random.default_rng(7))
    p = marginals.fit_gev(x)
    bic = 3 * np.log(x.size) - 2 * marginals.loglik("gev", p, x)
    check = caveats.mixture_check(x, {"bic": bic})
    assert not check["mixed"], check


def test_tail_extrapolation_is_warned_only_without_exceedance_above_the_bound():
    emp0 = risk.empirical_risk(np.zeros(40, bool))  # 0/40: upper bound 0.0881

    def summary(p_model):
        rec = {"p": p_model, "n_boot_failed": 0}
        return {"excluded_runs": {"n_excluded": 0},
                "risk": {"v_min": rec, "alpha_max": rec, "joint": rec,
                         "empirical": emp0 | {"v_min": emp0, "alpha_max": emp0}}}

    warned = caveats._risk_warnings(summary(0.2))
    assert [(w["code"], w["subject"]) for w in warned] == [
        ("tail_extrapolation", "v_min"), ("tail_extrapolation", "alpha_max"),
        ("tail_extrapolation", "joint")]
    assert caveats._risk_warnings(summary(0.05)) == []  # inside the empirical interval


def test_level_of_the_estimate_and_of_its_upper_bound():
    r = risk.empirical_risk(np.zeros(30, dtype=bool))
    # Clopper-Pearson upper bound of 0/30 is 1 - 0.025^(1/30) = 0.1157: level A, not E
    assert abs(r["ci_high"] - (1 - 0.025 ** (1 / 30))) < 1e-12
    assert (r["level"], r["level_name"]) == ("E", "Improbable")
    assert (r["level_upper"], r["level_upper_name"]) == ("A", "Frequent")
    m = risk.model_risk_record(0.004, [0.001, 0.003, 0.02, 0.03])
    assert (m["level"], m["level_upper"], m["level_upper_name"]) == ("C", "B", "Probable")


def _fit(p, rank=1, at_bound=False, theta=1.5):
    return copulas.CopulaFit("gumbel", 0, theta, loglik=10.0, aic=-18.0, bic=-15.0, chi2=3.0,
                             p=p, rank=rank, n=200, dof=4.0, at_bound=at_bound)


@pytest.mark.parametrize("below", [True, False])
def test_each_warning_of_a_test_turns_on_just_below_its_level(below):
    """p-values 1e-3 on either side of ALPHA = 0.05: each test is named when its p-value of
    the selected family (rank 1, not the others) or of the selected copula is below it."""
    p = caveats.ALPHA - 1e-3 if below else caveats.ALPHA + 1e-3
    ok = 0.9
    marginals_ = {
        "v_min_mps": {"gev": {"family": "gev", "rank": 1, "ks_p": ok, "ad_p": p, "chi2_p": None,
                              "bic": -1e9},
                      "gumbel": {"family": "gumbel", "rank": 2, "ks_p": 0.0, "ad_p": 0.0,
                                 "chi2_p": 0.0, "bic": -1e9}},
        "alpha_max_deg": {"normal": {"family": "normal", "rank": 1, "ks_p": p, "ad_p": ok,
                                     "chi2_p": p, "bic": -1e9}},
    }
    summary = {"marginals": marginals_, "excluded_runs": {"n_excluded": 0}, "risk": None}
    rng = np.random.default_rng(3)
    oriented = {k: rng.normal(1.0, 0.1, 200) for k in marginals_}
    found = caveats.collect(summary, oriented, [_fit(0.0, rank=2), _fit(p)])
    messages = {(w["code"], w["subject"]): w["message"] for w in found}
    if not below:
        assert messages == {}
        return
    assert list(messages) == [("marginal_gof_fail", "v_min_mps"),
                              ("marginal_gof_fail", "alpha_max_deg"),
                              ("copula_gof_fail", "copula")]
    assert messages[("marginal_gof_fail", "v_min_mps")] == (
        "the selected gev marginal of v_min_mps fails its Anderson-Darling test at 0.05")
    assert messages[("marginal_gof_fail", "alpha_max_deg")] == (
        "the selected normal marginal of alpha_max_deg fails its Kolmogorov-Smirnov, "
        "chi-square test at 0.05")
    assert messages[("copula_gof_fail", "copula")] == (
        f"the selected gumbel copula rotated 0 deg fails its chi-square test at 0.05 "
        f"(p = {p:.3g})")
    # the records carry the p-values behind them
    assert {k: found[0][k] for k in ("ks_p", "ad_p", "chi2_p")} == {
        "ks_p": ok, "ad_p": p, "chi2_p": None}
    assert found[2]["p"] == p


def test_a_selected_copula_on_its_bound_is_warned_and_a_ranked_one_is_not():
    summary = {"marginals": {}, "excluded_runs": {"n_excluded": 0}, "risk": None}
    found = caveats.collect(summary, {}, [_fit(0.5, rank=2, at_bound=True), _fit(0.5)])
    assert found == []
    found = caveats.collect(summary, {}, [_fit(0.5, at_bound=True, theta=1.0)])
    assert found == [{"code": "fit_at_bound", "subject": "copula", "theta": 1.0,
                      "message": "the selected gumbel copula rotated 0 deg has theta = 1 on a "
                                 "bound of its range"}]


def test_mixture_loglik_is_the_maximum_found_by_another_optimiser():
    """The EM maximum of a two-normal mixture against Nelder-Mead on the same likelihood
    (scipy's normal density, started at the truth): equal to 1e-6 relative."""
    from scipy import optimize

    rng = np.random.default_rng(11)
    x = np.concatenate([rng.normal(0.0, 1.0, 300), rng.normal(4.0, 0.5, 200)])

    def negative(t):
        w = 1.0 / (1.0 + np.exp(-t[0]))
        dens = ((1 - w) * sps.norm.pdf(x, t[1], np.exp(t[2]))
                + w * sps.norm.pdf(x, t[3], np.exp(t[4])))
        return -np.sum(np.log(dens))

    best = optimize.minimize(negative, [np.log(0.4 / 0.6), 0.0, 0.0, 4.0, np.log(0.5)],
                             method="Nelder-Mead",
                             options={"xatol": 1e-10, "fatol": 1e-10, "maxiter": 20000})
    assert caveats._normal_mixture_loglik(x) == pytest.approx(-best.fun, rel=1e-6)
    # the BIC of the check: 5 parameters
    check = caveats.mixture_check(x, {"bic": 0.0})
    assert check["bic_mixture"] == pytest.approx(5 * np.log(x.size) + 2 * best.fun, rel=1e-6)


def test_risk_warnings_are_whole_records():
    """The excluded-run, tail-extrapolation and bootstrap-failure records, field by field."""
    emp0 = risk.empirical_risk(np.zeros(40, bool))
    emp1 = risk.empirical_risk(np.r_[np.ones(1, bool), np.zeros(39, bool)])
    summary = {
        "excluded_runs": {"n_excluded": 3, "n_total": 43,
                          "by_reason": {"ground_impact": 2, "failed": 1}},
        "risk": {"v_min": {"p": 0.2, "n_boot_failed": 0},
                 "alpha_max": {"p": 0.2, "n_boot_failed": 4},  # 1 exceedance: no warning
                 "joint": {"p": emp0["ci_high"], "n_boot_failed": 0},  # on the bound: none
                 "empirical": emp0 | {"v_min": emp0, "alpha_max": emp1}}}
    assert caveats._risk_warnings(summary) == [
        {"code": "excluded_runs", "subject": "runs", "n_excluded": 3,
         "message": "3 of 43 runs had no extremes to fit (ground_impact: 2, failed: 1); they "
                    "count as risk events in the empirical and joint risks"},
        {"code": "tail_extrapolation", "subject": "v_min", "p_model": 0.2,
         "empirical_ci_high": emp0["ci_high"],
         "message": f"no run of 40 had the v_min risk event (empirical upper bound "
                    f"{emp0['ci_high']:.3g}), yet the model gives 0.2: the number comes from "
                    "the fitted tail"},
        {"code": "bootstrap_failures", "subject": "alpha_max", "n_boot_failed": 4,
         "message": "4 bootstrap resamples of the alpha_max risk failed to refit and were left "
                    "out of its interval"},
    ]


@pytest.mark.parametrize("advantage,mixed", [(15.0, True), (5.0, False), (-5.0, False)])
def test_a_mixture_is_flagged_only_beyond_the_bic_margin(advantage, mixed):
    """The mixture's BIC against the selected family's moved by +-5 and 15 around the margin of
    10, and the mixed-sample record as collect() writes it."""
    rng = np.random.default_rng(12)
    x = rng.normal(1.0, 0.1, 300)
    bic_mix = 5 * np.log(x.size) - 2 * caveats._normal_mixture_loglik(x)
    check = caveats.mixture_check(x, {"bic": bic_mix + advantage})
    assert check == {"bic_mixture": pytest.approx(bic_mix, rel=1e-12),
                     "bic_selected": pytest.approx(bic_mix + advantage, rel=1e-12),
                     "mixed": mixed}
    best = {"family": "normal", "rank": 1, "ks_p": 0.9, "ad_p": 0.9, "chi2_p": 0.9,
            "bic": bic_mix + advantage}
    summary = {"marginals": {"v_min_mps": {"normal": best}}, "excluded_runs": {"n_excluded": 0},
               "risk": None}
    found = caveats.collect(summary, {"v_min_mps": x}, [_fit(0.5)])
    if mixed:
        assert found == [{"code": "mixed_sample", "subject": "v_min_mps", **check,
                          "message": "v_min_mps looks bimodal or mixed: a two-component normal "
                                     "mixture has a BIC lower by 15.0 than the selected family"}]
    else:
        assert found == []
