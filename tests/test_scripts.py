"""Every paper-reproduction script runs on a tiny size and writes what its docstring promises."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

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
    done = subprocess.run([sys.executable, str(SCRIPTS / script), str(out), *TINY, *extra],
                          capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, f"{script} failed:\n{done.stdout}\n{done.stderr}"
    for name in files:
        assert (out / name).is_file() and (out / name).stat().st_size > 0, name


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
