"""Every paper-reproduction script runs on a tiny size and writes what its docstring promises."""

from __future__ import annotations

import csv
import sqlite3
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy import stats as sps

SCRIPTS = Path(__file__).resolve().parent.parent / "scripts"
#: Shortened paper case (icing to 20 s, faults at 20 s, 40 s flights), 30 runs.
TINY = ["--runs", "30", "--boot", "19", "--workers", "2",
        "--set", "scenario.duration_s=40", "--set", "icing.tmax_s=20",
        "--set", "faults.aoa.onset_s=20", "--set", "faults.elevator_left.onset_s=20"]
#: (script, extra arguments, files it must write under OUT)
CASES = [
    ("fig06_nominal_flight.py", [], ["fig6/flight.png", "fig6/timeseries.csv"]),
    ("table1_describe.py", [], ["table1_describe.csv", "table1_describe.md"]),
    ("table2_parameters.py", [], ["table2_parameters.md"]),
    ("table3_gof_v_min.py", [], ["table3_gof_v_min.md"]),
    ("table4_gof_alpha_max.py", [], ["table4_gof_alpha_max.md"]),
    ("table5_copulas.py", [], ["table5_copulas.md"]),
    ("fig08_marginals.py", [], ["fig8_marginals.png"]),
    ("fig09_joint_histogram.py", [], ["fig9_joint_histogram.png"]),
    ("fig10_copula_densities.py", [], ["fig10_copula_densities.png"]),
    ("fig07_credibility.py", [], ["fig7_credibility.png", "fig7_twosample.json"]),
    ("table6_factors.py", [], ["factors/table6_factors.md", "factors/factors.png"]),
    ("table7_palette.py", [], ["table7_palette.md"]),
    ("fig12_spectrum.py", [], ["fig12_spectrum.png"]),
    ("fig13_window_case1.py", ["--grid", "2"], ["window-case1/window.png"]),
    ("fig14_window_case2.py", ["--grid", "2"], ["window-case2/window.png"]),
]


@pytest.fixture(scope="module")
def out(tmp_path_factory):
    return tmp_path_factory.mktemp("paper")


@pytest.mark.slow
@pytest.mark.parametrize(("script", "extra", "files"), CASES, ids=[c[0] for c in CASES])
def test_script_writes_its_outputs(out, script, extra, files):
    _run_script(out, script, *extra)
    for name in files:
        assert (out / name).is_file() and (out / name).stat().st_size > 0, name


def _run_script(out, script, *extra):
    done = subprocess.run([sys.executable, str(SCRIPTS / script), str(out), *TINY, *extra],
                          capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, f"{script} failed:\n{done.stdout}\n{done.stderr}"


@pytest.mark.slow
def test_table1_holds_the_moments_of_the_campaigns_ok_runs(out):
    """Table 1 against the campaign database read here: the ok runs' V_min and alpha_max, with
    numpy's median and variance (ddof 1) and scipy's bias-corrected skewness and Pearson
    kurtosis. The CSV holds 6 significant digits, hence rel 1e-5."""
    _run_script(out, "table1_describe.py")
    db = sqlite3.connect(out / "campaign" / "results.sqlite")
    ok = np.array(db.execute("SELECT v_min_mps, alpha_max_deg FROM runs WHERE status = 'ok' "
                             "ORDER BY run_index").fetchall(), dtype=float)
    db.close()
    with (out / "table1_describe.csv").open() as fh:
        rows = {r["variable"]: r for r in csv.DictReader(fh)}
    assert set(rows) == {"v_min_mps", "alpha_max_deg"}
    for j, name in enumerate(("v_min_mps", "alpha_max_deg")):
        x, row = ok[:, j], rows[name]
        assert int(row["n"]) == x.size
        assert float(row["median"]) == pytest.approx(np.median(x), rel=1e-5)
        assert float(row["variance"]) == pytest.approx(np.var(x, ddof=1), rel=1e-5)
        assert float(row["skewness"]) == pytest.approx(sps.skew(x, bias=False), rel=1e-5)
        assert float(row["kurtosis (Pearson)"]) == pytest.approx(
            sps.kurtosis(x, fisher=False, bias=False), rel=1e-5)


@pytest.mark.slow
def test_tables_2_to_5_hold_no_raw_missing_values(out):
    for script in ("table2_parameters.py", "table3_gof_v_min.py", "table4_gof_alpha_max.py",
                   "table5_copulas.py"):
        _run_script(out, script)
        name = script.removesuffix(".py")
        text = (out / f"{name}.md").read_text()
        cells = [c.strip() for line in text.splitlines()[2:] for c in line.strip("|").split("|")]
        assert len(text.splitlines()) > 2, name  # a header and at least one row
        # a value that could not be computed says why ("n/a (...)"); an empty note is fine
        assert not {"None", "nan", "NaN", "inf"} & set(cells), name


def test_table7_iced_envelope_is_tighter(tmp_path):
    """The stall-AOA break points fall and the stall-speed ones rise with ice."""
    done = subprocess.run([sys.executable, str(SCRIPTS / "table7_palette.py"), str(tmp_path)],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    rows = [line.split(",") for line in (tmp_path / "table7_palette.csv").read_text().splitlines()]
    by_key = {(r[0], float(r[2]), r[3]): [float(v) for v in r[4:]] for r in rows[1:]}
    clean, iced = by_key[("angle of attack", 0.0, "high")], by_key[("angle of attack", 0.3, "high")]
    assert all(i < c for i, c in zip(iced, clean, strict=True))
    clean, iced = by_key[("true airspeed", 0.0, "low")], by_key[("true airspeed", 0.3, "low")]
    assert all(i > c for i, c in zip(iced, clean, strict=True))
