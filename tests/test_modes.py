"""Modes of the linearised aircraft against small linear models built here from published data.

The reference models below are independent of JSBSim and of the aircraft XML: the numbers are
typed from /work/shared/reference/transport-747.md (Heffley & Jewell, NASA CR-2144, as
republished in Caughey's Cornell notes, Table 5.3, conditions 2, 5 and 9; the Etkin & Reid,
*Dynamics of Flight* 3rd ed., lateral set at 40,000 ft / Mach 0.8), the equations are the
small-perturbation stability-axis equations of level flight, the atmosphere is closed-form ISA.
Both models neglect the speed dependence of thrust, CD_q, CD_alphadot, CY_p and CY_r (not in
the tables) and take Cm = 0 at trim.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from icerisk.fdm.trim import (
    LATERAL_STATES,
    LONGITUDINAL_STATES,
    ModeIdentificationError,
    identify_modes,
    lateral_modes,
    longitudinal_modes,
)

G_MPS2 = 9.80665
FT_M = 0.3048
LBF_N = 4.4482216152605
SLUGFT2_KGM2 = 1.3558179483314

# Geometry and mass ("Geometry and mass", [V] CR-2144)
S_M2 = 5500.0 * FT_M**2
B_M = 195.68 * FT_M
CBAR_M = 27.31 * FT_M
WEIGHT_CRUISE_LBF = 636_636.0

#: Heffley & Jewell longitudinal columns: altitude (ft; "SL" flown at 100 ft, clear of the
#: ground, 0.3 % denser), Mach, weight (lbf), Iyy (slug ft^2), CL, CD, derivatives per rad (rate
#: derivatives on c/2V). Condition 2 is flaps 20, gear up; 5 and 9 are clean.
HEFFLEY = {
    2: dict(altitude_ft=100.0, mach=0.25, weight_lbf=564_032.0, iyy_slugft2=32.3e6, CL=1.11,
            CD=0.102, CL_alpha=5.70, CD_alpha=0.66, Cm_alpha=-1.26, CL_alphadot=6.7,
            Cm_alphadot=-3.2, CL_q=5.40, Cm_q=-20.8, CL_M=0.0, CD_M=0.0, Cm_M=0.0),
    5: dict(altitude_ft=20_000.0, mach=0.50, weight_lbf=WEIGHT_CRUISE_LBF, iyy_slugft2=33.1e6,
            CL=0.680, CD=0.0393, CL_alpha=4.67,
            CD_alpha=0.366, Cm_alpha=-1.146, CL_alphadot=6.53, Cm_alphadot=-3.35, CL_q=5.13,
            Cm_q=-20.7, CL_M=-0.0875, CD_M=0.0, Cm_M=0.121),
    9: dict(altitude_ft=40_000.0, mach=0.80, weight_lbf=WEIGHT_CRUISE_LBF, iyy_slugft2=33.1e6,
            CL=0.660, CD=0.0415, CL_alpha=4.92,
            CD_alpha=0.425, Cm_alpha=-1.033, CL_alphadot=5.91, Cm_alphadot=-6.41, CL_q=6.00,
            Cm_q=-24.0, CL_M=0.205, CD_M=0.0275, Cm_M=0.166),
}

#: Etkin & Reid lateral set at 40,000 ft, Mach 0.8 (condition 9): stability axes, per rad
#: (rate derivatives on b/2V); inertias in kg m^2, stability axes.
ETKIN_LATERAL_9 = dict(Cy_beta=-0.8771, Cl_beta=-0.2797, Cn_beta=0.1946, Cl_p=-0.3295,
                       Cn_p=-0.04073, Cl_r=0.3040, Cn_r=-0.2737,
                       Ix=0.247e8, Iz=0.673e8, Izx=-0.212e7)


def isa(altitude_m: float) -> tuple[float, float]:
    """ISA density (kg/m^3) and speed of sound (m/s): 6.5 K/km to 11 km, 216.65 K above."""
    r_air = 287.05287
    if altitude_m <= 11_000.0:
        temperature = 288.15 - 0.0065 * altitude_m
        pressure = 101_325.0 * (temperature / 288.15) ** (G_MPS2 / (0.0065 * r_air))
    else:
        temperature = 216.65
        pressure = 22_632.06 * math.exp(-G_MPS2 * (altitude_m - 11_000.0) / (r_air * temperature))
    return pressure / (r_air * temperature), math.sqrt(1.4 * r_air * temperature)


def flight_condition(altitude_ft: float, mach: float,
                     weight_lbf: float = WEIGHT_CRUISE_LBF) -> tuple[float, float, float]:
    """True airspeed (m/s), dynamic pressure times wing area (N) and mass (kg)."""
    rho, sound = isa(altitude_ft * FT_M)
    u0 = mach * sound
    return u0, 0.5 * rho * u0**2 * S_M2, weight_lbf * LBF_N / G_MPS2


def longitudinal_matrix(condition: int) -> np.ndarray:
    """State matrix of ``[du (m/s), alpha (rad), q (rad/s), theta (rad)]``.

    ``m du' = X_u du + X_a a - m g theta``; ``(m u0 - Z_ad) a' = Z_u du + Z_a a + (Z_q + m u0) q``;
    ``Iy q' = M_u du + M_a a + M_ad a' + M_q q``; ``theta' = q``, where ``X_u = -Q (2 CD +
    M CD_M) / u0``, ``X_a = Q (CL - CD_alpha)``, ``Z_u = -Q (2 CL + M CL_M) / u0``,
    ``Z_a = -Q (CL_alpha + CD)``, ``(Z_ad, Z_q) = -Q c/(2 u0) (CL_alphadot, CL_q)``,
    ``M_u = Q c M Cm_M / u0``, ``M_a = Q c Cm_alpha``, ``(M_ad, M_q) = Q c c/(2 u0) (Cm_alphadot,
    Cm_q)`` and ``Q = qbar S``.
    """
    d = HEFFLEY[condition]
    u0, Q, m = flight_condition(d["altitude_ft"], d["mach"], d["weight_lbf"])
    iyy = d["iyy_slugft2"] * SLUGFT2_KGM2
    c, mach, k = CBAR_M, d["mach"], CBAR_M / (2.0 * u0)
    x_u = -Q * (2.0 * d["CD"] + mach * d["CD_M"]) / u0
    x_a = Q * (d["CL"] - d["CD_alpha"])
    z_u = -Q * (2.0 * d["CL"] + mach * d["CL_M"]) / u0
    z_a = -Q * (d["CL_alpha"] + d["CD"])
    z_ad, z_q = -Q * k * d["CL_alphadot"], -Q * k * d["CL_q"]
    m_u, m_a = Q * c * mach * d["Cm_M"] / u0, Q * c * d["Cm_alpha"]
    m_ad, m_q = Q * c * k * d["Cm_alphadot"], Q * c * k * d["Cm_q"]
    alpha_row = np.array([z_u, z_a, z_q + m * u0, 0.0]) / (m * u0 - z_ad)
    return np.array([
        [x_u / m, x_a / m, 0.0, -G_MPS2],
        alpha_row,
        (np.array([m_u, m_a, m_q, 0.0]) + m_ad * alpha_row) / iyy,
        [0.0, 0.0, 1.0, 0.0],
    ])


def lateral_matrix_condition_9() -> np.ndarray:
    """State matrix of ``[beta (rad), p, r (rad/s), phi (rad)]`` from the Etkin set.

    ``beta' = Y_b beta / (m u0) - r + g phi / u0``; ``Ix p' - Izx r' = L``;
    ``Iz r' - Izx p' = N``; ``phi' = p``, with ``Y_b = Q Cy_beta``, ``L_b = Q b Cl_beta``,
    ``(L_p, L_r) = Q b b/(2 u0) (Cl_p, Cl_r)`` and likewise for ``N``.
    """
    d, h = ETKIN_LATERAL_9, HEFFLEY[9]
    u0, Q, m = flight_condition(h["altitude_ft"], h["mach"])
    b, k = B_M, B_M / (2.0 * u0)
    moments = Q * b * np.array([
        [d["Cl_beta"], k * d["Cl_p"], k * d["Cl_r"], 0.0],
        [d["Cn_beta"], k * d["Cn_p"], k * d["Cn_r"], 0.0],
    ])
    inertia = np.array([[d["Ix"], -d["Izx"]], [-d["Izx"], d["Iz"]]])
    return np.vstack([
        [Q * d["Cy_beta"] / (m * u0), 0.0, -1.0, G_MPS2 / u0],
        np.linalg.solve(inertia, moments),
        [0.0, 1.0, 0.0, 0.0],
    ])


def reference_modes(condition: int) -> dict:
    """Modes of the reference linear models at a Heffley condition (lateral only at 9)."""
    modes = longitudinal_modes(np.linalg.eigvals(longitudinal_matrix(condition)))
    if condition == 9:
        modes.update(lateral_modes(np.linalg.eigvals(lateral_matrix_condition_9())))
    return modes


def relative_error(value: float, reference: float) -> float:
    return abs(value - reference) / abs(reference)


# ------------------------------------------------------------------ identification (pure)
def companion(roots: list[complex]) -> np.ndarray:
    """Real companion matrix whose eigenvalues are ``roots`` (closed under conjugation)."""
    coefficients = np.real(np.poly(roots))
    n = len(roots)
    matrix = np.zeros((n, n))
    matrix[0] = -coefficients[1:]
    matrix[1:, :-1] = np.eye(n - 1)
    return matrix


def test_second_order_pair_gives_closed_form_frequency_damping_and_period():
    # lambda = -zeta wn +- i wn sqrt(1 - zeta^2) for wn = 1.2 rad/s, zeta = 0.4
    wn, zeta = 1.2, 0.4
    wd = wn * math.sqrt(1 - zeta**2)
    pair = [complex(-zeta * wn, wd), complex(-zeta * wn, -wd)]
    small = [complex(-0.004, 0.07), complex(-0.004, -0.07)]
    modes = longitudinal_modes(np.linalg.eigvals(companion(pair + small)))
    sp = modes["short_period"]
    # companion-matrix eigenvalues are exact to ~1e-12 for this well-conditioned quartic
    assert sp["wn_rad_s"] == pytest.approx(wn, rel=1e-9)
    assert sp["zeta"] == pytest.approx(zeta, rel=1e-9)
    assert sp["period_s"] == pytest.approx(2 * math.pi / wd, rel=1e-9)
    assert sp["eigenvalue"] == pytest.approx([-zeta * wn, wd], rel=1e-9)
    assert modes["phugoid"]["wn_rad_s"] == pytest.approx(abs(small[0]), rel=1e-9)


def test_overdamped_short_period_reports_real_roots_and_no_period():
    roots = [-2.0, -0.5, complex(-0.01, 0.08), complex(-0.01, -0.08)]
    sp = longitudinal_modes(np.array(roots, dtype=complex))["short_period"]
    assert sp["period_s"] is None
    assert sp["wn_rad_s"] == pytest.approx(1.0, rel=1e-12)  # sqrt(2.0 * 0.5)
    assert sp["zeta"] == pytest.approx(1.25, rel=1e-12)  # (2.0 + 0.5) / (2 * 1.0)


def test_lateral_roots_are_labelled_by_kind_and_size():
    roots = np.array([-0.6, complex(-0.03, 0.9), complex(-0.03, -0.9), 0.01])
    modes = lateral_modes(roots)
    assert modes["roll"]["time_constant_s"] == pytest.approx(1 / 0.6, rel=1e-12)
    assert modes["spiral"]["time_constant_s"] == pytest.approx(-100.0, rel=1e-12)  # divergent
    assert modes["dutch_roll"]["eigenvalue"] == pytest.approx([-0.03, 0.9], rel=1e-12)


def test_unexpected_patterns_raise_instead_of_mislabelling():
    with pytest.raises(ModeIdentificationError, match="time scale"):
        longitudinal_modes(np.array([complex(-0.3, 0.5), complex(-0.3, -0.5),
                                     complex(-0.2, 0.4), complex(-0.2, -0.4)]))
    with pytest.raises(ModeIdentificationError, match="one complex pair"):
        lateral_modes(np.array([complex(-0.03, 0.9), complex(-0.03, -0.9),
                                complex(-0.2, 0.1), complex(-0.2, -0.1)]))


def test_identify_modes_takes_the_blocks_out_of_a_jsbsim_ordered_matrix():
    names = ("Vt", "Alpha", "Theta", "Q", "Beta", "Phi", "P", "Psi", "R", "Latitude",
             "Longitude", "Alt")
    lon, lat = longitudinal_matrix(9), lateral_matrix_condition_9()
    A = np.zeros((12, 12))
    # reference orders: lon [du, alpha, q, theta], lat [beta, p, r, phi]
    lon_order = [names.index(n) for n in ("Vt", "Alpha", "Q", "Theta")]
    lat_order = [names.index(n) for n in ("Beta", "P", "R", "Phi")]
    A[np.ix_(lon_order, lon_order)] = lon
    A[np.ix_(lat_order, lat_order)] = lat
    modes = identify_modes(A, names)
    expected = reference_modes(9)
    for name in ("short_period", "phugoid", "dutch_roll"):
        assert modes[name]["wn_rad_s"] == pytest.approx(expected[name]["wn_rad_s"], rel=1e-9)
    assert modes["coupling"] < 1e-9  # exactly block-diagonal
    assert set(LONGITUDINAL_STATES) | set(LATERAL_STATES) <= set(names)


# --------------------------------------------- nonlinear model against the linear references
HEFFLEY_FLAPS_DEG = {2: 20.0, 5: 0.0, 9: 0.0}


@pytest.fixture(scope="module")
def jsbsim_modes():
    """Modes of the JSBSim model at Heffley conditions 2, 5 and 9 (gear up, CG 0.25 MAC)."""
    import icerisk

    return {condition: icerisk.modes(altitude_ft=d["altitude_ft"], mach=d["mach"],
                                     flaps_deg=HEFFLEY_FLAPS_DEG[condition],
                                     weight_lbf=d["weight_lbf"], cg_mac=0.25, gear_down=False)
            for condition, d in HEFFLEY.items()}


@pytest.mark.parametrize("condition", [2, 5, 9])
def test_short_period_matches_the_published_derivatives(jsbsim_modes, condition):
    model, reference = jsbsim_modes[condition]["short_period"], reference_modes(condition)
    reference = reference["short_period"]
    # The model takes Cm_alpha, Cm_q, Cm_alphadot and CL_alpha from the same table, so the
    # differences left are the thrust-line moment, the trim CL (thrust carries ~1.5 % of the
    # weight), the CL_alphadot sign convention (< 1 % on the short period, transport-747.md),
    # the model's Iyy from its mass stations (1.4 % below the published value at condition 2:
    # 0.7 % on wn) and the finite-difference linearisation: 3 % on wn, 5 % on zeta.
    wn_error = relative_error(model["wn_rad_s"], reference["wn_rad_s"])
    zeta_error = relative_error(model["zeta"], reference["zeta"])
    assert wn_error < 0.03, f"short-period wn off by {wn_error:.1%}"
    assert zeta_error < 0.05, f"short-period zeta off by {zeta_error:.1%}"


@pytest.mark.parametrize("condition", [2, 5, 9])
def test_phugoid_matches_the_published_derivatives(jsbsim_modes, condition):
    model, reference = jsbsim_modes[condition]["phugoid"], reference_modes(condition)["phugoid"]
    # The reference uses constant published CL_M, CD_M, Cm_M, the model piecewise-linear Mach
    # tables between the data points: 10 % on the frequency.
    wn_error = relative_error(model["wn_rad_s"], reference["wn_rad_s"])
    assert wn_error < 0.10, f"phugoid wn off by {wn_error:.1%}"
    # The reference holds thrust constant; a jet's thrust lapse with speed (up to T/u0 per m/s)
    # adds up to (D / (m u0)) / (2 wn) = g (CD/CL) / u0 / (2 wn) to the damping ratio.
    d = HEFFLEY[condition]
    u0 = flight_condition(d["altitude_ft"], d["mach"], d["weight_lbf"])[0]
    thrust_lapse_bound = G_MPS2 * d["CD"] / d["CL"] / u0 / (2.0 * reference["wn_rad_s"])
    zeta_gap = abs(model["zeta"] - reference["zeta"])
    assert zeta_gap < thrust_lapse_bound, f"phugoid zeta gap {zeta_gap:.4f}"


def test_dutch_roll_and_roll_match_the_etkin_set(jsbsim_modes):
    model, reference = jsbsim_modes[9], reference_modes(9)
    # The model uses the Etkin set at Mach 0.8 plus two estimated terms the set lacks
    # (CY_p -0.05, CY_r 0.45: they move the reference Dutch roll by 0.0004 1/s); 5 % on the
    # Dutch-roll frequency and the roll time constant, 0.01 on the Dutch-roll damping ratio
    # (a third of its value 0.034: it is a small difference of yaw-damping terms).
    dr_wn = relative_error(model["dutch_roll"]["wn_rad_s"], reference["dutch_roll"]["wn_rad_s"])
    dr_zeta = abs(model["dutch_roll"]["zeta"] - reference["dutch_roll"]["zeta"])
    roll = relative_error(model["roll"]["time_constant_s"], reference["roll"]["time_constant_s"])
    assert dr_wn < 0.05, f"Dutch-roll wn off by {dr_wn:.1%}"
    assert dr_zeta < 0.01, f"Dutch-roll zeta off by {dr_zeta:.4f}"
    assert roll < 0.05, f"roll time constant off by {roll:.1%}"


def test_spiral_matches_the_etkin_set(jsbsim_modes):
    model, reference = jsbsim_modes[9]["spiral"], reference_modes(9)["spiral"]
    # The spiral root is proportional to Cl_beta Cn_r - Cl_r Cn_beta, a difference of two
    # products that are 23 % apart; a 2 % error in one derivative moves it by about 9 %: 20 %.
    error = relative_error(model["time_constant_s"], reference["time_constant_s"])
    assert error < 0.20, f"spiral time constant off by {error:.1%}"


@pytest.mark.parametrize("condition", [2, 5, 9])
def test_linearisation_decouples_at_a_symmetric_trim(jsbsim_modes, condition):
    # Wings level, no sideslip: the cross blocks are finite-difference noise. 1e-5 1/s is
    # 1e-3 of the slowest mode modulus used (the spiral, 7e-3 1/s).
    assert jsbsim_modes[condition]["coupling"] < 1e-5


@pytest.mark.slow  # the first cli.main of a process imports every sub-command (3-8 s)
def test_cli_modes_prints_json_and_a_readable_table(capsys):
    from icerisk.cli import main as cli

    assert cli.main(["modes", "--altitude-ft", "20000", "--mach", "0.5", "--flaps-deg", "0",
                     "--weight-lbf", "636636", "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    for name in ("short_period", "phugoid", "dutch_roll"):
        assert set(printed[name]) >= {"eigenvalue", "wn_rad_s", "zeta", "period_s"}
    for name in ("roll", "spiral"):
        assert set(printed[name]) >= {"eigenvalue", "time_constant_s"}
    assert cli.main(["modes", "--altitude-ft", "20000", "--mach", "0.5", "--flaps-deg", "0",
                     "--weight-lbf", "636636"]) == 0
    table = capsys.readouterr().out
    sp = printed["short_period"]
    assert f"{sp['wn_rad_s']:.4f}" in table and "dutch_roll" in table and "spiral" in table
