"""The study report: the answer first, warnings when the data cannot carry it, clean tables."""

from __future__ import annotations

import datetime
import json
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from icerisk import scenario as scenario_mod  # noqa: E402
from icerisk.stats.analysis import analyze, write_outputs  # noqa: E402
from icerisk.stats.describe import describe  # noqa: E402
from icerisk.study.document import format_cell  # noqa: E402
from icerisk.study.options import StudyOptions, StudyOutcome  # noqa: E402
from icerisk.study.report import (  # noqa: E402
    ANALYSIS_FIGURES,
    RISK_MATRIX,
    bimodality_coefficient,
    build_report,
    claim_warnings,
    copula_at_bound,
    statistics_warnings,
    window_regions,
)

WRITTEN = datetime.datetime(2026, 1, 2, 3, 4, tzinfo=datetime.UTC)


def test_bimodality_coefficient_of_known_laws():
    # Population values (n -> infinity, correction -> 3): normal g = 0, kurtosis 3 gives 1/3;
    # uniform g = 0, kurtosis 9/5 gives 5/9, the threshold. Relative error of the finite
    # correction at n = 1e9 is ~1e-9.
    assert bimodality_coefficient(10**9, 0.0, 3.0) == pytest.approx(1 / 3, rel=1e-8)
    assert bimodality_coefficient(10**9, 0.0, 1.8) == pytest.approx(5 / 9, rel=1e-8)
    with pytest.raises(ValueError, match="n >= 4"):
        bimodality_coefficient(3, 0.0, 3.0)


def _analysis(k=0, n=60, p_model=0.02, ks_p=0.4, copula=None, describe_v=None):
    """A minimal analysis.json: empirical k/n (Clopper-Pearson) and one model risk."""
    from icerisk.stats.risk import empirical_risk

    emp = empirical_risk(np.arange(n) < k)
    model = {"p": p_model, "ci_low": p_model / 3, "ci_high": p_model * 3, "level": "B",
             "model": "gev"}
    good = {"family": "gev", "rank": 1, "params": {"xi": 0.1, "mu": 0.8, "sigma": 0.05},
            "ks_p": ks_p, "ad_p": 0.5, "chi2_p": 0.5, "n_boot_failed": 0, "n_boot": 99}
    rng = np.random.default_rng(1)
    return {
        "variables": {"v_min_mps": {"fitted_variable": "v_c_mps / v_min_mps", "limit": 1.0},
                      "alpha_max_deg": {"fitted_variable": "alpha_max_deg / alpha_c_deg",
                                        "limit": 1.0}},
        "describe": {"v_min_mps": describe_v or describe(rng.normal(110, 3, n)),
                     "alpha_max_deg": describe(rng.normal(8, 0.5, n))},
        "describe_oriented": {"v_min_mps": {"max": 0.87}, "alpha_max_deg": {"max": 0.85}},
        "marginals": {"v_min_mps": {"gev": good}, "alpha_max_deg": {"gev": {**good}}},
        "copulas": [copula or {"family": "gumbel", "rotation": 0, "theta": 1.5, "p": 0.3,
                               "rank": 1, "loglik": 10.0}],
        "risk": {"v_min": model, "alpha_max": model, "joint": model, "empirical": emp},
    }


def test_no_exceedance_and_a_model_risk_above_the_empirical_bound_is_tail_extrapolation():
    # 0/60: Clopper-Pearson upper bound 1 - 0.025^(1/60) = 0.05963; a model risk of 0.1 is above
    warnings = claim_warnings(_analysis(k=0, p_model=0.1), {"ok": 60})
    text = " ".join(warnings)
    assert "Tail extrapolation" in text and "0/60" in text and "0.0596" in text
    assert "above the empirical upper bound" in text
    assert "largest alpha_max_deg / alpha_c_deg = 0.85" in text
    # the empirical level (E) differs from the level of its upper bound (B): not settled
    assert any("empirical risk is not settled" in w and "level B" in w for w in warnings)


def test_each_model_risk_is_compared_with_the_fraction_of_its_own_event():
    """The demo's case: the union 30/200 (with 24 ground impacts) is far above the one-parameter
    risks of the 176 fitted runs; V_min and alpha_max are judged against their own fractions."""
    from icerisk.stats.risk import empirical_risk

    analysis = _analysis(k=30, n=200, p_model=0.16)
    analysis["risk"]["empirical"]["v_min"] = empirical_risk(np.arange(176) < 6)  # 0.034
    analysis["risk"]["empirical"]["alpha_max"] = empirical_risk(np.arange(176) < 4)  # 0.023
    analysis["risk"]["v_min"] = {**analysis["risk"]["v_min"], "p": 0.04}
    analysis["risk"]["alpha_max"] = {**analysis["risk"]["alpha_max"], "p": 0.024}
    assert not any("disagree" in w for w in claim_warnings(analysis, {"ok": 176,
                                                                      "ground_impact": 24}))
    # a V_min model risk of 0.2 is outside 6/176 [0.0126, 0.0727]: named with that interval
    analysis["risk"]["v_min"]["p"] = 0.2
    text = " ".join(claim_warnings(analysis, {"ok": 176, "ground_impact": 24}))
    assert "the v_min model risk 0.2 lies outside the empirical 95 % interval [0.0126, 0.0727] " \
           "of 6/176" in text
    assert "alpha_max model risk" not in text and "joint model risk" not in text


def test_failed_bootstrap_resamples_are_warned_when_the_statistics_count_them():
    analysis = _analysis(k=6, p_model=0.1)
    assert not any("bootstrap resamples" in w for w in claim_warnings(analysis, {"ok": 60}))
    analysis["risk"]["joint"] = {**analysis["risk"]["joint"], "n_boot_failed": 7, "n_boot": 200}
    assert ("7 of 200 bootstrap resamples of the joint risk failed to fit; its interval rests "
            "on the others.") in claim_warnings(analysis, {"ok": 60})


def test_agreeing_model_and_data_give_no_tail_warning():
    # 6/60 = 0.1, Clopper-Pearson [0.0376, 0.205]; a model risk 0.1 inside it
    warnings = claim_warnings(_analysis(k=6, p_model=0.1), {"ok": 60})
    assert not any("Tail" in w or "disagree" in w for w in warnings)
    warnings = claim_warnings(_analysis(k=6, p_model=0.001), {"ok": 60})
    assert any("disagree" in w for w in warnings)


def test_failed_tests_bounds_bimodal_samples_and_excluded_runs_are_warned():
    rng = np.random.default_rng(2)
    two_modes = describe(np.concatenate([rng.normal(100, 1, 100), rng.normal(115, 1, 100)]))
    analysis = _analysis(k=6, p_model=0.1, ks_p=0.01, describe_v=two_modes,
                         copula={"family": "clayton", "rotation": 0, "theta": 1e-6, "p": 3e-20,
                                 "rank": 1, "loglik": 0.0})
    warnings = claim_warnings(analysis, {"ok": 57, "ground_impact": 2, "error": 1})
    text = " ".join(warnings)
    assert "gev marginal of V_min fails its test" in text and "Kolmogorov-Smirnov p = 0.01" in text
    assert "clayton copula (rotation 0 deg) fails its chi-square test: p = 3e-20" in text
    assert "clayton copula sits at a parameter bound" in text
    assert "V_min sample looks bimodal" in text
    assert "alpha_max sample looks bimodal" not in text  # one normal sample
    # ground impacts are risk events of the joint and empirical risks; an error has no outcome
    assert warnings[0].startswith("Losses of control without extremes: 2 of 60 runs (2 ground "
                                  "impact) are counted as risk events")
    assert warnings[1] == ("Runs without a flight outcome: 1 of 60 runs (1 error) are left out "
                           "of every risk.")


def test_copula_bounds_follow_the_family_ranges():
    assert copula_at_bound({"family": "gumbel", "theta": 1.0})
    assert copula_at_bound({"family": "gumbel", "theta": -1.0})  # rotated 90: -theta
    assert not copula_at_bound({"family": "gumbel", "theta": 1.3})
    assert copula_at_bound({"family": "frank", "theta": 100.0})
    assert not copula_at_bound({"family": "frank", "theta": 0.0})
    assert copula_at_bound({"family": "frank", "theta": 3.0, "at_bound": True})


def test_structured_statistics_warnings_are_shown_as_sentences():
    assert statistics_warnings({}) == []
    entries = [{"code": "tail", "message": "xi at its bound"}, "plain text",
               {"n_boot_failed": 3}]
    assert statistics_warnings({"warnings": entries}) == [
        "tail: xi at its bound", "plain text", "n_boot_failed: 3"]


def test_window_regions_count_each_panels_cells(tmp_path):
    path = tmp_path / "window.csv"
    path.write_text("cell,panel,panel_row,panel_column,icing.eta_final,x,y,status,risk,"
                    "p_green,p_yellow,p_red,p_black,region\n"
                    "0,0,0,0,0,1,1,ok,0.1,1,0,0,0,green\n"
                    "1,0,0,0,0,2,1,ok,0.1,1,0,0,0,green\n"
                    "2,0,0,0,0,1,2,ok,0.4,0,1,0,0,yellow\n"
                    "3,0,0,0,0,2,2,ok,0.9,0,0,0,1,black\n"
                    "4,1,0,1,0.3,1,1,ok,0.1,1,0,0,0,green\n"
                    "5,1,0,1,0.3,2,1,ok,0.7,0,0,1,0,red\n")
    panels = window_regions(path)
    assert [p["cells"] for p in panels] == [4, 2]
    assert (panels[0]["green"], panels[0]["yellow"], panels[0]["black"]) == (0.5, 0.25, 0.25)
    assert (panels[1]["green"], panels[1]["red"]) == (0.5, 0.5)
    assert panels[1]["fields"]["icing.eta_final"] == 0.3


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    """A study folder with a real analysis of 40 synthetic runs, none past a limit."""
    out = tmp_path_factory.mktemp("report")
    rng = np.random.default_rng(3)
    v_min, alpha_max = rng.normal(110.0, 3.0, 40), rng.normal(8.0, 0.6, 40)
    result = analyze(v_min, alpha_max, 95.0, 14.0, n_boot_gof=19, n_boot_risk=19, seed=0)
    write_outputs(result, out / "analysis")
    analysis = json.loads((out / "analysis" / "analysis.json").read_text())
    (out / "campaign").mkdir()
    (out / "campaign" / "manifest.json").write_text(json.dumps({
        "sampling_method": "independent", "code_version": "test",
        "packages": {"numpy": np.__version__}, "xml_sha256": {"systems/icing.xml": "ab" * 32}}))
    (out / "fig6").mkdir()
    (out / "fig6" / "summary.json").write_text(json.dumps({"record": {"status": "ok"}}))
    fig, ax = plt.subplots()
    ax.plot([0, 1])
    fig.savefig(out / "fig6" / "flight.png")
    window = out / "window-case1"
    window.mkdir()
    # two panels of 2 cells: clean at 100 m/s (1 green, 1 red), iced (0 green)
    (window / "window.csv").write_text(
        "cell,panel,panel_row,panel_column,autopilot.airspeed_cmd_mps,icing.eta_final,"
        "autopilot.theta_cmd_deg,autopilot.phi_cmd_deg,status,risk,p_green,p_yellow,p_red,"
        "p_black,region\n"
        "0,0,0,0,100,0,0,0,ok,0.1,1,0,0,0,green\n1,0,0,0,100,0,5,0,ok,0.7,0,0,1,0,red\n"
        "2,1,0,1,100,0.3,0,0,ok,0.4,0,1,0,0,yellow\n3,1,0,1,100,0.3,5,0,ok,0.9,0,0,0,1,black\n")
    fig.savefig(window / "window.png")
    plt.close(fig)
    windows = {"window-case1": {"title": "t", "files": [str(window / "window.png")], "cells": 4,
                                "flown": 4, "wall_time_s": 2.0, "folder": str(window)}}
    outcome = StudyOutcome(out_dir=out, counts={"ok": 40, "ground_impact": 1},
                           analysis=analysis, stage_wall_s={"campaign": 1.0}, windows=windows)
    options = StudyOptions(scenario="paper-case", runs=41, seed=7, windows=())
    build_report(outcome, scenario_mod.load("paper-case"), options, written=WRITTEN)
    return out, analysis, result


def _sections(md: str) -> list[str]:
    return re.findall(r"^## (.+)$", md, flags=re.MULTILINE)


def test_the_answer_comes_first_with_its_warnings(study):
    out, analysis, _ = study
    md = (out / "report.md").read_text()
    sections = _sections(md)
    assert sections[0] == "Answer" and sections[-1].startswith("Provenance")
    answer = md.split("## ")[1]
    # this analysis was made without the excluded run, so the report states it itself
    warnings = answer.index("> **Warning:** Losses of control without extremes: 1 of 41 runs "
                            "(1 ground impact)")
    assert warnings < answer.index("> **Warning:** Tail extrapolation: no run crossed a limit "
                                   "(0/40")
    assert answer.index("> **Warning:**") < answer.index("| risk | estimate p")
    assert "Root seed 7" in answer and "2026-01-02 03:04 UTC" in answer
    assert "paper-case" in answer
    assert "conditional on the scenario" in answer and "not a rate per flight hour" in answer
    matrix_section = md.split("## ")[2]
    assert matrix_section.startswith("Severity and risk matrix")
    assert "category I (Catastrophic)" in matrix_section
    risk = analysis["risk"]
    for label, key in (("either limit (joint, copula)", "joint"),
                       ("either limit, observed fraction k/n", "empirical")):
        row = next(line for line in answer.splitlines() if line.startswith(f"| {label} |"))
        cells = [c.strip() for c in row.strip("|").split("|")]
        r = risk[key]
        assert cells[1] == format_cell(r["p"])
        assert cells[2] == f"{format_cell(r['ci_low'])} .. {format_cell(r['ci_high'])}"
        assert cells[3].startswith(r["level"]) and cells[4].startswith(r["level_upper"])
    # 0/40 runs: Clopper-Pearson upper bound 1 - 0.025^(1/40) = 0.0880, level B
    assert risk["empirical"]["ci_high"] == pytest.approx(1 - 0.025 ** (1 / 40), rel=1e-9)
    matrix = next(line for line in matrix_section.splitlines()
                  if line.startswith("| B Probable"))
    assert "empirical upper bound" in matrix and RISK_MATRIX["B"][0] in matrix


def test_tables_hold_no_raw_missing_values_and_captions_say_what_is_shown(study):
    out, _, _ = study
    md = (out / "report.md").read_text()
    for line in md.splitlines():
        if line.startswith("|"):
            cells = [c.strip() for c in line.strip("|").split("|")]
            assert not {"None", "nan", "NaN"} & set(cells), line
    captions = re.findall(r"!\[([^\]]*)\]\(([^)]*)\)", md)
    assert len(captions) == 2 + len(ANALYSIS_FIGURES)
    for caption, path in captions:
        assert len(caption) > 40 and caption != path.rsplit("/", 1)[-1].removesuffix(".png")
    html = (out / "report.html").read_text()
    assert html.index('id="answer"') < html.index('id="matrix"') < html.index("<nav>")
    assert html.index("<nav>") < html.index('id="runs"')
    assert 'class="warnings"' in html


def _figure_of(monkeypatch, draw, result, tmp_path):
    """Run one figure function and return its figure, drawn (plt.close intercepted)."""
    from icerisk.stats import plots

    seen = {}
    monkeypatch.setattr(plots.plt, "close", lambda fig: seen.setdefault("fig", fig))
    draw(result, tmp_path / "f.png")
    fig = seen["fig"]
    fig.canvas.draw()
    plt.close(fig)
    return fig


def test_histogram_bins_follow_freedman_diaconis():
    from icerisk.stats.plots import histogram_bins

    y = np.random.default_rng(4).normal(0.0, 1.0, 400)
    # numpy's "fd" rule is a second implementation of the same width 2 IQR n^(-1/3)
    assert histogram_bins(y).size == np.histogram_bin_edges(y, bins="fd").size
    assert histogram_bins(y[:40]).size - 1 >= 5  # never fewer than 5 bins


def test_statistics_figures_are_readable(study, tmp_path, monkeypatch):
    from icerisk.stats import plots

    _, _, result = study
    fig7 = _figure_of(monkeypatch, plots.fig7_credibility, result, tmp_path)
    renderer = fig7.canvas.get_renderer()
    box = fig7.bbox
    for ax in fig7.axes:  # no axis label clipped by the figure edge
        label = ax.xaxis.label.get_window_extent(renderer)
        assert box.x0 <= label.x0 and label.x1 <= box.x1 and label.y0 >= box.y0, label
    fig8 = _figure_of(monkeypatch, plots.fig8_marginals, result, tmp_path)
    texts = [t.get_text() for ax in fig8.axes for t in ax.texts]
    # synthetic V_min 110 +- 3 m/s against V_c 95: the ratio's limit 1 lies 5 ranges away,
    # so it is annotated at the edge, never a legend entry for an invisible line
    assert any("off the axis" in t for t in texts)
    for ax in fig8.axes:
        legend = ax.get_legend()
        lines = {line.get_label(): line for line in ax.get_lines()}
        for entry in legend.get_texts():
            name = entry.get_text()
            if name.startswith("limit"):
                x = lines[name].get_xdata()[0]
                assert ax.get_xlim()[0] <= x <= ax.get_xlim()[1]
    fig9 = _figure_of(monkeypatch, plots.fig9_joint_histogram, result, tmp_path)
    mesh = fig9.axes[0].collections[0]
    assert mesh.get_array().sum() == 40  # every run in one cell
    ticks = [t.get_text() for t in fig9.axes[1].get_yticklabels()]
    assert ticks and all(t.isdigit() for t in ticks)
    fig10 = _figure_of(monkeypatch, plots.fig10_copula_densities, result, tmp_path)
    bar_ticks = [t.get_text() for t in fig10.axes[-1].get_yticklabels()]
    assert bar_ticks[:3] == ["0.1", "1", "10"]
    legend = [t.get_text() for t in fig10.axes[0].get_legend().get_texts()]
    assert legend == ["data (all 40 pairs)"]


def test_window_section_says_what_the_maps_show(study):
    out, _, _ = study
    md = (out / "report.md").read_text()
    section = md.split("## Flight safety windows")[1].split("## ")[0]
    assert ("window-case1: the green area covers 0 % to 50 % of a panel; mean green share by "
            "eta: eta = 0: 50 %; eta = 0.3: 0 %.") in section
    assert "| speed command V_cmd (m/s) = 100, eta = 0.3 | 2 | 0 | 50 | 0 | 50 |" in section


def test_a_warning_the_statistics_give_is_shown_once():
    from icerisk.study.report import _covered

    codes = {"excluded_runs", "marginal_gof_fail"}
    assert _covered("Losses of control without extremes: 2 of 60 runs ...", codes)
    assert _covered("The selected gev marginal of V_min fails its test at 0.05: ...", codes)
    # not stated by these statistics: kept
    assert not _covered("The selected gaussian copula (rotation 0 deg) fails its chi-square "
                        "test: p = 3e-08.", codes)
    assert not _covered("Model and data disagree: ...", codes)
    assert not _covered("Losses of control without extremes: 2 of 60 runs ...", set())


def _direct(p, lo, hi, converged=True):
    return {"method": "subset", "p": p, "ci_low": lo, "ci_high": hi, "n_flights": 1900,
            "converged": converged}


def test_the_direct_estimate_agrees_when_the_intervals_overlap_and_is_warned_otherwise():
    from icerisk.study.report import direct_estimate_check

    joint = {"joint": {"p": 0.02, "ci_low": 0.01, "ci_high": 0.04, "model": "gev x gev"}}
    # overlapping at one end only (0.035 < 0.04): agreement, no warning
    paragraphs, warnings = direct_estimate_check(joint, _direct(0.05, 0.035, 0.07))
    assert warnings == [] and len(paragraphs) == 1
    assert "agrees with the joint model risk 0.02" in paragraphs[0]
    # the model's tail says 2 % and the flights say 1e-4: a warning, no agreement sentence
    paragraphs, warnings = direct_estimate_check(joint, _direct(1e-4, 5e-5, 2e-4))
    assert paragraphs == [] and len(warnings) == 1
    assert warnings[0].startswith("Model and direct estimate disagree")
    # disjoint on the other side too (direct above the model's interval)
    assert direct_estimate_check(joint, _direct(0.2, 0.1, 0.3))[1]
    # an estimator that did not converge is warned whatever the overlap
    _, warnings = direct_estimate_check(joint, _direct(0.02, 0.01, 0.04, converged=False))
    assert len(warnings) == 1 and "did not converge" in warnings[0]
    assert direct_estimate_check(joint, None) == ([], [])


def test_a_spot_check_outside_its_tolerance_is_a_warning():
    from icerisk.study.report import spot_check_text

    check = {"n_checked": 10, "max_abs_diff": {"v_min_mps": 0.02, "alpha_max_deg": 0.004},
             "status_agree": True, "within_tolerance": True,
             "tolerance": {"v_min_mps": 0.5, "alpha_max_deg": 0.1}}
    paragraphs, warnings = spot_check_text(check)
    assert warnings == [] and "agrees with the reference" in paragraphs[0]
    assert "0.02 m/s" in paragraphs[0] and "0.004 deg" in paragraphs[0]
    bad = {**check, "max_abs_diff": {"v_min_mps": 1.3, "alpha_max_deg": 0.004},
           "within_tolerance": False}
    paragraphs, warnings = spot_check_text(bad)
    assert paragraphs == [] and "not confirmed by JSBSim" in warnings[0]
    assert spot_check_text(None) == ([], [])
