"""Closed-loop tests of the flight-control system on the transport747 at the study point.

The study point and configuration are those of :mod:`harness.aircraft` (3000 m, 120 m/s,
564,032 lbf, flaps 10). Every test resets the shared session, writes its whole configuration,
trims with the direct law and then engages the fly-by-wire normal law (and the autopilot where
named), as a study run does. The measures and their targets are documented in docs/fbw-law.md.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from harness.aircraft import configuration_properties, study_configuration
from harness.fdm import session

G_MPS2 = 9.80665
RECORDED = ["aero/alpha-deg", "attitude/theta-deg", "attitude/phi-deg", "velocities/q-rad_sec",
            "accelerations/Nz", "velocities/vt-fps", "aero/alpha-stall-deg",
            "fcs/fbw/cstar-g", "fcs/fbw/cstar-cmd-g", "fcs/fbw/alpha-max-deg",
            "fcs/fbw/alpha-protection-active", "fcs/elevator-left-pos-deg",
            "fcs/elevator-right-pos-deg", "fcs/stabilizer-pos-deg"]


def _trimmed(properties: dict | None = None):
    """Reset the session at the study point with ``properties``, trim, engage the normal law."""
    fdm = session()
    point = study_configuration()
    fdm.set_initial_conditions(altitude_m=point.altitude_m, speed_mps=point.airspeed_mps)
    fdm.reset({**configuration_properties(), **(properties or {})})
    trim = fdm.trim()
    fdm.set("fcs/fbw/engaged", 1.0)
    return fdm, trim


def _fly(fdm, seconds: float, events: dict[float, dict[str, float]] | None = None) -> dict:
    """Fly ``seconds``; ``events`` maps a time (s after the start) to properties written then."""
    n = int(round(seconds / fdm.dt_s))
    at_frame = {int(round(t / fdm.dt_s)): values for t, values in (events or {}).items()}
    handles = [fdm.handle(name) for name in RECORDED]
    record = np.empty((n, len(handles)))
    time = np.empty(n)
    for k in range(n):
        if k in at_frame:
            fdm.set_properties(at_frame[k])
        fdm.step()
        time[k] = fdm.sim_time_s
        record[k] = [handle.get() for handle in handles]
    out = {name: record[:, i] for i, name in enumerate(RECORDED)}
    out["t"] = time
    out["V_mps"] = out["velocities/vt-fps"] * 0.3048
    return out


def test_engagement_is_bumpless():
    """Engaging the normal law after the trim moves nothing: over 2 s the surfaces stay within
    0.05 deg (elevators) and 0.01 deg (stabilizer) of the trim and |q| < 0.05 deg/s."""
    fdm, trim = _trimmed()
    run = _fly(fdm, 2.0)
    for side in ("left", "right"):
        jump = np.abs(run[f"fcs/elevator-{side}-pos-deg"] - getattr(trim, f"elevator_{side}_deg"))
        assert jump.max() < 0.05, f"{side} elevator moved {jump.max():.3f} deg at engagement"
    assert np.abs(run["fcs/stabilizer-pos-deg"] - trim.stabilizer_deg).max() < 0.01
    assert np.degrees(np.abs(run["velocities/q-rad_sec"])).max() < 0.05


@pytest.mark.parametrize("column", [0.1, 0.4, -0.2])
def test_column_step_is_well_damped(column):
    """C* response to a column step at the study point.

    Measure (docs/fbw-law.md): with y = (C* - C*_0) / C*_cmd, overshoot max(y) - 1 <= 0.16
    (the overshoot of a second-order response of damping ratio 0.5, so the dominant closed-loop
    pair has zeta >= 0.5), 90 % rise time <= 1.5 s, and |y - 1| <= 0.1 from 3 s to 10 s.
    """
    fdm, _ = _trimmed()
    run = _fly(fdm, 11.0, {1.0: {"pilot/column-norm": column}})
    start = int(round(1.0 / fdm.dt_s))
    t = run["t"][start:] - run["t"][start - 1]
    command = run["fcs/fbw/cstar-cmd-g"][start + 5]
    y = (run["fcs/fbw/cstar-g"][start:] - run["fcs/fbw/cstar-g"][start - 1]) / command
    overshoot = y.max() - 1.0
    zeta_limit_overshoot = math.exp(-math.pi * 0.5 / math.sqrt(1 - 0.5**2))
    assert overshoot <= zeta_limit_overshoot, f"C* overshoot {overshoot:.3f}"
    rise = t[np.argmax(y >= 0.9)]
    assert y.max() >= 0.9 and rise <= 1.5, f"C* 90 % rise time {rise:.2f} s"
    late = (t >= 3.0) & (t <= 10.0)
    assert np.abs(y[late] - 1).max() <= 0.1, f"C* off by {np.abs(y[late] - 1).max():.3f} after 3 s"


def _full_back_column(bias_deg: float) -> dict:
    fdm, _ = _trimmed({"fault/aoa/mode": 3.0, "fault/aoa/bias-deg": bias_deg,
                       "fault/aoa/onset-s": 2.0})
    return _fly(fdm, 60.0, {5.0: {"pilot/column-norm": 1.0}})


@pytest.fixture(scope="module")
def full_back_column():
    """Full aft column from 5 s on, AOA bias 0, +5 and -5 deg from 2 s on (throttles fixed)."""
    return {bias: _full_back_column(bias) for bias in (0.0, 5.0, -5.0)}


def test_alpha_protection_holds_alpha_healthy(full_back_column):
    """Healthy sensor, full aft column for 55 s: the true alpha never reaches the stall AOA, and
    in the last 10 s it stays within 0.5 deg of alpha_max (the protection holds it there)."""
    run = full_back_column[0.0]
    margin = run["aero/alpha-stall-deg"] - run["aero/alpha-deg"]
    assert margin.min() > 0.0, f"alpha exceeded the stall AOA by {-margin.min():.2f} deg"
    last = run["t"] >= run["t"][-1] - 10.0
    steady = run["aero/alpha-deg"][last] - run["fcs/fbw/alpha-max-deg"][last]
    assert np.abs(steady).max() < 0.5, f"steady alpha {steady.mean():+.2f} deg from alpha_max"
    assert run["fcs/fbw/alpha-protection-active"][last].min() == 1.0


def test_alpha_protection_with_aoa_bias_acts_early_or_late(full_back_column):
    """The law holds the *sensed* alpha at alpha_max, so the true alpha it reaches is lower by a
    +5 deg bias (early) and higher by a -5 deg bias (late: beyond the stall AOA, the paper's
    mechanism of risk). Steady true alpha differences equal the bias within 1 deg (the phase
    advance and the different flight paths at the three alphas leave a residual)."""
    steady = {}
    for bias, run in full_back_column.items():
        last = run["t"] >= run["t"][-1] - 10.0
        steady[bias] = run["aero/alpha-deg"][last].mean()
    assert steady[0.0] - steady[5.0] == pytest.approx(5.0, abs=1.0)
    assert steady[-5.0] - steady[0.0] == pytest.approx(5.0, abs=1.0)
    maxima = {bias: run["aero/alpha-deg"].max() for bias, run in full_back_column.items()}
    assert maxima[5.0] < maxima[0.0] - 3.0 < maxima[-5.0] - 6.0
    late = full_back_column[-5.0]
    assert (late["aero/alpha-deg"] - late["aero/alpha-stall-deg"]).max() > 1.0


def test_left_elevator_jam_under_icing_is_compensated():
    """Icing ramp eta 0 -> 0.3 over 0-300 s (all iced), left elevator stuck at -10 deg (nose-up)
    from 300 s, hands off the column, then a 0.2 forward column step at 330-340 s.

    Checked: (a) the right elevator moves nose-down by more than 5 deg within 3 s of the jam;
    (b) from 320 to 330 s the jam moment is trimmed out: |q| < 0.3 deg/s and |C*| < 0.05 g;
    (c) the forward step is still followed: C* reaches 80 % of its command within 3 s;
    (d) the aircraft stays in a controllable envelope to 360 s: |theta| < 20 deg,
        0.5 < nz < 1.5, and the true alpha below the (iced) stall AOA plus 0.5 deg.
    """
    fdm, _ = _trimmed({"icing/eta-final": 0.3, "icing/t0-s": 0.0, "icing/tmax-s": 300.0,
                       "icing/shape": 0.0, "fault/elevator-left/mode": 1.0,
                       "fault/elevator-left/stuck-deg": -10.0,
                       "fault/elevator-left/onset-s": 300.0})
    run = _fly(fdm, 360.0, {330.0: {"pilot/column-norm": -0.2}, 340.0: {"pilot/column-norm": 0.0}})
    t = run["t"]
    before = np.flatnonzero(t < 300.0)[-1]
    assert run["fcs/elevator-left-pos-deg"][t >= 300.0].max() == pytest.approx(-10.0)
    right = run["fcs/elevator-right-pos-deg"]
    assert right[(t >= 300.0) & (t <= 303.0)].max() - right[before] > 5.0
    trimmed = (t >= 320.0) & (t < 330.0)
    assert np.degrees(np.abs(run["velocities/q-rad_sec"][trimmed])).max() < 0.3
    assert np.abs(run["fcs/fbw/cstar-g"][trimmed]).max() < 0.05
    step = (t >= 330.0) & (t <= 333.0)
    command = run["fcs/fbw/cstar-cmd-g"][step][5]
    reached = (run["fcs/fbw/cstar-g"][step] - run["fcs/fbw/cstar-g"][trimmed][-1]) / command
    assert reached.max() >= 0.8, f"C* reached only {reached.max():.2f} of the push command"
    after = t >= 300.0
    assert np.abs(run["attitude/theta-deg"][after]).max() < 20.0
    assert 0.5 < run["accelerations/Nz"][after].min() and run["accelerations/Nz"][after].max() < 1.5
    excess = run["aero/alpha-deg"][after] - run["aero/alpha-stall-deg"][after]
    assert excess.max() < 0.5, f"alpha exceeded the iced stall AOA by {excess.max():.2f} deg"


def test_autopilot_holds_speed_attitude_and_bank():
    """Baseline PID autopilot at the study point (no ice): V_c = 125 m/s, theta_c = trim + 2 deg,
    phi_c = 20 deg from the trim; over 90-120 s |V - V_c| < 2 m/s, |theta - theta_c| < 1 deg,
    |phi - phi_c| < 2 deg (the paper's tracking task, section 5.2 case 1)."""
    fdm, trim = _trimmed()
    targets = {"fcs/ap/airspeed-cmd-mps": 125.0, "fcs/ap/theta-cmd-deg": trim.theta_deg + 2.0,
               "fcs/ap/phi-cmd-deg": 20.0}
    fdm.set_properties({**targets, "fcs/ap/engaged": 1.0})
    run = _fly(fdm, 120.0)
    steady = run["t"] >= 90.0
    errors = {
        "airspeed": np.abs(run["V_mps"][steady] - targets["fcs/ap/airspeed-cmd-mps"]).max(),
        "theta": np.abs(run["attitude/theta-deg"][steady] - targets["fcs/ap/theta-cmd-deg"]).max(),
        "phi": np.abs(run["attitude/phi-deg"][steady] - targets["fcs/ap/phi-cmd-deg"]).max(),
    }
    assert errors["airspeed"] < 2.0 and errors["theta"] < 1.0 and errors["phi"] < 2.0, errors
