"""transport747 icing: eta(t) ramp, icing factors of every term, stall AOA/CLmax loss, iced trim."""

import math
from xml.etree import ElementTree as ET

import numpy as np
import pytest

from icerisk import aircraft, envelope
from icerisk.fdm import session as fdm
from icerisk.paths import jsbsim_root

#: Published K of the NASA Twin Otter (icing-pilot-risk.md): (all iced, tail iced, wing iced).
#: Blank tail/wing entries are 0; terms absent from the table have K = 0 in every set.
PUBLISHED_K = {
    "CD_0": (6.527, 1.588, 2.644), "CD_alpha": (-0.143, -0.045, -0.032),
    "CD_alpha2": (-1.598, -0.584, -0.137), "CL_alpha": (-1.481, -0.366, -0.833),
    "CL_q": (-0.207, -0.207, -0.207), "CL_de_left": (-1.407, -1.056, -0.340),
    "CL_de_right": (-1.407, -1.056, -0.340), "Cm_alpha": (-1.467, -0.532, -0.283),
    "Cm_q": (-0.519, -0.519, -0.519), "Cm_de_left": (-1.481, -1.248, -0.265),
    "Cm_de_right": (-1.481, -1.248, -0.265), "CY_beta": (-2.963, 0, 0), "CY_dr": (-1.185, 0, 0),
    "Cl_beta": (-1.481, 0, 0), "Cl_p": (-1.481, 0, 0), "Cl_da_left": (-1.481, 0, 0),
    "Cl_da_right": (-1.481, 0, 0), "Cl_dr": (-1.185, 0, 0), "Cn_beta": (-2.963, 0, 0),
    "Cn_r": (-0.889, 0, 0), "Cn_dr": (-1.185, 0, 0),
    # model choices documented in icing.xml: the stabilizer and the elevators' rolling moment
    # take the elevator's factor, the pitch-break shape the Cm_alpha factor
    "CL_ih": (-1.407, -1.056, -0.340), "Cm_ih": (-1.481, -1.248, -0.265),
    "Cm_stall": (-1.467, -0.532, -0.283),
    "Cl_de_left": (-1.407, -1.056, -0.340), "Cl_de_right": (-1.407, -1.056, -0.340),
}
ALPHADOT_TERMS = ("CL_alphadot", "Cm_alphadot")
#: Terms of the wing-body lift curve, scaled together about the zero-lift line by the lift factor.
LIFT_CURVE_TERMS = ("CL_0", "CL_alpha", "CL_flap")


def aero_terms() -> list[str]:
    """Names of every aerodynamic term of the aircraft XML (``aero/coefficient/<name>``)."""
    root = ET.parse(aircraft.aircraft_file()).getroot()
    return [f.get("name").removeprefix("aero/coefficient/")
            for axis in root.iter("axis") for f in axis.findall("function")]


@pytest.fixture(scope="module")
def session():
    return fdm.session()


def trim_study(session, eta: float):
    study = aircraft.study_configuration()
    session.set_initial_conditions(altitude_m=study.altitude_m, speed_mps=study.airspeed_mps)
    props = aircraft.configuration_properties(study.weight_lbf, study.cg_mac, study.flaps_deg,
                                              study.gear_down)
    props.update({"icing/eta-final": eta, "icing/t0-s": 0.0, "icing/tmax-s": 0.0})
    session.reset(props)
    return session.trim()


def eta_closed_form(t_s: float, eta_final: float, t0_s: float, tmax_s: float) -> float:
    if t_s >= tmax_s:
        return eta_final
    if t_s < t0_s:
        return 0.0
    return eta_final * (t_s - t0_s) / (tmax_s - t0_s)


@pytest.mark.parametrize("t0_s, tmax_s", [(0.3, 1.1), (0.0, 0.8), (0.5, 0.5)])
def test_eta_ramp_closed_form(session, t0_s, tmax_s):
    trim_study(session, 0.0)
    session.set_properties({"icing/eta-final": 0.27, "icing/t0-s": t0_s, "icing/tmax-s": tmax_s})
    worst = 0.0
    for _ in range(75):
        session.step()
        t = session.sim_time_s
        worst = max(worst, abs(session.get("icing/eta") - eta_closed_form(t, 0.27, t0_s, tmax_s)))
    assert worst < 1e-12, f"largest |eta - closed form| = {worst:.3g}"
    assert session.get("icing/eta") == 0.27


@pytest.mark.parametrize("shape", [0, 1, 2])
def test_icing_factors_are_the_published_table(session, shape):
    trim_study(session, 0.0)
    session.set("icing/shape", shape)
    session.exec.run_ic()
    for term in aero_terms():
        expected = PUBLISHED_K.get(term, (0.0, 0.0, 0.0))[shape]
        assert session.get(f"icing/k/{term}") == pytest.approx(expected, abs=1e-12), term


def test_icing_set_follows_the_shape_across_frames_and_resets(session):
    """The K set is selected only when icing/shape changes, yet always matches the shape.

    The selecting channel runs in the frame after a shape change and in the first frame after
    each reset (icing/shape-selected is declared -1); shapes are visited in an order where a
    stale set would show: 0 -> 2 within a run, then resets to 1, 1 again and 0.
    """
    def k_set():
        return [session.get(f"icing/k/{term}") for term in ("CL_alpha", "CD_0", "Cm_de_left")]

    def published(shape):
        return [PUBLISHED_K[term][shape] for term in ("CL_alpha", "CD_0", "Cm_de_left")]

    trim_study(session, 0.0)
    assert k_set() == pytest.approx(published(0), abs=1e-12)
    session.set("icing/shape", 2)
    session.step()
    assert k_set() == pytest.approx(published(2), abs=1e-12)
    assert session.get("icing/shape-selected") == 2
    for shape in (1, 1, 0):
        study = aircraft.study_configuration()
        session.set_initial_conditions(altitude_m=study.altitude_m, speed_mps=study.airspeed_mps)
        session.reset({**aircraft.configuration_properties(), "icing/shape": float(shape)})
        assert k_set() == pytest.approx(published(shape), abs=1e-12), shape
        session.step()
        assert session.get("icing/k-select") == 0.0  # unchanged shape: the set is not re-selected


def test_every_term_scales_by_its_icing_factor(session):
    # A state where every term is non-zero: post-stall alpha (20 deg, stall at 16.7 deg),
    # sideslip, rates, deflected surfaces (stuck through the fault channel, so exactly known),
    # gear down. The stall-AOA shift is switched off (k-alpha-stall 0) so that only the factors
    # differ between clean and iced, and the terms without a published K get user values, which
    # checks that their factor properties are wired too.
    trim_study(session, 0.0)
    props = {"ic/alpha-deg": 20.0, "ic/beta-deg": 2.0, "ic/p-rad_sec": 0.02,
             "ic/q-rad_sec": 0.01, "ic/r-rad_sec": -0.015, "gear/gear-cmd-norm": 1.0,
             "icing/k-alpha-stall-deg": 0.0, "icing/tmax-s": 0.0}
    stuck = {"elevator-left": 2.0, "elevator-right": -1.0, "aileron-left": 3.0,
             "aileron-right": 1.5, "rudder": 2.5}
    for surface, deg in stuck.items():
        props.update({f"fault/{surface}/mode": 1, f"fault/{surface}/stuck-deg": deg,
                      f"fault/{surface}/onset-s": 0.0})
    terms = aero_terms()
    user_terms = [t for t in terms if t not in PUBLISHED_K]
    for index, term in enumerate(user_terms):
        props[f"icing/k/{term}"] = (-1.0) ** index * 0.1 * (index + 1)

    def coefficients(eta):
        session.set_properties(dict(props, **{"icing/eta-final": eta}))
        session.exec.run_ic()
        return ({t: session.get(f"aero/coefficient/{t}") for t in terms},
                session.get("aero/alphadot-rad_sec"))

    clean, alphadot_clean = coefficients(0.0)
    iced, alphadot_iced = coefficients(0.3)
    for term in terms:
        assert clean[term] != 0.0, f"{term} is zero in the test state"
        k = session.get(f"icing/k/{term}")
        assert k != 0.0, term
        if term in ALPHADOT_TERMS:
            # alpha-dot comes from the accelerations, which icing changes: compare per alpha-dot
            ratio = (iced[term] / alphadot_iced) / (clean[term] / alphadot_clean)
        else:
            ratio = iced[term] / clean[term]
        expected = 1.0 + 0.3 * k
        if term in LIFT_CURVE_TERMS:
            # the whole wing-body lift also carries the lift-slope factor, at the severity
            # min(eta, eta-lift-tested) (transport747.xml aero/lift-ice-factor)
            eta_lift = min(0.3, session.get("icing/eta-lift-tested"))
            lift_factor = 1.0 + eta_lift * session.get("icing/k/CL_alpha")
            expected = lift_factor * (1.0 if term == "CL_alpha" else expected)
        # only float rounding separates the two: 1e-9 relative
        assert ratio == pytest.approx(expected, rel=1e-9), f"{term}: K {k}, ratio {ratio}"


def test_stall_aoa_and_clmax_fall_with_icing(session):
    trim_study(session, 0.0)
    alpha_clean, clmax_clean = session.get("aero/alpha-stall-deg"), session.get("aero/cl-max")
    k_alpha = session.get("icing/k-alpha-stall-deg")
    trim_study(session, 0.3)
    alpha_iced, clmax_iced = session.get("aero/alpha-stall-deg"), session.get("aero/cl-max")
    assert alpha_iced == pytest.approx(alpha_clean - 0.3 * k_alpha, abs=1e-9)
    # the pairing chosen from the iced-wing reviews (docs/aircraft.md): horn/ridge ice that costs
    # 40-60 % of CLmax moves the stall from 15-18 deg to about 6-10 deg; leading-edge ice on
    # wings costs 30-50 % of CLmax
    assert 6.0 <= alpha_iced <= 10.0
    assert 0.50 <= clmax_iced / clmax_clean <= 0.70


def test_clmax_is_the_peak_of_the_lift_curve(session):
    # aero/cl-max must equal the maximum over alpha of the wing-body lift build-up (an
    # independent sweep of JSBSim's own terms), clean and iced
    names = ("CL_0", "CL_alpha", "CL_flap")
    for eta in (0.0, 0.3):
        trim_study(session, eta)
        qbar_area, alpha0 = session.get("aero/qbar-area"), session.get("aero/alpha-deg")
        peak, peak_alpha = -math.inf, None
        for alpha in np.arange(alpha0, 25.0, 0.05):
            session.set("ic/alpha-deg", float(alpha))
            session.exec.run_ic()
            cl = sum(session.get(f"aero/coefficient/{n}") for n in names) / qbar_area
            if cl > peak:
                peak, peak_alpha = cl, alpha
        session.set("ic/alpha-deg", alpha0)
        session.exec.run_ic()
        # the sweep keeps qbar, so only the 0.05 deg grid separates the two: 1e-3 in CL
        assert peak == pytest.approx(session.get("aero/cl-max"), abs=1e-3), eta
        assert peak_alpha == pytest.approx(session.get("aero/alpha-stall-deg"), abs=0.06)


def test_iced_trim_has_more_alpha_and_drag(session):
    clean = trim_study(session, 0.0)
    iced = trim_study(session, 0.3)
    # the iced curve keeps its zero-lift angle alpha_0 and has the slope factor f_L, so the same
    # CL needs (alpha - alpha_0) / f_L; the extra drag is met by more thrust, whose lift and the
    # re-trimmed tail take up to 0.3 deg of that
    alpha_0 = clean.alpha_deg - clean.cl / (
        session.get("aero/cl-alpha-rigid-per-rad") * session.get("aero/aeroelastic-factor")
        * math.pi / 180.0)
    f_l = session.get("aero/lift-ice-factor")
    assert iced.alpha_deg == pytest.approx(alpha_0 + (clean.alpha_deg - alpha_0) / f_l, abs=0.3)
    assert iced.cd > 1.3 * clean.cd
    assert iced.throttle > clean.throttle
    # the study point keeps a margin to the iced stall AOA (docs/aircraft.md): > 5 deg
    assert session.get("aero/alpha-stall-deg") - iced.alpha_deg > 5.0


@pytest.mark.parametrize("flaps, mach, eta", [(0, 0.2, 0.0), (10, 0.365, 0.0), (10, 0.365, 0.3),
                                              (20, 0.25, 0.15), (30, 0.2, 0.4), (0, 0.8, 0.1)])
def test_envelope_matches_jsbsim(session, flaps, mach, eta):
    # second implementation: icerisk.envelope evaluates the XML with numpy; JSBSim flies it
    session.set_initial_conditions(altitude_m=3000.0, mach=mach)
    props = aircraft.configuration_properties(564_032, 0.25, flaps, False)
    props.update({"icing/eta-final": eta, "icing/tmax-s": 0.0})
    session.reset(props)
    qbar = session.get("aero/qbar-psf")
    # the envelope finds the peak of the lift curve by a search to ALPHA_TOLERANCE_DEG; the
    # curve's slope (under 0.1 per deg) turns that into under 1e-5 of CL
    assert envelope.stall_alpha_deg(flaps, mach, eta) == pytest.approx(
        session.get("aero/alpha-stall-deg"), abs=envelope.ALPHA_TOLERANCE_DEG)
    assert envelope.cl_max(flaps, mach, eta, qbar) == pytest.approx(
        session.get("aero/cl-max"), abs=1e-5)


def test_stall_speed_brackets_the_trim_limit(session):
    # closed-form check of V_c: at V_c the required wing-body CL equals CLmax; JSBSim trims
    # at 1.1 V_c (alpha below alpha_c) and cannot trim at 0.9 V_c
    study = aircraft.study_configuration()
    mach_guess = 0.25
    v_c = envelope.stall_speed_mps(study.weight_lbf, study.flaps_deg, mach_guess, 0.0,
                                   study.altitude_m)
    rho = float(envelope.isa_density_kg_m3(study.altitude_m))
    weight_n = study.weight_lbf * envelope.LBF_TO_N
    clmax = envelope.cl_max(study.flaps_deg, mach_guess, 0.0,
                            0.5 * rho * v_c**2 / envelope.PSF_TO_PA)
    assert weight_n / (0.5 * rho * v_c**2 * envelope.wing_area_m2()) == pytest.approx(clmax,
                                                                                     rel=1e-6)
    props = aircraft.configuration_properties(study.weight_lbf, study.cg_mac, study.flaps_deg,
                                              False)
    session.set_initial_conditions(altitude_m=study.altitude_m, speed_mps=1.1 * v_c)
    session.reset(props)
    result = session.trim()
    assert result.alpha_deg < session.get("aero/alpha-stall-deg")
    session.set_initial_conditions(altitude_m=study.altitude_m, speed_mps=0.9 * v_c)
    session.reset(props)
    assert not session.trim(strict=False).converged


def test_envelope_rejects_bad_input():
    with pytest.raises(ValueError, match="eta"):
        envelope.stall_alpha_deg(10, 0.3, 0.5)
    with pytest.raises(ValueError, match="mach"):
        envelope.stall_alpha_deg(10, float("nan"), 0.1)
    with pytest.raises(ValueError, match="weight_lbf"):
        envelope.stall_speed_mps(100.0, 10, 0.3, 0.1, 3000.0)
    with pytest.raises(ValueError, match="shape"):
        envelope.stall_alpha_deg(10, 0.3, 0.1, shape="nose")


def test_k_alpha_default_read_from_interface_xml():
    root = ET.parse(jsbsim_root() / "systems" / "interface.xml").getroot()
    declared = [p for p in root.iter("property") if p.text.strip() == "icing/k-alpha-stall-deg"]
    assert envelope.default_k_alpha_stall_deg() == float(declared[0].get("value"))
