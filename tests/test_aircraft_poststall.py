"""Clean lift, pitching moment and drag of the transport747 through the stall, against Hanke.

The coefficients are JSBSim's own (forces and moments of the aerodynamics, no time step) at
imposed angles of attack, controls neutral (direct law, elevators and stabilizer at 0), Mach
0.30, flaps up. The published points are Hanke & Nordwall's clean *basic rigid* curves vs
alpha_wing = alpha_FRL + 2 deg (/work/shared/reference/transport-747.md, [T]: digitized
graphs, +-10-20 %). "Rigid": the model's aeroelastic lift loss is 1 - 4.85e-4 qbar, so the
points are flown at 40,000 ft where qbar is 25 psf and the loss 1.2 %, inside the tolerance.
JSBSim derives an alpha-dot from an imposed state; its terms are removed (the curves are
static).
"""

from __future__ import annotations

import math

import pytest

from icerisk import aircraft
from icerisk.fdm import session as fdm

MACH = 0.30
ALTITUDE_FT = 40_000.0
#: Hanke clean basic rigid lift vs alpha_wing (deg), Mach 0.30, attached flow [T].
LIFT = {-5.0: -0.47, 5.0: 0.41, 10.0: 0.86, 15.0: 1.15}
#: Hanke clean basic rigid Cm vs alpha_wing (deg), about 25 % MAC [T].
PITCH = {-5.0: 0.27, 0.0: 0.14, 10.0: -0.10, 15.0: -0.14, 20.0: -0.29, 25.0: -0.57}
#: Tolerances: the data's own precision, 20 % of the value ([T] digitized, +-10-20 %), with an
#: absolute floor of 0.03 for the moment: 3.5 % of the Cm graph's span (-0.57..0.27), the
#: reading error of a digitized curve near its zero crossing (at 10 deg 20 % would be 0.02).
RELATIVE = 0.20
CM_FLOOR = 0.03


@pytest.fixture(scope="module")
def coefficients():
    session = fdm.session()
    session.set_initial_conditions(altitude_m=ALTITUDE_FT * 0.3048, speed_mps=100.0)
    session.reset({**aircraft.configuration_properties(564_032, 0.25, 0.0, False),
                   "fcs/fbw/engaged": 0})
    out = {}
    for alpha_wing in (-5.0, 0.0, 5.0, 10.0, 15.0, 18.0, 20.0, 25.0, 28.0, 30.0):
        alpha = alpha_wing - 2.0
        session.set_properties({"ic/mach": MACH, "ic/alpha-deg": alpha, "ic/theta-deg": alpha,
                                "ic/beta-deg": 0.0, "ic/p-rad_sec": 0.0, "ic/q-rad_sec": 0.0,
                                "ic/r-rad_sec": 0.0})
        session.exec.run_ic()
        assert session.get("velocities/mach") == pytest.approx(MACH, abs=1e-6)
        for name in ("elevator-left", "elevator-right", "stabilizer"):
            assert session.get(f"fcs/{name}-pos-deg") == 0.0
        qs, chord = session.get("aero/qbar-area"), session.get("metrics/cbarw-ft")
        lift = session.get("forces/fwz-aero-lbs") - session.get("aero/coefficient/CL_alphadot")
        moment = session.get("moments/m-aero-lbsft") - session.get(
            "aero/coefficient/Cm_alphadot")
        out[alpha_wing] = dict(CL=lift / qs, CD=session.get("forces/fwx-aero-lbs") / qs,
                               Cm=moment / (qs * chord))
    return out


@pytest.mark.parametrize("alpha_wing", sorted(LIFT))
def test_attached_lift_matches_hanke(coefficients, alpha_wing):
    assert coefficients[alpha_wing]["CL"] == pytest.approx(LIFT[alpha_wing], rel=RELATIVE)


def test_clean_lift_breaks_inside_the_buffet_band(coefficients):
    # The clean 747 has no sharp CLmax (Hanke's rigid curve still rises to 1.37 at 25 deg);
    # the reference asks a risk model for a clean CLmax of 1.2-1.35 with a lift break after
    # it [I], which the model follows instead of Hanke's curve beyond 15 deg.
    lift = {a: c["CL"] for a, c in coefficients.items()}
    peak = max(lift, key=lift.get)
    assert 1.2 <= lift[peak] <= 1.35 and 10.0 <= peak <= 20.0
    assert lift[25.0] < lift[peak] - 0.1  # a real break, not a plateau at CLmax


@pytest.mark.parametrize("alpha_wing", sorted(PITCH))
def test_pitching_moment_matches_hanke_through_the_stall(coefficients, alpha_wing):
    model, reference = coefficients[alpha_wing]["Cm"], PITCH[alpha_wing]
    allowed = max(RELATIVE * abs(reference), CM_FLOOR)
    assert abs(model - reference) <= allowed, (alpha_wing, model, reference)


def test_post_stall_pitch_break_is_nose_down(coefficients):
    # Hanke: -0.056 /deg between 20 and 25 deg (-0.29 to -0.57), steeper than the attached
    # slope (-0.024 /deg, 0 to 10 deg); a nose-up stall moment flattens or reverses it.
    slope = (coefficients[25.0]["Cm"] - coefficients[20.0]["Cm"]) / 5.0
    assert slope == pytest.approx((-0.57 + 0.29) / 5.0, rel=RELATIVE)


@pytest.mark.parametrize("alpha_wing", [28.0, 30.0])
def test_separated_flow_force_is_normal_to_the_wing(coefficients, alpha_wing):
    """Post-stall drag rise: on a fully separated wing the resultant is normal to the chord
    (pressure force; the leading-edge suction is gone), so the chordwise force coefficient
    C_A = C_D cos(alpha_w) - C_L sin(alpha_w) is left with skin friction and forebody drag, of
    the order of the zero-lift drag CD0 (0.016-0.043 in the reference). |C_A| <= 0.1 covers
    that; a post-stall drag twice the model's puts C_A at +0.35."""
    c = coefficients[alpha_wing]
    a = math.radians(alpha_wing)
    chordwise = c["CD"] * math.cos(a) - c["CL"] * math.sin(a)
    assert abs(chordwise) <= 0.1, chordwise
    assert c["CD"] > 4 * coefficients[10.0]["CD"]  # and the drag has really risen
