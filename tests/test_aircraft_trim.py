"""transport747 trim: force balance, Heffley conditions 2, 5, 9, study point, hands-off flight."""

import math

import pytest

from icerisk import aircraft
from icerisk.fdm import session as fdm

EARTH_RATE_RAD_S = 7.292115e-5
THRUST_LINE_DEG = 2.5  # nose-up to the FRL (transport-747.md [V])

#: Heffley & Jewell conditions (transport-747.md, Table 5.3 republication [V]). "SL" is flown at
#: 100 ft so the gear and structure contacts stay clear of the ground (0.4 % less pressure).
HEFFLEY = {
    2: dict(ic=dict(altitude_ft=100.0, mach=0.25), weight=564_032, flaps=20.0,
            alpha=5.70, cl=1.11),
    5: dict(ic=dict(altitude_ft=20_000.0, mach=0.50), weight=636_636, flaps=0.0,
            alpha=6.80, cl=0.680),
    9: dict(ic=dict(altitude_ft=40_000.0, mach=0.80), weight=636_636, flaps=0.0,
            alpha=4.60, cl=0.660),
}


@pytest.fixture(scope="module")
def session():
    return fdm.session()


def trim(session, ic, weight, flaps, eta=0.0):
    session.set_initial_conditions(**ic)
    props = aircraft.configuration_properties(weight, 0.25, flaps, False)
    props.update({"icing/eta-final": eta, "icing/tmax-s": 0.0})
    session.reset(props)
    return session.trim()


def thrust_lbf(session):
    return sum(session.get(f"propulsion/engine[{i}]/thrust-lbs") for i in range(4))


def supported_weight_lbf(session):
    """m (g - centrifugal relief) at the trim point: the vertical force the wing and thrust carry.

    JSBSim flies over a rotating WGS84 Earth (the ICs are on the equator, heading north): the
    Earth rotation and the flight-path curvature V^2/R relieve gravity.
    """
    radius = session.get("position/radius-to-vehicle-ft")
    speed = session.get("velocities/vt-fps")
    g_eff = (session.get("accelerations/gravity-ft_sec2") - EARTH_RATE_RAD_S**2 * radius
             - speed**2 / radius)
    return session.get("inertia/mass-slugs") * g_eff, g_eff


@pytest.mark.parametrize("condition", sorted(HEFFLEY))
def test_lift_balances_weight(session, condition):
    c = HEFFLEY[condition]
    result = trim(session, c["ic"], c["weight"], c["flaps"])
    supported, _ = supported_weight_lbf(session)
    thrust_lift = thrust_lbf(session) * math.sin(math.radians(result.alpha_deg + THRUST_LINE_DEG))
    lift = result.cl * session.get("aero/qbar-area")
    # level trim: L + T sin(alpha + 2.5 deg) = m g_eff. The residual is the flight-path angle
    # and the trim tolerance (1e-2 ft/s^2 on wdot = 3e-4 g): 0.2 % bounds it
    error = (lift + thrust_lift) / supported - 1.0
    assert abs(error) < 2e-3, f"(L + T sin)/(m g) - 1 = {error:.2e}"


@pytest.mark.parametrize("condition", sorted(HEFFLEY))
def test_heffley_alpha_and_cl(session, condition):
    c = HEFFLEY[condition]
    result = trim(session, c["ic"], c["weight"], c["flaps"])
    # alpha: published to 0.1 deg (rounding +-0.05) and the table's CL = W/(qS) within 0.5 %
    # (0.07 deg at CL_alpha 4.7): 0.15 deg
    assert result.alpha_deg == pytest.approx(c["alpha"], abs=0.15), result.alpha_deg
    # CL: the published CL is W/(qS) (flat non-rotating Earth, thrust not counted); compare the
    # same quantity, the model's wing + thrust lift scaled to standard gravity. 1 %: the
    # published CL column agrees with W/(qS) within 0.5 %, plus the alpha tolerance above
    _, g_eff = supported_weight_lbf(session)
    thrust_lift = thrust_lbf(session) * math.sin(math.radians(result.alpha_deg + THRUST_LINE_DEG))
    cl_equivalent = ((result.cl * session.get("aero/qbar-area") + thrust_lift)
                     / session.get("aero/qbar-area") * 32.174 / g_eff)
    error = cl_equivalent / c["cl"] - 1.0
    assert abs(error) < 0.01, f"CL {cl_equivalent:.4f} vs {c['cl']}: {100 * error:+.2f} %"


def test_study_point_trim(session):
    study = aircraft.study_configuration()
    result = trim(session, dict(altitude_m=study.altitude_m, speed_mps=study.airspeed_mps),
                  study.weight_lbf, study.flaps_deg)
    # direct law, column 0: the elevators sit at 0 and the stabilizer carries the trim
    assert abs(result.elevator_left_deg) < 1e-9 and abs(result.elevator_right_deg) < 1e-9
    low, high = aircraft.surface_travel_deg("stabilizer")
    assert low + 2.0 < result.stabilizer_deg < high - 1.0
    assert 0.2 < result.throttle < 0.8
    # stall margin of the chosen configuration (docs/aircraft.md): ice-free 10+ deg of alpha
    assert session.get("aero/alpha-stall-deg") - result.alpha_deg > 10.0


@pytest.mark.parametrize("condition", [2, 5, 9, "study"])
def test_hands_off_flight_stays_trimmed(session, condition):
    # 60 s hands off after trim: the trim is a true equilibrium of the flown model (no drift
    # beyond the slow phugoid excitation by the trim residuals)
    if condition == "study":
        study = aircraft.study_configuration()
        c = dict(ic=dict(altitude_m=study.altitude_m, speed_mps=study.airspeed_mps),
                 weight=study.weight_lbf, flaps=study.flaps_deg)
    else:
        c = HEFFLEY[condition]
    result = trim(session, c["ic"], c["weight"], c["flaps"])
    altitude_ft, speed_fps = session.get("position/h-sl-ft"), session.get("velocities/vt-fps")
    worst_alpha = worst_phi = 0.0
    for _ in range(int(60.0 / session.dt_s)):
        session.step()
        worst_alpha = max(worst_alpha, abs(session.get("aero/alpha-deg") - result.alpha_deg))
        worst_phi = max(worst_phi, abs(session.get("attitude/phi-deg")))
    assert worst_alpha < 0.05 and worst_phi < 0.01
    assert abs(session.get("position/h-sl-ft") - altitude_ft) < 30.0
    assert abs(session.get("velocities/vt-fps") - speed_fps) < 2.0


def test_untrimmable_condition_is_reported(session):
    # 60 m/s at 3000 m is far below the stall speed of the study configuration (76 m/s)
    study = aircraft.study_configuration()
    session.set_initial_conditions(altitude_m=3000.0, speed_mps=60.0)
    session.reset(aircraft.configuration_properties(study.weight_lbf, 0.25, study.flaps_deg))
    assert not session.trim(strict=False).converged


def test_study_configuration_margins(session):
    # docs/aircraft.md: 1.35-1.6 V_stall ice-free (reference advice), some degrees of alpha to
    # the iced stall at eta 0.3, and inside the flap placard
    from icerisk import envelope

    study = aircraft.study_configuration()
    result = trim(session, dict(altitude_m=study.altitude_m, speed_mps=study.airspeed_mps),
                  study.weight_lbf, study.flaps_deg)
    v_stall = envelope.stall_speed_mps(study.weight_lbf, study.flaps_deg, result.mach, 0.0,
                                       study.altitude_m)
    assert 1.35 <= study.airspeed_mps / v_stall <= 1.6, study.airspeed_mps / v_stall
    assert session.get("velocities/ve-kts") < aircraft.FLAP_PLACARD_KT[study.flaps_deg] - 20.0
    iced = trim(session, dict(altitude_m=study.altitude_m, speed_mps=study.airspeed_mps),
                study.weight_lbf, study.flaps_deg, eta=0.3)
    assert envelope.stall_alpha_deg(study.flaps_deg, iced.mach, 0.3) - iced.alpha_deg > 5.0
    assert study.airspeed_mps > 1.1 * envelope.stall_speed_mps(
        study.weight_lbf, study.flaps_deg, iced.mach, 0.3, study.altitude_m)
