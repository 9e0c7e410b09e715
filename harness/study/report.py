"""Assemble the study report (``report.html`` and ``report.md``) from a study's outputs.

Every number in the report is read from the JSON the stages wrote (``analysis/analysis.json``,
``factors/factors.json``, the campaign manifest, ``fig6/summary.json``, ``window-*/window.csv``)
and formatted by :func:`icerisk.study.document.format_cell`, so the report and the JSON cannot
disagree.

The first screen is the answer: warnings whenever the data cannot carry the claim
(:func:`claim_warnings`, and any ``warnings`` the statistics wrote, :func:`statistics_warnings`),
then each risk with its interval and the MIL-STD-882 level of the estimate and of its upper
bound, the scenario in one line, date and seed, and the risk matrix. Provenance (versions,
hashes) comes last.
"""

from __future__ import annotations

import csv
import datetime
import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING

from icerisk.stats.analysis import tables as analysis_tables
from icerisk.stats.copulas import THETA_BOUNDS
from icerisk.stats.risk import LEVELS, level_name, risk_level
from icerisk.study.document import Figure, Section, Table, format_cell, write_report
from icerisk.study.factors import table_rows

if TYPE_CHECKING:
    from icerisk.scenario import Scenario
    from icerisk.study.options import StudyOptions, StudyOutcome


#: Significance level of the goodness-of-fit tests behind the "fails its test" warning.
ALPHA_TEST = 0.05
#: Sarle's bimodality coefficient of a uniform law; above it a sample is likely bimodal or a
#: mixture (Pfister et al. 2013, Front. Psychol. 4:700).
BIMODALITY_THRESHOLD = 5.0 / 9.0
#: The GEV shape's lower bound of the fit (the likelihood is unbounded below xi = -1).
GEV_XI_BOUND = -1.0
#: Relative distance to a bound (of the bound's range) below which a fit counts as "at a bound".
BOUND_TOLERANCE = 1e-6
#: Marginal tests reported by the statistics: (p-value field, test name).
MARGINAL_TESTS = (("ks_p", "Kolmogorov-Smirnov"), ("ad_p", "Anderson-Darling"),
                  ("chi2_p", "chi-square"))
#: Human names of the two extremes.
VARIABLE_NAMES = {"v_min_mps": "V_min", "alpha_max_deg": "alpha_max"}


def bimodality_coefficient(n: int, skewness: float, kurtosis: float) -> float:
    """Sarle's sample bimodality coefficient b = (g^2 + 1) / (k + 3 (n-1)^2 / ((n-2)(n-3))).

    Parameters
    ----------
    n : int
        Sample size, >= 4.
    skewness : float
        Bias-corrected sample skewness g.
    kurtosis : float
        Bias-corrected Pearson kurtosis (3 for a normal law); k = kurtosis - 3.

    Returns
    -------
    float
        b in (0, 1]; 1/3 for a normal law, 5/9 for a uniform law, near 1 for two separated modes.
    """
    if n < 4:
        raise ValueError(f"bimodality coefficient needs n >= 4, got n = {n}")
    correction = 3.0 * (n - 1) ** 2 / ((n - 2) * (n - 3))
    return (skewness ** 2 + 1.0) / (kurtosis - 3.0 + correction)


def _selected_marginal(analysis: Mapping, name: str) -> Mapping | None:
    fits = analysis.get("marginals", {}).get(name, {})
    return next((r for r in fits.values() if r.get("rank") == 1), None)


def _selected_copula(analysis: Mapping) -> Mapping | None:
    return next((c for c in analysis.get("copulas") or [] if c.get("rank") == 1), None)


def copula_at_bound(record: Mapping) -> bool:
    """True when a copula fit's ``theta`` sits on a bound of its family's range (rotation 0 sign).

    Rotations by 90 and 270 deg fit ``-theta`` of the family's range, so the bound is checked on
    ``|theta|`` for the one-sided families (Clayton, Gumbel, Joe).
    """
    if "at_bound" in record:
        return bool(record["at_bound"])
    theta = record.get("theta")
    if theta is None or not math.isfinite(theta):
        return False
    lo, hi = THETA_BOUNDS[record["family"]]
    value = abs(theta) if lo >= 0.0 else theta
    return min(abs(value - lo), abs(hi - value)) <= BOUND_TOLERANCE * (hi - lo)


def _marginal_at_bound(record: Mapping) -> bool:
    if "at_bound" in record:
        return bool(record["at_bound"])
    xi = record.get("params", {}).get("xi")
    return record.get("family") == "gev" and xi is not None and xi <= GEV_XI_BOUND + 1e-3


def _level_upper(record: Mapping) -> str:
    return record.get("level_upper") or risk_level(float(record["ci_high"]))


def claim_warnings(analysis: Mapping | None, counts: Mapping[str, int]) -> list[str]:
    """Sentences warning that the data cannot carry the stated risk.

    Parameters
    ----------
    analysis : mapping or None
        The content of ``analysis.json`` (None: statistics not computed).
    counts : mapping of str to int
        Runs of the campaign by status (``ok``, ``ground_impact``, ...).

    Returns
    -------
    list of str
        Tail extrapolation (no exceedance, or a model risk outside the empirical interval), a
        level that the interval does not settle, a selected family that fails a test, a fit at a
        parameter bound, a bimodal or mixed sample, excluded runs; empty when none applies.
    """
    out: list[str] = []
    total = sum(counts.values())
    lost = {s: n for s, n in counts.items() if s in LOSS_OF_CONTROL and n}
    unflown = {s: n for s, n in counts.items() if s != "ok" and s not in lost and n}
    if lost:
        listed = ", ".join(f"{n} {s.replace('_', ' ')}" for s, n in sorted(lost.items()))
        out.append(f"Losses of control without extremes: {sum(lost.values())} of {total} runs "
                   f"({listed}) are counted as risk events in the joint and empirical risks; "
                   "the one-parameter risks (V_min, alpha_max) are fitted to the ok runs only "
                   "and leave them out.")
    if unflown:
        listed = ", ".join(f"{n} {s.replace('_', ' ')}" for s, n in sorted(unflown.items()))
        out.append(f"Runs without a flight outcome: {sum(unflown.values())} of {total} runs "
                   f"({listed}) are left out of every risk.")
    if not analysis or not analysis.get("risk"):
        return out
    risk = analysis["risk"]
    emp = risk["empirical"]
    model_keys = [k for k in ("v_min", "alpha_max", "joint") if k in risk]
    # each model risk against the data of its own event: the one-parameter fraction of the
    # fitted runs for V_min and alpha_max (when recorded), the union with the excluded runs for
    # the joint risk
    own = {k: emp.get(k, emp) if k != "joint" else emp for k in model_keys}
    above = [k for k in model_keys if risk[k]["p"] > own[k]["ci_high"]]
    below = [k for k in model_keys if risk[k]["p"] < own[k]["ci_low"]]
    if emp.get("k", 1) == 0:
        closest = "; ".join(
            f"largest {info['fitted_variable']} = {analysis['describe_oriented'][name]['max']:.3g}"
            f" (limit {info['limit']:g})"
            for name, info in analysis.get("variables", {}).items()
            if name in analysis.get("describe_oriented", {}))
        sentence = (f"Tail extrapolation: no run crossed a limit (0/{emp['n']}, empirical upper "
                    f"bound {emp['ci_high']:.3g}); the model risks come from the fitted tails "
                    f"beyond the data ({closest}).")
        if above:
            sentence += (" The model risk of " + ", ".join(above) + " is above the empirical "
                         "upper bound: the data contradict it.")
        out.append(sentence)
    elif above or below:
        out.append("Model and data disagree: " + "; ".join(
            f"the {k} model risk {risk[k]['p']:.3g} lies outside the empirical 95 % interval "
            f"[{own[k]['ci_low']:.3g}, {own[k]['ci_high']:.3g}] of {own[k].get('k', '?')}/"
            f"{own[k].get('n', '?')}" for k in above + below) + ".")
    for key in model_keys:
        failed = risk[key].get("n_boot_failed")
        if failed:
            out.append(f"{failed} of {risk[key].get('n_boot', '?')} bootstrap resamples of the "
                       f"{key} risk failed to fit; its interval rests on the others.")
    for key in (*model_keys, "empirical"):
        r = risk[key]
        if r["level"] != _level_upper(r):
            out.append(f"The level of the {key} risk is not settled: estimate level {r['level']}, "
                       f"upper bound {r['ci_high']:.3g} level {_level_upper(r)}.")
    for name, label in VARIABLE_NAMES.items():
        best = _selected_marginal(analysis, name)
        if best is None:
            continue
        failed = [f"{test} p = {best[field]:.3g}" for field, test in MARGINAL_TESTS
                  if best.get(field) is not None and best[field] < ALPHA_TEST]
        if failed:
            out.append(f"The selected {best['family']} marginal of {label} fails its test at "
                       f"{ALPHA_TEST:g}: " + ", ".join(failed) + ".")
        if _marginal_at_bound(best):
            out.append(f"The selected {best['family']} marginal of {label} sits at a parameter "
                       f"bound ({best['params']}): its tail, hence the risk, is not estimated.")
        if best.get("n_boot_failed") and best.get("n_boot"):
            out.append(f"{best['n_boot_failed']} of {best['n_boot']} goodness-of-fit resamples "
                       f"of the {best['family']} marginal of {label} failed to fit.")
    copula = _selected_copula(analysis)
    if copula is not None:
        if copula.get("p") is not None and copula["p"] < ALPHA_TEST:
            out.append(f"The selected {copula['family']} copula (rotation {copula['rotation']} "
                       f"deg) fails its chi-square test: p = {copula['p']:.3g}.")
        if copula_at_bound(copula):
            out.append(f"The selected {copula['family']} copula sits at a parameter bound "
                       f"(theta = {copula['theta']:.4g}).")
    for name, label in VARIABLE_NAMES.items():
        d = analysis.get("describe", {}).get(name)
        if d and d["n"] >= 4:
            b = bimodality_coefficient(d["n"], d["skewness"], d["kurtosis"])
            if b > BIMODALITY_THRESHOLD:
                out.append(f"The {label} sample looks bimodal or mixed (bimodality coefficient "
                           f"{b:.2f} > 5/9): one family fitted to it mixes two behaviours.")
    return out


#: Statuses of runs that ended in a loss of control (counted as risk events by the statistics).
LOSS_OF_CONTROL = ("ground_impact", "non_finite")
#: The report's own warnings (by their opening words and a word they contain) that a code of
#: the statistics' ``warnings`` also states: where the statistics give that code, it is shown
#: once, from the statistics.
COVERED_BY_STATISTICS = {
    "excluded_runs": ("Losses of control without extremes", ""),
    "marginal_gof_fail": ("The selected", "marginal of"),
    "copula_gof_fail": ("The selected", "copula (rotation"),
    "fit_at_bound": ("The selected", "parameter bound"),
    "mixed_sample": ("The ", "sample looks bimodal"),
}


def _covered(warning: str, codes: set[str]) -> bool:
    """Whether a report warning repeats one of the statistics' warning ``codes``."""
    return any(warning.startswith(start) and word in warning
               for code, (start, word) in COVERED_BY_STATISTICS.items() if code in codes)


def statistics_warnings(analysis: Mapping | None) -> list[str]:
    """The ``warnings`` entries of ``analysis.json`` as sentences (empty when it has none).

    An entry is a string, or a mapping with a ``message`` (or ``text``) and optionally a
    ``code`` or ``kind``; any other mapping is shown as its ``key: value`` pairs.
    """
    out = []
    for entry in (analysis or {}).get("warnings") or []:
        if isinstance(entry, Mapping):
            text = entry.get("message") or entry.get("text")
            code = entry.get("code") or entry.get("kind")
            if text is None:
                text = ", ".join(f"{k}: {v}" for k, v in entry.items())
            out.append(f"{code}: {text}" if code else str(text))
        else:
            out.append(str(entry))
    return out


#: Severity of the hazard the risk measures: a stall or a speed below the stall speed under
#: icing is a loss of control, MIL-STD-882 severity category I.
SEVERITY = ("I", "Catastrophic", "loss of control (stall or speed below the stall speed)")
#: MIL-STD-882E Table III, risk assessment matrix: risk level by probability level (rows A-E)
#: and severity category (columns I-IV).
RISK_MATRIX = {
    "A": ("High", "High", "Serious", "Medium"),
    "B": ("High", "High", "Serious", "Medium"),
    "C": ("High", "Serious", "Medium", "Low"),
    "D": ("Serious", "Medium", "Medium", "Low"),
    "E": ("Medium", "Medium", "Medium", "Low"),
}
SEVERITY_COLUMNS = ("I Catastrophic", "II Critical", "III Marginal", "IV Negligible")
#: Risk measures of the headline: (key of analysis["risk"], what it is).
HEADLINE = (
    ("v_min", "speed: V_min below V_c (fitted marginal)"),
    ("alpha_max", "stall: alpha_max above alpha_c (fitted marginal)"),
    ("joint", "either limit (joint, copula)"),
    ("empirical", "either limit, observed fraction k/n"),
    ("direct", "either limit, direct estimate on the simulator"),
)
#: Table captions of the analysis tables, by their name in :func:`icerisk.stats.analysis.tables`.
ANALYSIS_CAPTIONS = {
    "table1_describe": "Table 1 analogue: statistics of the extreme samples",
    "table2_parameters": "Table 2 analogue: fitted parameters of the six marginal families",
    "table3_gof_v_min": "Table 3 analogue: goodness of fit, V_min",
    "table4_gof_alpha_max": "Table 4 analogue: goodness of fit, alpha_max",
    "table5_copulas": "Table 5 analogue: copulas (families x rotations), ranked by AIC; a "
                      "rotation whose fit equals a better-ranked one (same log-likelihood) is "
                      "left out",
    "table_risk": "Flight risk probabilities with 95 % intervals and MIL-STD-882 levels",
}
#: Figures of the analysis folder with their captions.
ANALYSIS_FIGURES = (
    ("fig7_credibility.png", "Fig. 7 analogue: V_min against alpha_max for every run, and "
     "quantile-quantile plots of each oriented extreme against its selected marginal family "
     "(points on the line y = x: the family fits)"),
    ("fig8_marginals.png", "Fig. 8 analogue: histograms (top) and distribution functions "
     "(bottom) of the oriented extremes with the six fitted families; the red line is the "
     "limit (ratio 1) past which a run is a loss of control"),
    ("fig9_joint_histogram.png", "Fig. 9 analogue: runs per cell of V_min against alpha_max, "
     "with the stall limits V_c and alpha_c"),
    ("fig10_copula_densities.png", "Fig. 10 analogue: log10 density of the best rotation of "
     "each copula family over the pseudo-observations (red points: the data)"),
)
#: Captions of the comparison figures, by file name.
COMPARE_CAPTIONS = {
    "qq.png": "Quantile-quantile plots of V_min and alpha_max: the native model against "
              "JSBSim on the same draws (points on y = x: the two models agree)",
    "overlay.png": "Time histories of the first draws flown on both models (JSBSim solid, "
                   "native dashed)",
}


def _interval(record: Mapping) -> str:
    return f"{format_cell(record['ci_low'])} .. {format_cell(record['ci_high'])}"


def scenario_line(scenario: Scenario, options: StudyOptions) -> str:
    """The scenario in one line: name, description, overrides, runs, backend."""
    description = scenario.values.get("scenario.description", "")
    overrides = ", ".join(options.overrides) or "no overrides"
    return (f"{scenario.name}: {description} ({overrides}; {options.runs} runs on "
            f"{options.backend})").replace(":  (", ": (")


def _headline_rows(risk: Mapping) -> list[list]:
    rows = []
    for key, label in HEADLINE:
        r = risk.get(key)
        if r is None:
            continue
        source = r.get("model", "exceedance fraction")
        if key == "empirical":
            source = f"{r.get('k', '?')}/{r.get('n', '?')} runs, Clopper-Pearson"
        rows.append([label, r["p"], _interval(r), f"{r['level']} ({level_name(r['level'])})",
                     f"{_level_upper(r)} ({level_name(_level_upper(r))})", source])
    return rows


def risk_matrix_rows(marks: Mapping[str, list[str]]) -> list[list[str]]:
    """Rows of the risk matrix: probability level, then the risk level per severity category.

    ``marks`` maps a probability level to the labels shown in its category-I cell (e.g.
    ``{"D": ["joint estimate"], "B": ["joint upper bound"]}``).
    """
    rows = []
    bounds = {lv: lower for lv, _, lower in LEVELS}
    upper = {lv: prev for (lv, _, _), (_, _, prev) in zip(LEVELS[1:], LEVELS[:-1], strict=True)}
    for level, name, _ in LEVELS:
        span = (f"p > {bounds[level]:g}" if level == "A" else
                f"p <= {upper[level]:g}" if level == "E" else
                f"{bounds[level]:g} < p <= {upper[level]:g}")
        cells = list(RISK_MATRIX[level])
        if marks.get(level):
            cells[0] += " <- " + ", ".join(marks[level])
        rows.append([f"{level} {name} ({span})", *cells])
    return rows


#: Names of the direct estimators in the headline.
RELIABILITY_METHODS = {"subset": "subset simulation", "is": "importance sampling",
                       "mc": "Monte-Carlo"}


def direct_estimate_record(reliability: Mapping) -> dict:
    """The direct estimate of ``reliability.json`` as a headline risk record (with its levels)."""
    return {"p": reliability["p"], "ci_low": reliability["ci_low"],
            "ci_high": reliability["ci_high"], "level": risk_level(float(reliability["p"])),
            "level_upper": risk_level(float(reliability["ci_high"])),
            "model": f"{RELIABILITY_METHODS.get(reliability['method'], reliability['method'])}, "
                     f"{reliability['n_flights']} flights"}


def direct_estimate_check(risk: Mapping | None, reliability: Mapping | None
                          ) -> tuple[list[str], list[str]]:
    """Whether the direct estimate on the simulator agrees with the paper's model risk.

    Parameters
    ----------
    risk : mapping or None
        ``analysis.json``'s ``risk`` (its ``joint`` record is the model risk).
    reliability : mapping or None
        The content of ``reliability/reliability.json`` (None: no direct estimate).

    Returns
    -------
    (paragraphs, warnings) : (list of str, list of str)
        The agreement stated as a paragraph when the two 95 % intervals overlap, as a warning
        when they do not; a warning too when the estimator did not converge.
    """
    if not reliability:
        return [], []
    direct = direct_estimate_record(reliability)
    text = (f"Direct estimate on the simulator ({direct['model']}): p = "
            f"{format_cell(direct['p'])}, 95 % interval {_interval(direct)}")
    warnings = []
    if not reliability.get("converged", True):
        warnings.append(f"{text}: the estimator did not converge (reliability.json); the "
                        "direct estimate is not settled.")
    model = (risk or {}).get("joint")
    if model is None:
        return [text + "; no model risk to compare it with."], warnings
    overlap = direct["ci_low"] <= model["ci_high"] and model["ci_low"] <= direct["ci_high"]
    versus = (f"the joint model risk {format_cell(model['p'])} ({_interval(model)}, "
              f"{model.get('model', 'copula')})")
    if overlap:
        return [f"{text}. It agrees with {versus}: the two 95 % intervals overlap."], warnings
    warnings.append(f"Model and direct estimate disagree: {text}, while {versus}; the two "
                    "95 % intervals do not overlap, so the fitted tails and copula do not "
                    "represent the flights.")
    return [], warnings


def spot_check_text(check: Mapping | None) -> tuple[list[str], list[str]]:
    """The JSBSim spot-check of a native run as ``(paragraphs, warnings)`` (empty: none)."""
    if not check:
        return [], []
    worst = check["max_abs_diff"]
    text = (f"JSBSim spot-check of the native backend: {check['n_checked']} runs re-flown on "
            f"JSBSim with the same draws; largest |dV_min| {worst['v_min_mps']:.3g} m/s, "
            f"largest |dalpha_max| {worst['alpha_max_deg']:.3g} deg, statuses "
            f"{'equal' if check['status_agree'] else 'differ'} (campaign/spotcheck.json)")
    if check["within_tolerance"]:
        return [text + ": the native backend agrees with the reference."], []
    tol = check["tolerance"]
    return [], [text + f": outside the tolerance ({tol['v_min_mps']:g} m/s, "
                f"{tol['alpha_max_deg']:g} deg) or with other statuses; the native results "
                "are not confirmed by JSBSim."]


def _answer_sections(outcome: StudyOutcome, scenario: Scenario, options: StudyOptions,
                     written: datetime.datetime) -> list[Section]:
    """The first screen: warnings, the risks with their levels; then the risk matrix."""
    codes = {w.get("code") for w in (outcome.analysis or {}).get("warnings") or []
             if isinstance(w, Mapping)}
    warnings = [w for w in claim_warnings(outcome.analysis, outcome.counts)
                if not _covered(w, codes)]  # each warning once
    warnings += [f"Statistics: {w}" for w in statistics_warnings(outcome.analysis)]
    risk_or_none = (outcome.analysis or {}).get("risk")
    direct_paragraphs, direct_warnings = direct_estimate_check(risk_or_none, outcome.reliability)
    check_paragraphs, check_warnings = spot_check_text(outcome.spot_check)
    warnings += direct_warnings + check_warnings
    facts = (f"Scenario {scenario_line(scenario, options)}. Root seed {options.seed}; report "
             f"written {written:%Y-%m-%d %H:%M} UTC.")
    conditional = (
        "Every probability here is conditional on the scenario: the chance of a loss of control "
        "given that this icing encounter, these faults and this pilot happen (one flight of the "
        "scenario), not a rate per flight hour; a per-hour figure needs the exposure rate of the "
        "scenario, which this study does not estimate.")
    if outcome.analysis is None or not outcome.analysis.get("risk"):
        reason = outcome.analysis_error or "the statistics gave no risk"
        return [Section("Answer", "answer", warnings=warnings,
                        paragraphs=[facts, f"No risk computed: {reason}.", *direct_paragraphs,
                                    *check_paragraphs])]
    risk = dict(outcome.analysis["risk"])
    if outcome.reliability:
        risk["direct"] = direct_estimate_record(outcome.reliability)
    answer = Section(
        "Answer", "answer", warnings=warnings,
        paragraphs=[facts, conditional, *direct_paragraphs, *check_paragraphs],
        tables=[Table("Flight risk of the scenario with its 95 % interval and the MIL-STD-882 "
                      "probability level of the estimate and of the interval's upper bound",
                      ["risk", "estimate p", "95 % interval", "level of the estimate",
                       "level of the upper bound", "from"], _headline_rows(risk))])
    marks: dict[str, list[str]] = {}
    for key in ("joint", "empirical", "direct"):
        if key in risk:
            marks.setdefault(risk[key]["level"], []).append(f"{key} estimate")
            marks.setdefault(_level_upper(risk[key]), []).append(f"{key} upper bound")
    joint = risk.get("joint", risk["empirical"])
    cell = RISK_MATRIX[joint["level"]][0]
    cell_upper = RISK_MATRIX[_level_upper(joint)][0]
    matrix = Section(
        "Severity and risk matrix", "matrix",
        paragraphs=[
            f"Severity: {SEVERITY[2]}, MIL-STD-882 category {SEVERITY[0]} ({SEVERITY[1]}).",
            f"With the joint estimate the hazard is level {joint['level']}-{SEVERITY[0]}, risk "
            f"{cell}; at the upper end of its interval it is {_level_upper(joint)}-"
            f"{SEVERITY[0]}, risk {cell_upper}."],
        tables=[Table("MIL-STD-882E risk assessment matrix (Table III): risk level by "
                      "probability level and severity category; the arrows mark where the "
                      "joint, the empirical (and the direct) risk fall for a catastrophic "
                      "hazard",
                      ["probability level", *SEVERITY_COLUMNS], risk_matrix_rows(marks))])
    return [answer, matrix]


def _provenance_section(outcome: StudyOutcome, scenario: Scenario,
                        options: StudyOptions) -> Section:
    campaign_manifest = json.loads((outcome.out_dir / "campaign" / "manifest.json").read_text())
    rows = [
        ["scenario", scenario.name],
        ["description", scenario.values.get("scenario.description", "")],
        ["overrides (--set)", ", ".join(options.overrides) or "none"],
        ["runs", options.runs],
        ["root seed", options.seed],
        ["backend", options.backend],
        ["sampling", campaign_manifest["sampling_method"]],
        ["code version", campaign_manifest["code_version"]],
    ]
    rows += [[f"package {k}", v] for k, v in campaign_manifest["packages"].items()]
    random_rows = [[key, dist.kind + "(" + ", ".join(f"{k}={v}" for k, v in dist.params.items())
                    + ")"] for key, dist in scenario.distributions.items()]
    xml_rows = [[path, digest[:16]] for path, digest in campaign_manifest["xml_sha256"].items()]
    return Section(
        "Provenance: scenario, versions and model files", "scenario",
        paragraphs=["Everything in this report was produced by one command from this scenario; "
                    "the campaign folder's manifest.json holds the full record."],
        tables=[Table("Study", ["item", "value"], rows),
                Table("Random quantities", ["field", "distribution"], random_rows),
                Table("Model files (SHA-256, first 16 hex digits)", ["file", "sha256"],
                      xml_rows)],
    )


def _runs_section(outcome: StudyOutcome) -> Section:
    total = sum(outcome.counts.values())
    rows = [[status, n, n / total if total else math.nan]
            for status, n in sorted(outcome.counts.items())]
    failed = total - outcome.counts.get("ok", 0)
    return Section(
        "Runs and failures", "runs",
        paragraphs=[f"{total} runs in the campaign database, {failed} not ok. Runs that ended "
                    "in ground impact or a non-finite state, or failed to trim, are recorded with "
                    "their status and left out of the statistics."],
        tables=[Table("Runs by status", ["status", "runs", "fraction"], rows)],
    )


def _nominal_section(outcome: StudyOutcome) -> Section:
    summary = json.loads((outcome.out_dir / "fig6" / "summary.json").read_text())
    record = summary["record"]
    keys = ("status", "v_min_mps", "t_v_min_s", "v_c_mps", "alpha_max_deg", "t_alpha_max_s",
            "alpha_c_deg", "nz_min_g", "nz_max_g", "phi_abs_max_deg", "altitude_loss_m",
            "stall_exceeded")
    return Section(
        "Nominal flight (Fig. 6 analogue)", "fig6",
        paragraphs=["The scenario's nominal draw, flown once: icing ramp, then the AOA-sensor "
                    "fault and the left-elevator jam, with the pilot in the loop."],
        tables=[Table("Extremes of the nominal flight", ["quantity", "value"],
                      [[k, record.get(k)] for k in keys])],
        figures=[Figure(outcome.out_dir / "fig6" / "flight.png", "Fig. 6 analogue: airspeed, "
                        "angle of attack, altitude, pitch surfaces, pitch attitude, pilot column, "
                        "icing severity, bank angle, wheel and load factor of the nominal flight")],
    )


def copula_table(header: list[str], rows: list[list],
                 records: list[Mapping]) -> tuple[list[str], list[list]]:
    """Table 5 without the duplicate rotations, with an "at bound" column.

    A rotation whose log-likelihood equals (to 1e-9 relative) that of a better-ranked rotation of
    the same family is the same fit (Frank and the Gaussian are radially symmetric) and is left
    out.
    """
    kept, seen = [], {}
    for row, record in zip(rows, records, strict=True):
        family, loglik = record["family"], record.get("loglik")
        previous = seen.get(family, [])
        if loglik is not None and any(abs(loglik - other) <= 1e-9 * max(abs(loglik), 1.0)
                                      for other in previous):
            continue
        seen.setdefault(family, []).append(loglik)
        kept.append([*row, copula_at_bound(record)])
    return [*header, "theta at a bound"], kept


def _statistics_sections(outcome: StudyOutcome) -> list[Section]:
    if outcome.analysis is None:
        return [Section("Statistics", "statistics",
                        paragraphs=[f"Not computed: {outcome.analysis_error}"])]
    built = analysis_tables(outcome.analysis)
    folder = outcome.out_dir / "analysis"
    orientation = [
        f"{name}: fitted as {v['fitted_variable']}"
        for name, v in outcome.analysis["variables"].items()
    ]
    describe = Section(
        "Extreme samples and marginal distributions", "marginals",
        paragraphs=["Orientation of the fitted variables: " + "; ".join(orientation) + "."],
        tables=[Table(ANALYSIS_CAPTIONS[name], *built[name])
                for name in ("table1_describe", "table2_parameters", "table3_gof_v_min",
                             "table4_gof_alpha_max")],
        figures=[Figure(folder / f, c) for f, c in ANALYSIS_FIGURES[:2]],
    )
    copulas = Section(
        "Dependence: copulas", "copulas",
        tables=[Table(ANALYSIS_CAPTIONS["table5_copulas"],
                      *copula_table(*built["table5_copulas"], outcome.analysis["copulas"]))],
        figures=[Figure(folder / f, c) for f, c in ANALYSIS_FIGURES[2:]],
    )
    sections = [describe, copulas]
    if "table_risk" in built:
        sections.append(Section(
            "Flight risk in detail", "risk",
            paragraphs=[
                "Joint flight risk P = 1 - P(V_min >= V_c, alpha_max <= alpha_c) from the best "
                "copula and the selected marginals; the empirical risk is the fraction of runs "
                "past either limit. The seed paper reports 0.0974 (V_min), 0.0793 (alpha_max) "
                "and 0.1082 (joint), level B, for its own aircraft and data."],
            tables=[Table(ANALYSIS_CAPTIONS["table_risk"], *built["table_risk"])],
        ))
    return sections


def _factors_section(outcome: StudyOutcome) -> Section | None:
    if outcome.factors is None:
        return None
    header, rows = table_rows(outcome.factors["combinations"])
    verdict = outcome.factors["monotone"]
    lines = []
    for key, v in verdict.items():
        if v["separated"]:
            lines.append(f"{key}: the risk grows with the number of factors here, with "
                         "non-overlapping intervals.")
        elif v["strict"]:
            lines.append(f"{key}: the risk grows with the number of factors here (point "
                         "estimates; some intervals overlap).")
        elif v["holds"]:
            lines.append(f"{key}: the risk does not decrease as factors are added, but some "
                         "combinations are equal, so it does not strictly grow here.")
        else:
            lines.append(f"{key}: the paper's finding does NOT hold here: "
                         + "; ".join(v["violations"]) + ".")
    return Section(
        "Combinations of unfavourable factors (Table 6 analogue)", "factors",
        paragraphs=[f"{outcome.factors['runs_per_combination']} runs per combination, the same "
                    "root seed in each (common random numbers).", *lines],
        tables=[Table("Table 6 analogue: risk per combination of factors, with the MIL-STD-882 "
                      "level of the estimate and of the interval's upper bound", header, rows)],
        figures=[Figure(outcome.out_dir / "factors" / "factors.png",
                        "Risk of each combination of unfavourable factors on a log axis: "
                        "model-based risks as bars with their 95 % intervals, the observed "
                        "fraction k/n as points with Clopper-Pearson intervals, the MIL-STD-882 "
                        "level borders as dashed lines")],
    )


def _choices_section(outcome: StudyOutcome) -> Section | None:
    if outcome.choices is None:
        return None
    from icerisk.study.choices import table_rows as choice_rows

    header, rows = choice_rows(outcome.choices)
    risks = [c["empirical"]["p"] for c in outcome.choices["choices"]]
    return Section(
        "Modelling choices: how far each moves the answer", "choices",
        paragraphs=[f"The scenario and one variant per modelling decision, "
                    f"{outcome.choices['runs_per_choice']} runs each with the same root seed "
                    "(the same draws of the random inputs in every row). Ground impacts and "
                    "non-finite runs count as risk events. Across these equally defensible "
                    f"choices the empirical risk ranges from {min(risks):.3g} to "
                    f"{max(risks):.3g}: read any single risk of this study with this table."],
        tables=[Table("Risk and hazard figures per modelling choice (MIL-STD-882 level of the "
                      "estimate / of the interval's upper bound)", header, rows)],
    )


def window_regions(csv_path: Path) -> list[dict]:
    """Share of the cells of each window panel in each colour region (from ``window.csv``).

    Returns
    -------
    list of dict
        Per panel, in panel order: ``panel`` (int), ``fields`` (panel-axis values), ``cells``
        and the fraction of cells (0..1) in each region ``green``, ``yellow``, ``red``,
        ``black``, ``none`` (no result).
    """
    with open(csv_path, newline="") as handle:
        rows = list(csv.DictReader(handle))
    fixed = {"cell", "panel", "panel_row", "panel_column", "status", "risk", "region"}
    panels: dict[int, dict] = {}
    for row in rows:
        entry = panels.setdefault(int(row["panel"]), {"panel": int(row["panel"]), "cells": 0,
                                                      "counts": {}, "fields": {}})
        entry["cells"] += 1
        entry["counts"][row["region"]] = entry["counts"].get(row["region"], 0) + 1
        entry["row"] = row
    out = []
    for index in sorted(panels):
        entry = panels[index]
        shares = {k: entry["counts"].get(k, 0) / entry["cells"]
                  for k in ("green", "yellow", "red", "black", "none")}
        fields = {k: float(v) for k, v in entry["row"].items()
                  if k not in fixed and not k.startswith("p_")}
        out.append({"panel": index, "cells": entry["cells"], "fields": fields, **shares})
    return out


def _window_panel_label(spec, fields: Mapping[str, float]) -> str:
    axes = [a for a in (spec.rows, spec.columns) if a is not None]
    return spec.panel_title({a.field: fields[a.field] for a in axes if a.field in fields})


def _green_by_column(spec, regions: list[dict]) -> str:
    """Sentence: mean green share of the panels for each value of the spec's column axis."""
    shares = [100.0 * r["green"] for r in regions]
    text = f"the green area covers {min(shares):.0f} % to {max(shares):.0f} % of a panel"
    axis = spec.columns
    if axis is None or not all(axis.field in r["fields"] for r in regions):
        return text + "."
    by_value: dict[float, list[float]] = {}
    for region in regions:
        by_value.setdefault(region["fields"][axis.field], []).append(100.0 * region["green"])
    means = "; ".join(f"{axis.label} = {value:g}: {sum(v) / len(v):.0f} %"
                      for value, v in sorted(by_value.items()))
    return f"{text}; mean green share by {axis.label}: {means}."


def _windows_section(outcome: StudyOutcome) -> Section | None:
    if not outcome.windows:
        return None
    from icerisk.window.run import load_spec

    figures, tables, paragraphs = [], [], [
        "Each cell is one flight from the same trimmed start with the commands of its "
        "coordinates; its colour is the risk value R of its integrated safety spectrum. The "
        "green region is the safe manipulation area; the table gives its share of each panel "
        "(the paper's finding: icing shrinks it)."]
    for name, info in outcome.windows.items():
        spec = load_spec(name)
        csv_path = Path(info["folder"]) / "window.csv"
        if csv_path.is_file():
            regions = window_regions(csv_path)
            rows = [[_window_panel_label(spec, panel["fields"]), panel["cells"],
                     *(round(100.0 * panel[k], 1) for k in ("green", "yellow", "red", "black"))]
                    for panel in regions]
            tables.append(Table(f"{spec.title}: share of each panel's cells per colour region, "
                                f"% ({info['cells']} cells, {info['wall_time_s']:.0f} s)",
                                ["panel", "cells", "green, safe (%)", "yellow, attention (%)",
                                 "red, danger (%)", "black, catastrophe (%)"], rows, digits=3))
            paragraphs.append(f"{name}: " + _green_by_column(spec, regions))
        figures += [Figure(Path(p), f"{spec.title}: risk value R of each cell over "
                           f"{spec.x.label} and {spec.y.label}, one panel per "
                           + " and ".join(a.label for a in (spec.rows, spec.columns)
                                          if a is not None)
                           + "; outlined lines are the borders between colour regions")
                    for p in info["files"]
                    if p.endswith(".png") and Path(p).name.startswith("window")]
    return Section("Flight safety windows (Figs 13-14 analogues)", "windows",
                   paragraphs=paragraphs, tables=tables, figures=figures)


def _hud_section(outcome: StudyOutcome) -> Section | None:
    if outcome.hud is None:
        return None
    return Section(
        "Icing indication and warning display (Fig. 15 analogue)", "hud",
        paragraphs=["Still frame of the nominal flight at its maximum angle of attack; "
                    "hud/hud.html replays the whole flight (play, pause, speed, time slider)."],
        figures=[Figure(Path(outcome.hud["png"]), "Icing warning display at the nominal "
                        "flight's maximum angle of attack: attitude with airspeed, AOA, "
                        "altitude, vertical speed and heading; iced control surfaces; status "
                        "messages; safety spectra up to this instant")],
    )


def _compare_section(outcome: StudyOutcome) -> Section | None:
    if outcome.compare is None:
        return None
    rows = []
    for key in ("v_min_mps", "alpha_max_deg"):
        c = outcome.compare[key]
        rows.append([key, c["ks_statistic"], c["ks_pvalue"]])
    figures = [Figure(Path(p), COMPARE_CAPTIONS.get(Path(p).name, Path(p).name))
               for p in outcome.compare.get("figures", [])]
    return Section(
        "JSBSim against the native model", "compare",
        tables=[Table("Two-sample Kolmogorov-Smirnov tests on the same draws",
                      ["variable", "K-S statistic", "K-S p-value"], rows)],
        figures=figures,
    )


def build_report(outcome: StudyOutcome, scenario: Scenario, options: StudyOptions,
                 written: datetime.datetime | None = None) -> dict:
    """Write ``report.html`` and ``report.md`` into the study folder; return their paths.

    Parameters
    ----------
    outcome : StudyOutcome
        What the study produced.
    scenario : Scenario
        The study's scenario.
    options : StudyOptions
        Its options.
    written : datetime.datetime, optional
        Date shown on the first screen (default: now, UTC).
    """
    written = written or datetime.datetime.now(datetime.UTC)
    lead = _answer_sections(outcome, scenario, options, written)
    sections = [*lead, _runs_section(outcome), _nominal_section(outcome),
                *_statistics_sections(outcome)]
    sections += [s for s in (_factors_section(outcome), _choices_section(outcome),
                             _windows_section(outcome),
                             _hud_section(outcome), _compare_section(outcome)) if s is not None]
    stage_rows = [[stage, wall] for stage, wall in outcome.stage_wall_s.items()]
    sections.append(Section("Run times", "timing",
                            tables=[Table("Wall time per stage", ["stage", "wall time (s)"],
                                          stage_rows)]))
    sections.append(_provenance_section(outcome, scenario, options))
    return write_report(outcome.out_dir, f"Flight risk under icing: {scenario.name}", sections,
                        subtitle="icerisk study report", lead=len(lead))
