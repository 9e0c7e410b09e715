"""icerisk.fdm.polar: JSBSim polars against the envelope (a second code path), published
derivatives and the icing factors; files written; bad input."""

import csv

import numpy as np
import pytest

from icerisk import envelope
from icerisk.fdm import polar

STEP_DEG = 0.25
ALPHAS = np.arange(-4.0, 24.0 + 0.5 * STEP_DEG, STEP_DEG)


@pytest.fixture(scope="module")
def study_polar():
    return polar.polar(10, 0.365, [0.0, 0.1, 0.2, 0.3], ALPHAS)


@pytest.mark.parametrize("flaps_deg", [0, 20])
def test_polar_peak_is_the_envelope_stall_other_flaps(flaps_deg):
    result = polar.polar(flaps_deg, 0.3, [0.0, 0.3], ALPHAS, altitude_m=1000.0)
    _check_peak_agreement(result)


def test_polar_peak_is_the_envelope_stall(study_polar):
    _check_peak_agreement(study_polar)


def _check_peak_agreement(result):
    # Two code paths: JSBSim's axis sums on an alpha grid against icerisk.envelope's own
    # evaluation of the XML. The grid peak lies within one step of alpha_c, and its CL within
    # one step times the steepest slope near the peak (0.1 per deg) of CLmax.
    stall = result.stall
    assert np.all(np.abs(stall["alpha_c_deg"] - stall["envelope_alpha_c_deg"]) <= STEP_DEG)
    assert np.all(np.abs(stall["cl_max"] - stall["envelope_cl_max"]) <= 0.1 * STEP_DEG)
    assert np.all(stall["cl_max"] <= stall["envelope_cl_max"] + 1e-9)  # the true peak is higher


def test_lift_slope_and_lateral_derivatives_at_condition_2():
    # Heffley & Jewell condition 2 (SL, Mach 0.25, flaps 20) [V]: CL_alpha 5.70, CY_beta -0.96,
    # Cl_beta -0.221, Cn_beta 0.150 per rad. The model reproduces them within 0.2 %
    # (tests/test_aircraft_derivatives.py); 3 % allows the polar's finite differences
    result = polar.polar(20, 0.25, [0.0], np.array([4.7, 5.7, 6.7]), altitude_m=0.0)
    rows = result.rows
    cl_alpha = (rows["CL"][2] - rows["CL"][0]) / np.radians(2.0)
    assert cl_alpha == pytest.approx(5.70, rel=0.03)
    assert rows["CY_beta_per_rad"][1] == pytest.approx(-0.96, rel=0.03)
    assert rows["Cl_beta_per_rad"][1] == pytest.approx(-0.221, rel=0.03)
    assert rows["Cn_beta_per_rad"][1] == pytest.approx(0.150, rel=0.03)


def test_lateral_derivatives_scale_by_the_twin_otter_factors(study_polar):
    # (1 + eta K): all-iced K of CY_beta and Cn_beta -2.963, Cl_beta -1.481 (icing-pilot-risk.md)
    rows = study_polar.rows
    at = (rows["alpha_deg"] == 2.0)
    clean, iced = at & (rows["eta"] == 0.0), at & (rows["eta"] == 0.3)
    for name, k in (("CY_beta_per_rad", -2.963), ("Cl_beta_per_rad", -1.481),
                    ("Cn_beta_per_rad", -2.963)):
        assert rows[name][iced][0] / rows[name][clean][0] == pytest.approx(1 + 0.3 * k, rel=1e-6)


def test_polar_lift_is_the_envelope_lift_curve(study_polar):
    # below the stall the JSBSim CL at zero surfaces equals the envelope's wing-body curve
    rows = study_polar.rows
    mine = (rows["eta"] == 0.3) & (rows["alpha_deg"] <= 5.0)
    qbar_psf = 0.5 * float(envelope.isa_density_kg_m3(3000.0)) * (0.365 * 328.58) ** 2 \
        / envelope.PSF_TO_PA
    curve = envelope.lift_coefficient(10, 0.365, 0.3, rows["alpha_deg"][mine], qbar_psf)
    # the ISA speed of sound above is rounded to 0.01 m/s: 1e-4 relative in qbar, less in CL
    np.testing.assert_allclose(rows["CL"][mine], curve, rtol=1e-4)


def test_write_polar_files(tmp_path):
    result = polar.write_polar(tmp_path, 10, 0.365, [0.0, 0.3], np.arange(0.0, 20.0, 1.0))
    with (tmp_path / "polar.csv").open() as handle:
        table = list(csv.DictReader(handle))
    assert tuple(table[0]) == polar.COLUMNS
    assert len(table) == 2 * 20
    with (tmp_path / "stall.csv").open() as handle:
        stall = list(csv.DictReader(handle))
    assert [float(r["alpha_c_deg"]) for r in stall] == pytest.approx(
        list(result.stall["alpha_c_deg"]), abs=1e-5)
    assert (tmp_path / "polar.png").stat().st_size > 10_000


@pytest.mark.parametrize("kwargs, field", [
    ({"flaps_deg": 7}, "flaps_deg"), ({"mach": 0.95}, "mach"), ({"etas": [0.1, 0.5]}, "eta"),
    ({"alphas_deg": [0.0, 50.0, 51.0]}, "alpha_deg"), ({"alphas_deg": [2.0, 1.0, 3.0]},
                                                        "alphas_deg"),
    ({"shape": "nose"}, "shape"), ({"altitude_m": -50.0}, "altitude_m")])
def test_bad_input_names_the_field(kwargs, field):
    args = {"flaps_deg": 10, "mach": 0.365, "etas": [0.0], "alphas_deg": [0.0, 1.0, 2.0],
            **kwargs}
    flaps, mach, etas, alphas = (args.pop(k) for k in ("flaps_deg", "mach", "etas",
                                                       "alphas_deg"))
    with pytest.raises(ValueError, match=field):
        polar.polar(flaps, mach, etas, alphas, **args)


def test_polar_command_writes_the_stall_of_each_eta(tmp_path, capsys):
    """``icerisk polar`` as a user types it: the files, and the polar's stall (grid peak) within
    one grid step (1 deg here) of the envelope's, for each eta asked."""
    from icerisk.cli.main import main

    out = tmp_path / "polar"
    assert main(["polar", "--flaps-deg", "1", "--eta", "0,0.3", "--alpha-deg", "0,20,1",
                 "--out", str(out)]) == 0
    assert {p.name for p in out.iterdir()} >= {"polar.csv", "stall.csv", "polar.png"}
    with (out / "stall.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    assert [float(r["eta"]) for r in rows] == [0.0, 0.3]
    for r in rows:
        assert abs(float(r["alpha_c_deg"]) - float(r["envelope_alpha_c_deg"])) <= 1.0
    assert "eta 0.300: alpha_c" in capsys.readouterr().out
    assert main(["polar", "--alpha-deg", "5,1,1", "--out", str(out)]) == 2
