"""Assemble the study report (``report.html`` and ``report.md``) from a study's outputs.

Every number in the report is read from the JSON the stages wrote (``analysis/analysis.json``,
``factors/factors.json``, the campaign manifest, ``fig6/summary.json``) and formatted by
:func:`icerisk.study.document.format_cell`, so the report and the JSON cannot disagree.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import TYPE_CHECKING

from icerisk.stats.analysis import tables as analysis_tables
from icerisk.study.document import Figure, Section, Table, write_report
from icerisk.study.factors import table_rows

if TYPE_CHECKING:
    from icerisk.scenario import Scenario
    from icerisk.study.options import StudyOptions, StudyOutcome

#: Table captions of the analysis tables, by their name in :func:`icerisk.stats.analysis.tables`.
ANALYSIS_CAPTIONS = {
    "table1_describe": "Table 1 analogue: statistics of the extreme samples",
    "table2_parameters": "Table 2 analogue: fitted parameters of the six marginal families",
    "table3_gof_v_min": "Table 3 analogue: goodness of fit, V_min",
    "table4_gof_alpha_max": "Table 4 analogue: goodness of fit, alpha_max",
    "table5_copulas": "Table 5 analogue: copulas (families x rotations), ranked by AIC",
    "table_risk": "Flight risk probabilities with 95 % intervals and MIL-STD-882 levels",
}
#: Figures of the analysis folder with their captions.
ANALYSIS_FIGURES = (
    ("fig7_credibility.png", "Fig. 7 analogue: scatter and QQ plots of the extremes"),
    ("fig8_marginals.png", "Fig. 8 analogue: densities and distribution functions of the fits"),
    ("fig9_joint_histogram.png", "Fig. 9 analogue: joint histogram of the extremes"),
    ("fig10_copula_densities.png", "Fig. 10 analogue: densities of the fitted copulas"),
)


def _scenario_section(outcome: StudyOutcome, scenario: Scenario,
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
        "Scenario and manifest", "scenario",
        paragraphs=["Everything below was produced by one command from this scenario; the "
                    "campaign folder's manifest.json holds the full record."],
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
                      [[k, record[k]] for k in keys])],
        figures=[Figure(outcome.out_dir / "fig6" / "flight.png", "Fig. 6 analogue: the "
                        "nominal flight under icing, AOA bias and left-elevator jam")],
    )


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
        tables=[Table(ANALYSIS_CAPTIONS["table5_copulas"], *built["table5_copulas"])],
        figures=[Figure(folder / f, c) for f, c in ANALYSIS_FIGURES[2:]],
    )
    sections = [describe, copulas]
    if "table_risk" in built:
        risk = outcome.analysis["risk"]
        joint = risk["joint"]
        sections.append(Section(
            "Flight risk", "risk",
            paragraphs=[
                f"Joint flight risk P = 1 - P(V_min >= V_c, alpha_max <= alpha_c) from the "
                f"best copula: {joint['p']:.4g} (95 % interval {joint['ci_low']:.4g} .. "
                f"{joint['ci_high']:.4g}), MIL-STD-882 level {joint['level']} "
                f"({joint['level_name']}). The seed paper reports 0.0974 (V_min), 0.0793 "
                "(alpha_max) and 0.1082 (joint), level B, for its own aircraft and data."],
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
        tables=[Table("Table 6 analogue: risk per combination of factors", header, rows)],
        figures=[Figure(outcome.out_dir / "factors" / "factors.png",
                        "Risk per combination of unfavourable factors")],
    )


def _windows_section(outcome: StudyOutcome) -> Section | None:
    if not outcome.windows:
        return None
    figures, rows = [], []
    for name, info in outcome.windows.items():
        rows.append([name, info["title"], info["cells"], info["wall_time_s"]])
        figures += [Figure(Path(p), f"{name}: {Path(p).stem}") for p in info["files"]
                    if p.endswith(".png") and Path(p).name.startswith("window")]
    return Section(
        "Flight safety windows (Figs 13-14 analogues)", "windows",
        paragraphs=["Each cell is one flight from the same trimmed start; its colour is the "
                    "risk value R of its integrated safety spectrum."],
        tables=[Table("Safety windows", ["window", "title", "cells", "wall time (s)"], rows)],
        figures=figures,
    )


def _hud_section(outcome: StudyOutcome) -> Section | None:
    if outcome.hud is None:
        return None
    return Section(
        "Icing indication and warning display (Fig. 15 analogue)", "hud",
        paragraphs=["Still frame of the nominal flight at its maximum angle of attack; "
                    "hud/hud.html replays the whole flight with a time slider."],
        figures=[Figure(Path(outcome.hud["png"]), "Icing warning display, still frame")],
    )


def _compare_section(outcome: StudyOutcome) -> Section | None:
    if outcome.compare is None:
        return None
    rows = []
    for key in ("v_min_mps", "alpha_max_deg"):
        c = outcome.compare[key]
        rows.append([key, c["ks_statistic"], c["ks_pvalue"]])
    figures = [Figure(Path(p), Path(p).stem) for p in outcome.compare.get("figures", [])]
    return Section(
        "JSBSim against the native model", "compare",
        tables=[Table("Two-sample Kolmogorov-Smirnov tests on the same draws",
                      ["variable", "K-S statistic", "K-S p-value"], rows)],
        figures=figures,
    )


def build_report(outcome: StudyOutcome, scenario: Scenario, options: StudyOptions) -> dict:
    """Write ``report.html`` and ``report.md`` into the study folder; return their paths."""
    sections = [_scenario_section(outcome, scenario, options), _runs_section(outcome),
                _nominal_section(outcome), *_statistics_sections(outcome)]
    sections += [s for s in (_factors_section(outcome), _windows_section(outcome),
                             _hud_section(outcome), _compare_section(outcome)) if s is not None]
    stage_rows = [[stage, wall] for stage, wall in outcome.stage_wall_s.items()]
    sections.append(Section("Run times", "timing",
                            tables=[Table("Wall time per stage", ["stage", "wall time (s)"],
                                          stage_rows)]))
    return write_report(outcome.out_dir, f"Flight risk under icing: {scenario.name}", sections,
                        subtitle="icerisk study report")
