"""Closed-loop tests of the flight-control system on the transport747 at the study point.

The study point and configuration are those of :mod:`icerisk.aircraft` (3000 m, 120 m/s,
564,032 lbf, flaps 10). Every test resets the shared session, writes its whole configuration,
trims with the direct law and then engages the fly-by-wire normal law (and the autopilot where
named), as a study run does. The measures and their targets are documented in docs/fbw-law.md.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from icerisk.aircraft import configuration_properties, study_configuration
from icerisk.fdm.session import session

G_MPS2 = 9.80665
RECORDED = ["aero/alpha-deg", "attitude/theta-deg", "attitude/phi-deg", "velocities/q-rad_sec",
            "accelerations/Nz", "velocities/vt-fps", "aero/alpha-stall-deg",
            "fcs/fbw/cstar-g", "fcs/fbw/cstar-cmd-g", "fcs/fbw/alpha-max-deg",
            "fcs/fbw/alpha-protection-active", "fcs/elevator-left-pos-deg",
            "fcs/elevator-right-pos-deg", "fcs/stabilizer-pos-deg"]


def _trimmed(properties: dict | None = None, *, altitude_m: float | None = None,
             speed_mps: float | None = None, flaps_deg: float | None = None):
    """Reset the session with ``properties``, trim, engage the normal law.

    The flight condition defaults to the study point and its configuration.
    """
    fdm = session()
    point = study_configuration()
    fdm.set_initial_conditions(altitude_m=altitude_m or point.altitude_m,
                               speed_mps=speed_mps or point.airspeed_mps)
    flaps = point.flaps_deg if flaps_deg is None else flaps_deg
    fdm.reset({**configuration_properties(flaps_deg=flaps), **(properties or {})})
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


STEP_COLUMNS = (0.1, 0.4, -0.2)
#: overshoot of a second-order step response with damping ratio 0.5
ZETA_05_OVERSHOOT = math.exp(-math.pi * 0.5 / math.sqrt(1 - 0.5**2))


def column_step_response(column: float, **condition) -> dict:
    """Fly a column step at 1 s and return the normalised C* response and its measures.

    ``condition`` (``altitude_m``, ``speed_mps``, ``flaps_deg``) defaults to the study point.

    ``y = (C* - C*_0) / C*_cmd`` over the 10 s after the step; ``overshoot = max(y) - 1``,
    ``rise_s`` the first time y reaches 0.9, ``late_error`` = max |y - 1| from 3 s to 10 s.
    """
    fdm, _ = _trimmed(**condition)
    run = _fly(fdm, 11.0, {1.0: {"pilot/column-norm": column}})
    start = int(round(1.0 / fdm.dt_s))
    t = run["t"][start:] - run["t"][start - 1]
    command = run["fcs/fbw/cstar-cmd-g"][start + 5]
    y = (run["fcs/fbw/cstar-g"][start:] - run["fcs/fbw/cstar-g"][start - 1]) / command
    late = (t >= 3.0) & (t <= 10.0)
    return {"t": t, "y": y, "command_g": command, "overshoot": y.max() - 1.0,
            "rise_s": t[np.argmax(y >= 0.9)] if y.max() >= 0.9 else math.inf,
            "late_error": np.abs(y[late] - 1).max()}


@pytest.mark.parametrize("column", STEP_COLUMNS)
def test_column_step_is_well_damped(column):
    """C* response to a column step at the study point.

    Measure (docs/fbw-law.md): with y = (C* - C*_0) / C*_cmd, overshoot max(y) - 1 <= 0.163
    (the overshoot of a second-order response of damping ratio 0.5, so the dominant closed-loop
    pair has zeta >= 0.5), 90 % rise time <= 1.5 s, and |y - 1| <= 0.1 from 3 s to 10 s.
    """
    step = column_step_response(column)
    assert step["overshoot"] <= ZETA_05_OVERSHOOT, f"C* overshoot {step['overshoot']:.3f}"
    assert step["rise_s"] <= 1.5, f"C* 90 % rise time {step['rise_s']:.2f} s"
    assert step["late_error"] <= 0.1, f"C* off by {step['late_error']:.3f} after 3 s"


#: flight conditions away from the study point (altitude m, true airspeed m/s, flaps deg)
ENVELOPE_POINTS = ((3000.0, 160.0, 0.0), (6000.0, 220.0, 0.0), (9000.0, 240.0, 0.0),
                   (1000.0, 90.0, 20.0))


@pytest.mark.parametrize(("altitude_m", "speed_mps", "flaps_deg"), ENVELOPE_POINTS)
def test_column_step_is_well_damped_across_the_envelope(altitude_m, speed_mps, flaps_deg):
    """The dynamic-pressure gain schedule keeps the study-point measures (overshoot <= 16.3 %,
    rise <= 1.5 s, |y - 1| <= 0.1 after 3 s) from 90 to 240 m/s; without it the overshoot
    reaches 22-27 % above 200 m/s (docs/fbw-law.md)."""
    step = column_step_response(0.1, altitude_m=altitude_m, speed_mps=speed_mps,
                                flaps_deg=flaps_deg)
    assert step["overshoot"] <= ZETA_05_OVERSHOOT, f"C* overshoot {step['overshoot']:.3f}"
    assert step["rise_s"] <= 1.5, f"C* 90 % rise time {step['rise_s']:.2f} s"
    assert step["late_error"] <= 0.1, f"C* off by {step['late_error']:.3f} after 3 s"


def full_back_column_flight(bias_deg: float) -> dict:
    fdm, _ = _trimmed({"fault/aoa/mode": 3.0, "fault/aoa/bias-deg": bias_deg,
                       "fault/aoa/onset-s": 2.0})
    return _fly(fdm, 60.0, {5.0: {"pilot/column-norm": 1.0}})


AOA_BIASES_DEG = (0.0, 5.0, -5.0)


@pytest.fixture(scope="module")
def full_back_column():
    """Full aft column from 5 s on, AOA bias 0, +5 and -5 deg from 2 s on (throttles fixed)."""
    return {bias: full_back_column_flight(bias) for bias in AOA_BIASES_DEG}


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


def test_alpha_protection_neutral_column_holds_alpha_prot():
    """Neutral column, throttles to idle at 1 s: the speed bleeds off, the C* law holds the flight
    path until alpha reaches alpha_prot, and the protection then holds alpha_prot (the seed
    paper's 'neutral holds alpha_prot'): over 250-300 s the true alpha is within 0.1 deg of it
    (healthy sensor, so sensed = true alpha) and it never exceeds it by more than 0.1 deg."""
    fdm, _ = _trimmed()
    run = _fly(fdm, 300.0, {1.0: {f"fcs/throttle-cmd-norm[{i}]": 0.0 for i in range(4)}})
    alpha_prot = fdm.get("fcs/fbw/alpha-prot-deg")
    held = run["t"] >= 250.0
    assert np.abs(run["aero/alpha-deg"][held] - alpha_prot).max() < 0.1
    assert run["aero/alpha-deg"].max() < alpha_prot + 0.1
    # at the equilibrium both errors are ~0 and the selection alternates between them
    assert run["fcs/fbw/alpha-protection-active"][held].mean() > 0.2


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


#: The jam compensation is checked on the C* path alone: the icing protection (which would hold
#: the iced alpha_prot here, test below) is switched off so that it cannot mask a slow trim.
JAM_CASE = {"icing/eta-final": 0.3, "icing/t0-s": 0.0, "icing/tmax-s": 300.0, "icing/shape": 0.0,
            "fault/elevator-left/mode": 1.0, "fault/elevator-left/stuck-deg": -10.0,
            "fault/elevator-left/onset-s": 300.0, "fcs/fbw/param/ice-protection-norm": 0.0}


@pytest.mark.parametrize("knows", [0.0, 0.5, 1.0])
def test_icing_protection_lowers_the_alpha_limits_by_the_known_stall_loss(knows):
    """alpha_prot = alpha_c0 - knows * (alpha_c0 - alpha_c(eta)) - margin, and alpha_max the
    same with its margin: a closed form of the aircraft's own stall AOA (frozen ice, eta 0.25)."""
    fdm, _ = _trimmed({"icing/eta-final": 0.25, "icing/t0-s": 0.0, "icing/tmax-s": 0.0,
                       "fcs/fbw/param/ice-protection-norm": knows})
    fdm.run(5)
    clean, iced = fdm.get("aero/alpha-stall-clean-deg"), fdm.get("aero/alpha-stall-deg")
    assert clean - iced > 3.0  # the ice takes several degrees off the stall AOA at eta 0.25
    reference = clean - knows * (clean - iced)
    # the law reads the stall AOAs of the previous frame, whose Mach differs by ~1e-7: the stall
    # AOA moves by ~1e-8 deg in that frame; 1e-6 deg still fails any wrong knows or margin
    assert fdm.get("fcs/fbw/alpha-prot-deg") == pytest.approx(
        reference - fdm.get("fcs/fbw/param/alpha-prot-margin-deg"), abs=1e-6)
    assert fdm.get("fcs/fbw/alpha-max-deg") == pytest.approx(
        reference - fdm.get("fcs/fbw/param/alpha-max-margin-deg"), abs=1e-6)


def jam_flight() -> dict:
    """The paper's Fig. 6 case without pilot: icing ramp, left elevator jam, then a push."""
    fdm, _ = _trimmed(JAM_CASE)
    return _fly(fdm, 360.0, {330.0: {"pilot/column-norm": -0.2}, 340.0: {"pilot/column-norm": 0.0}})


def test_left_elevator_jam_under_icing_is_compensated():
    """Icing ramp eta 0 -> 0.3 over 0-300 s (all iced), left elevator stuck at -10 deg (nose-up)
    from 300 s, hands off the column, then a 0.2 forward column step at 330-340 s.

    Checked: (a) the right elevator moves nose-down by more than 5 deg within 3 s of the jam;
    (b) from 320 to 330 s the jam moment is trimmed out: |q| < 0.3 deg/s and |C*| < 0.05 g;
    (c) the forward step is still followed: C* reaches 80 % of its command within 3 s;
    (d) the aircraft stays in a controllable envelope to 360 s: |theta| < 20 deg,
        0.5 < nz < 1.5, and the true alpha below the (iced) stall AOA plus 0.5 deg.
    """
    run = jam_flight()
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


AUTOPILOT_STEADY_FROM_S = 90.0


def autopilot_flight() -> tuple[dict, dict]:
    """Autopilot engaged at the trim: V_c = 125 m/s, theta_c = trim + 2 deg, phi_c = 20 deg."""
    fdm, trim = _trimmed()
    targets = {"fcs/ap/airspeed-cmd-mps": 125.0, "fcs/ap/theta-cmd-deg": trim.theta_deg + 2.0,
               "fcs/ap/phi-cmd-deg": 20.0}
    fdm.set_properties({**targets, "fcs/ap/engaged": 1.0})
    return _fly(fdm, 120.0), targets


def autopilot_errors(run: dict, targets: dict) -> dict:
    """Largest tracking errors over the steady part (from AUTOPILOT_STEADY_FROM_S on)."""
    steady = run["t"] >= AUTOPILOT_STEADY_FROM_S
    return {
        "airspeed_mps": np.abs(run["V_mps"][steady] - targets["fcs/ap/airspeed-cmd-mps"]).max(),
        "theta_deg": np.abs(run["attitude/theta-deg"][steady]
                            - targets["fcs/ap/theta-cmd-deg"]).max(),
        "phi_deg": np.abs(run["attitude/phi-deg"][steady] - targets["fcs/ap/phi-cmd-deg"]).max(),
    }


def test_autopilot_holds_speed_attitude_and_bank():
    """Baseline PID autopilot at the study point (no ice): V_c = 125 m/s, theta_c = trim + 2 deg,
    phi_c = 20 deg from the trim; over 90-120 s |V - V_c| < 2 m/s, |theta - theta_c| < 1 deg,
    |phi - phi_c| < 2 deg (the paper's tracking task, section 5.2 case 1)."""
    errors = autopilot_errors(*autopilot_flight())
    assert (errors["airspeed_mps"] < 2.0 and errors["theta_deg"] < 1.0
            and errors["phi_deg"] < 2.0), errors


def _measure_and_plot(figure_path: str) -> None:
    """Print the measured figures of docs/fbw-law.md and draw them into ``figure_path``."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(12, 8.5), constrained_layout=True)
    ax = axes[0, 0]
    for column, style in zip(STEP_COLUMNS, ("-", "--", ":"), strict=True):
        step = column_step_response(column)
        print(f"column step {column:+.1f}: C*_cmd {step['command_g']:+.3f} g, overshoot "
              f"{step['overshoot']:.3f}, 90 % rise {step['rise_s']:.2f} s, max |y-1| after 3 s "
              f"{step['late_error']:.3f}")
        ax.plot(step["t"], step["y"], style, color="black", label=f"column {column:+.1f}")
    ax.axhline(1 + ZETA_05_OVERSHOOT, color="tab:red", lw=0.8, label="overshoot limit (zeta 0.5)")
    ax.fill_between([3, 10], 0.9, 1.1, color="tab:blue", alpha=0.15, label="+-10 % band from 3 s")
    ax.set(xlabel="time after the column step (s)", ylabel="C* / C*_cmd (-)",
           title="C* step response at 3000 m, 120 m/s, flaps 10")
    ax.legend(loc="lower right")

    ax = axes[0, 1]
    for bias, style in zip(AOA_BIASES_DEG, ("-", "--", ":"), strict=True):
        run = full_back_column_flight(bias)
        last = run["t"] >= run["t"][-1] - 10.0
        alpha = run["aero/alpha-deg"]
        print(f"full aft column, AOA bias {bias:+.0f} deg: true alpha max {alpha.max():.2f} deg, "
              f"steady {alpha[last].mean():.2f} deg, alpha_max "
              f"{run['fcs/fbw/alpha-max-deg'][-1]:.2f}, stall "
              f"{run['aero/alpha-stall-deg'][-1]:.2f} deg, V min {run['V_mps'].min():.1f} m/s")
        ax.plot(run["t"], run["aero/alpha-deg"], style, color="black",
                label=f"true alpha, AOA bias {bias:+.0f} deg")
    ax.plot(run["t"], run["fcs/fbw/alpha-max-deg"], color="tab:blue", lw=0.8, label="alpha_max")
    ax.plot(run["t"], run["aero/alpha-stall-deg"], color="tab:red", lw=0.8, label="stall AOA")
    ax.set(xlabel="time (s); full aft column from 5 s", ylabel="alpha (deg)",
           title="Alpha protection on the sensed AOA")
    ax.legend(loc="lower right")

    run = jam_flight()
    t = run["t"]
    after = t >= 300.0
    before = np.flatnonzero(t < 300.0)[-1]
    right = run["fcs/elevator-right-pos-deg"]
    at_330 = np.flatnonzero(t < 330.0)[-1]
    excess = run["aero/alpha-deg"][after] - run["aero/alpha-stall-deg"][after]
    nz = run["accelerations/Nz"][after]
    print(f"jam: right elevator {right[before]:+.2f} -> max "
          f"{right[(t >= 300) & (t <= 303)].max():+.2f} deg within 3 s, "
          f"{right[at_330]:+.2f} deg at 330 s; stabilizer "
          f"{run['fcs/stabilizer-pos-deg'][before]:+.2f} -> "
          f"{run['fcs/stabilizer-pos-deg'][at_330]:+.2f} deg; alpha max after the jam "
          f"{run['aero/alpha-deg'][after].max():.2f} deg, closest to the iced stall AOA "
          f"{-excess.max():.2f} deg below it; nz {nz.min():.2f}..{nz.max():.2f}")
    ax = axes[1, 0]
    window = t >= 290.0
    ax.plot(t[window], run["fcs/elevator-left-pos-deg"][window], color="tab:red",
            label="left elevator (stuck at -10 deg from 300 s)")
    ax.plot(t[window], right[window], color="black", label="right elevator")
    ax.plot(t[window], run["fcs/stabilizer-pos-deg"][window], "--", color="tab:blue",
            label="stabilizer (auto trim)")
    ax.plot(t[window], run["aero/alpha-deg"][window], ":", color="black", label="true alpha")
    ax.plot(t[window], run["aero/alpha-stall-deg"][window], ":", color="tab:red",
            label="iced stall AOA")
    ax.set(xlabel="time (s); eta 0 -> 0.3 over 0-300 s, 0.2 push at 330-340 s",
           ylabel="surface position, alpha (deg; elevator + nose-down)",
           title="Left elevator jam under icing, hands off")
    ax.legend(loc="lower left", fontsize=8)

    run, targets = autopilot_flight()
    errors = autopilot_errors(run, targets)
    print("autopilot: largest errors over 90-120 s: " + ", ".join(
        f"{name} {value:.3f}" for name, value in errors.items()))
    ax = axes[1, 1]
    ax.plot(run["t"], run["V_mps"] - targets["fcs/ap/airspeed-cmd-mps"], color="black",
            label="V - V_c (m/s)")
    ax.plot(run["t"], run["attitude/theta-deg"] - targets["fcs/ap/theta-cmd-deg"], "--",
            color="tab:blue", label="theta - theta_c (deg)")
    ax.plot(run["t"], run["attitude/phi-deg"] - targets["fcs/ap/phi-cmd-deg"], ":",
            color="tab:red", label="phi - phi_c (deg)")
    ax.axvspan(AUTOPILOT_STEADY_FROM_S, run["t"][-1], color="0.9", label="steady window")
    ax.set(xlabel="time (s)", ylabel="tracking error (m/s, deg)", ylim=(-22, 8),
           title="Autopilot: V_c 125 m/s, theta_c trim + 2 deg, phi_c 20 deg")
    ax.legend(loc="lower right")
    fig.savefig(figure_path, dpi=110)
    print(f"figure written to {figure_path}")


if __name__ == "__main__":
    import sys

    _measure_and_plot(sys.argv[1] if len(sys.argv) > 1 else "fbw-law-responses.png")
