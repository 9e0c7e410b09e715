"""Yaw damper of the normal law (systems/yaw-damper.xml): Dutch-roll criteria clean and iced,
fault channel, autopilot hand-over, and the jammed iced paper case laterally bounded."""

import csv
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from icerisk import aircraft, modes
from icerisk.fdm import dutch_roll
from icerisk.fdm import session as fdm

ETAS = (0.0, 0.1, 0.2, 0.3)


@pytest.mark.parametrize("zeta, wn", [(0.05, 0.8), (0.3, 1.1), (-0.05, 0.5)])
def test_fit_recovers_a_known_damped_oscillation(zeta, wn):
    # closed form: a sampled damped cosine with a drift and a little deterministic ripple
    t = np.arange(0.0, 30.0, 0.02)
    sigma, omega = zeta * wn, wn * np.sqrt(1.0 - zeta**2)
    signal = (1.5 * np.exp(-sigma * t) * np.cos(omega * t + 0.4) + 0.3 - 0.01 * t
              + 0.002 * np.sin(7.0 * t))
    fit = dutch_roll.fit_damped_oscillation(t, signal)
    # the ripple is 0.1 % of the amplitude: the fit is exact to about that order
    assert fit["wn_rad_s"] == pytest.approx(wn, rel=2e-3)
    assert fit["zeta"] == pytest.approx(zeta, abs=2e-3)


def test_fit_rejects_a_record_without_oscillation():
    t = np.arange(0.0, 30.0, 0.02)
    with pytest.raises(ValueError, match="oscillation"):
        dutch_roll.fit_damped_oscillation(t, np.exp(-0.3 * t))


@pytest.mark.parametrize("eta", ETAS)
def test_failed_damper_doublet_reproduces_the_linearised_dutch_roll(eta):
    # second implementation: JSBSim's linearisation of the bare airframe (no FCS states) against
    # the doublet fit with the damper failed; the nonlinear response and the fit's drift term
    # leave about 1 % in wn and 0.01 in zeta
    linear = modes(eta=eta)["dutch_roll"]
    measured = dutch_roll.closed_loop_dutch_roll(eta=eta, yaw_damper=False)
    assert measured["max_rudder_yd_deg"] == 0.0
    assert measured["wn_rad_s"] == pytest.approx(linear["wn_rad_s"], rel=0.02)
    assert measured["zeta"] == pytest.approx(linear["zeta"], abs=0.01)


@pytest.mark.parametrize("eta", ETAS)
def test_closed_loop_dutch_roll_meets_mil_f_8785c_level1(eta):
    # MIL-F-8785C level 1, class III, categories B/C: zeta >= 0.08, zeta wn >= 0.15 rad/s,
    # wn >= 0.4 rad/s, at the study point clean and with the all-iced K set
    result = dutch_roll.closed_loop_dutch_roll(eta=eta)
    assert result["zeta"] >= 0.08
    assert result["sigma_1_s"] >= 0.15
    assert result["wn_rad_s"] >= 0.4
    assert result["meets_level1"]
    # the damper works within its authority on a small doublet
    assert 0.0 < result["max_rudder_yd_deg"] < 6.0


def _flown(properties: dict, seconds: float) -> list[float]:
    """Trim at the study point, engage the normal law with ``properties``, hold a right pedal
    for 1 s and return the yaw-damper rudder demand of every frame."""
    study = aircraft.study_configuration()
    session = fdm.session()
    session.set_initial_conditions(altitude_m=study.altitude_m, speed_mps=study.airspeed_mps)
    session.reset(aircraft.configuration_properties())
    session.trim()
    session.set_properties({"fcs/fbw/engaged": 1.0, **properties})
    demand = []
    start = session.sim_time_s
    while session.sim_time_s - start < seconds:
        session.set("pilot/pedal-norm", 0.1 if session.sim_time_s - start < 1.0 else 0.0)
        session.step()
        demand.append(session.get("fcs/yd/rudder-cmd-deg"))
    return demand


def test_fault_channel_fails_the_damper_at_its_onset():
    onset_s = 3.0
    dt = fdm.session().get("simulation/dt")
    demand = np.asarray(_flown({"fault/yaw-damper/mode": 1.0,
                                "fault/yaw-damper/onset-s": onset_s}, 6.0))
    start = fdm.session().sim_time_s - demand.size * dt  # time of the first recorded frame
    times = start + dt * np.arange(1, demand.size + 1)
    assert np.max(np.abs(demand[times < onset_s - dt])) > 0.1  # active before the onset
    assert np.all(demand[times >= onset_s + dt] == 0.0)  # exactly off after it


def test_damper_is_off_while_the_autopilot_flies():
    # the autopilot has its own yaw damper on fcs/ap/rudder-cmd-norm: the two never act at once
    demand = _flown({"fcs/ap/engaged": 1.0}, 3.0)
    assert all(value == 0.0 for value in demand)
    assert max(abs(v) for v in _flown({}, 3.0)) > 0.1


def _max_bank_after(out: Path, t_s: float) -> float:
    with (out / "timeseries.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    return max(abs(float(r["phi_deg"])) for r in rows if float(r["time_s"]) >= t_s)


@pytest.mark.parametrize("jam_deg", [-10.0, 10.0])
def test_iced_jammed_paper_case_does_not_diverge_laterally(tmp_path, jam_deg):
    # The case: eta 0.3, left elevator stuck at +-10 deg and AOA bias -5 deg from 300 s.
    # Without the damper the Dutch roll diverges to 47-50 deg of bank; with it the bank stays
    # within a few degrees (the jam's rolling moment is held by a steady sideslip).
    base = [sys.executable, "-m", "icerisk", "fly", "paper-case",
            "--set", "icing.eta_final=0.3", "--set", f"faults.elevator_left.value_deg={jam_deg}",
            "--set", "faults.aoa.value_deg=-5"]
    subprocess.run([*base, "--out", str(tmp_path / "on")], check=True, capture_output=True)
    assert _max_bank_after(tmp_path / "on", 300.0) < 15.0
