"""transport747 actuators: command selection, first-order lag, rate limits, fault channels."""

import math

import pytest

from icerisk import aircraft
from icerisk.fdm import session as fdm

SURFACES = aircraft.FAULT_SURFACES
#: Lag coefficient of every actuator in systems/actuators.xml (1/tau, tau = 0.07 s).
LAG_PER_S = 14.29


@pytest.fixture(scope="module")
def session():
    return fdm.session()


def lag_coefficients(dt_s):
    """Tustin coefficients (ca, cb) of JSBSim's actuator lag a/(s + a) at a frame time dt_s."""
    return (LAG_PER_S * dt_s / (2 + LAG_PER_S * dt_s),
            (2 - LAG_PER_S * dt_s) / (2 + LAG_PER_S * dt_s))


@pytest.fixture(scope="module")
def actuators_at_frame_time(session):
    """Whether the actuators were built with the session's frame time.

    JSBSim components (actuator lag and rate limit among them) take the frame time when the
    model is loaded; a frame time set after ``load_model`` leaves them at JSBSim's default
    1/120 s while the model steps at ``dt_s``.
    """
    trim_study(session)
    session.set("pilot/column-norm", 0.04)
    session.step()
    first = session.get("fcs/elevator-left-act-deg")
    return first == pytest.approx(lag_coefficients(session.dt_s)[0] * -1.0, abs=1e-12)


def needs_frame_time(ok):
    if not ok:
        pytest.xfail("actuators built with JSBSim's default 1/120 s frame, not dt_s: see "
                     "test_actuators_run_at_the_frame_time")


def trim_study(session, extra=None):
    study = aircraft.study_configuration()
    session.set_initial_conditions(altitude_m=study.altitude_m, speed_mps=study.airspeed_mps)
    session.reset(aircraft.configuration_properties(study.weight_lbf, study.cg_mac,
                                                    study.flaps_deg, study.gear_down))
    result = session.trim()
    if extra:
        session.set_properties(extra)
    return result


def pilot_inputs(t_s):
    """Small inceptor motions so every actuator moves (norm units)."""
    return {"pilot/column-norm": 0.04 * math.sin(3.0 * t_s),
            "pilot/wheel-norm": 0.05 * math.sin(2.0 * t_s + 0.3),
            "pilot/pedal-norm": 0.03 * math.sin(2.5 * t_s + 0.7)}


@pytest.mark.parametrize("surface", SURFACES)
@pytest.mark.parametrize("mode, value", [(1, 3.5), (1, -7.0), (2, 0.4), (2, 0.0)])
def test_fault_channel_every_frame(session, surface, mode, value):
    onset = 0.5
    leaf = "stuck-deg" if mode == 1 else "effectiveness"
    trim_study(session, {f"fault/{surface}/mode": mode, f"fault/{surface}/{leaf}": value,
                         f"fault/{surface}/onset-s": onset})
    frames_after = frames_before = 0
    for _ in range(75):
        session.set_properties(pilot_inputs(session.sim_time_s))
        session.step()
        act, pos = (session.get(f"fcs/{surface}-{k}-deg") for k in ("act", "pos"))
        if session.sim_time_s >= onset:
            expected = value if mode == 1 else value * act
            frames_after += 1
        else:
            expected = act
            frames_before += 1
        assert pos == expected, f"t = {session.sim_time_s:.2f} s: pos {pos}, expected {expected}"
        assert session.get(f"fcs/{surface}-pos-rad") == pytest.approx(math.radians(pos),
                                                                       abs=1e-15)
    assert frames_before >= 20 and frames_after >= 40
    # the healthy side keeps following its command (a jam is one-sided)
    assert abs(session.get("fcs/elevator-right-act-deg")) > 0 or surface == "elevator-right"


def test_actuators_run_at_the_frame_time(session, actuators_at_frame_time):
    assert actuators_at_frame_time, (
        "the actuator lag and rate limits run with JSBSim's default 1/120 s frame instead of "
        f"dt_s = {session.dt_s} s: icerisk.fdm.session.FDMSession must call set_dt before "
        "load_model")


def test_first_order_lag_matches_its_discretisation(session, actuators_at_frame_time):
    # JSBSim's actuator lag a/(s + a) is discretised with the bilinear (Tustin) rule:
    #   y_k = ca (u_k + u_{k-1}) + cb y_{k-1},  ca = a dt / (2 + a dt), cb = (2 - a dt)/(2 + a dt)
    needs_frame_time(actuators_at_frame_time)
    trim_study(session)
    dt = session.dt_s
    ca, cb = lag_coefficients(dt)
    session.set("pilot/column-norm", 0.04)  # -1 deg elevator, below the rate limit
    previous_in, previous_out = 0.0, 0.0
    for k in range(1, 40):
        session.step()
        u = session.get("fcs/elevator-left-cmd-deg")
        expected = ca * (u + previous_in) + cb * previous_out
        actual = session.get("fcs/elevator-left-act-deg")
        assert actual == pytest.approx(expected, abs=1e-12), k
        # and close to the continuous step response 1 - exp(-a t), which the trapezoidal rule
        # delays by half a frame: at a dt = 0.29 it is within 2 % of the step
        continuous = u * (1 - math.exp(-LAG_PER_S * (k - 0.5) * dt))
        assert actual == pytest.approx(continuous, abs=0.02)
        previous_in, previous_out = u, actual
    assert u == pytest.approx(-1.0, abs=1e-12)


def test_direct_law_gains_and_limits(session, actuators_at_frame_time):
    needs_frame_time(actuators_at_frame_time)
    trim_study(session)
    for column, expected in ((1.0, -25.0), (-1.0, 15.0), (0.5, -12.5), (-0.5, 7.5), (2.0, -25.0)):
        session.set("pilot/column-norm", column)
        session.run(100)
        for side in ("left", "right"):
            assert session.get(f"fcs/elevator-{side}-cmd-deg") == pytest.approx(expected)
            act = session.get(f"fcs/elevator-{side}-act-deg")
            assert act == pytest.approx(expected, abs=1e-6)
    session.set_properties({"pilot/column-norm": 0.0, "pilot/wheel-norm": 1.0,
                            "pilot/pedal-norm": 1.0})
    session.run(100)
    assert session.get("fcs/aileron-left-act-deg") == pytest.approx(20.0, abs=1e-6)
    assert session.get("fcs/aileron-right-act-deg") == pytest.approx(20.0, abs=1e-6)
    # right pedal = nose right = rudder trailing edge right = negative
    assert session.get("fcs/rudder-pos-deg") == pytest.approx(-25.0, abs=1e-6)


@pytest.mark.parametrize("surface, inceptor, full, rate", [
    ("elevator-left", "pilot/column-norm", 1.0, 37.0),
    ("aileron-right", "pilot/wheel-norm", 1.0, 40.0),
    ("rudder", "pilot/pedal-norm", 1.0, 50.0)])
def test_rate_limits(session, actuators_at_frame_time, surface, inceptor, full, rate):
    needs_frame_time(actuators_at_frame_time)
    trim_study(session)
    session.set(inceptor, full)
    previous, fastest = session.get(f"fcs/{surface}-act-deg"), 0.0
    for _ in range(60):
        session.step()
        now = session.get(f"fcs/{surface}-act-deg")
        fastest = max(fastest, abs(now - previous) / session.dt_s)
        previous = now
    assert fastest == pytest.approx(rate, rel=1e-9)  # reached and never exceeded


def test_stabilizer_rate_follows_airspeed(session, actuators_at_frame_time):
    # 0.5 deg/s below 180 kt CAS, 0.2 deg/s above 250 kt, linear between (actuators.xml)
    needs_frame_time(actuators_at_frame_time)
    trim_study(session)
    start = session.get("fcs/pitch-trim-cmd-norm")
    session.set("fcs/pitch-trim-cmd-norm", min(start + 0.3, 1.0))
    previous = session.get("fcs/stabilizer-pos-deg")
    rates = []
    for _ in range(100):
        session.step()
        now = session.get("fcs/stabilizer-pos-deg")
        rates.append((abs(now - previous) / session.dt_s, session.get("velocities/vc-kts")))
        previous = now
    slewing = rates[5:50]
    for rate, vc in slewing:
        expected = 0.5 - 0.3 * (min(max(vc, 180.0), 250.0) - 180.0) / 70.0
        assert rate == pytest.approx(expected, rel=0.01), (rate, vc)


def test_fbw_and_autopilot_selection(session):
    trim_study(session, {"fcs/fbw/engaged": 1, "fcs/ap/engaged": 1, "pilot/column-norm": 0.3,
                         "pilot/wheel-norm": 0.4, "pilot/pedal-norm": 0.2})
    for _ in range(50):
        session.step()
        for side in ("left", "right"):
            command = min(max(session.get(f"fcs/fbw/elevator-{side}-cmd-deg"), -25.0), 15.0)
            assert session.get(f"fcs/elevator-{side}-cmd-deg") == command
        assert session.get("fcs/stabilizer-cmd-deg") == min(max(
            session.get("fcs/fbw/stabilizer-cmd-deg"), -12.0), 3.0)
        wheel = min(max(session.get("fcs/ap/aileron-cmd-norm"), -1.0), 1.0)
        assert session.get("fcs/aileron-left-cmd-deg") == pytest.approx(20.0 * wheel, abs=1e-12)
        pedal = min(max(session.get("fcs/ap/rudder-cmd-norm"), -1.0), 1.0)
        assert session.get("fcs/rudder-cmd-deg") == pytest.approx(-25.0 * pedal, abs=1e-12)
        throttle = min(max(session.get("fcs/ap/throttle-cmd-norm"), 0.0), 1.0)
        for i in range(4):
            assert session.get(f"fcs/throttle-pos-norm[{i}]") == throttle


def test_flaps_and_gear_follow_at_once(session):
    study = aircraft.study_configuration()
    session.set_initial_conditions(altitude_m=study.altitude_m, speed_mps=study.airspeed_mps)
    for flaps in aircraft.FLAP_SETTINGS_DEG:
        session.reset(aircraft.configuration_properties(564_032, 0.25, flaps, True))
        assert session.get("fcs/flap-pos-deg") == flaps
        assert session.get("gear/gear-pos-norm") == 1.0
