"""JSBSim session mechanics (icerisk.fdm.session), the trim API and the ``icerisk trim`` command."""

from __future__ import annotations

import json
import math
import multiprocessing
import subprocess
import sys
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

import icerisk
from icerisk import aircraft
from icerisk.cli import main as cli
from icerisk.fdm.session import (
    ADAMS_BASHFORTH_3,
    INTEGRATOR_PROPERTIES,
    TRIM_RESIDUAL_LIMITS,
    FDMError,
    TrimError,
    session,
)

#: Flight used by the reset test: study point, a column pulse, 8 s at 50 Hz.
FLIGHT_FRAMES = 400
RECORDED = ("aero/alpha-deg", "attitude/theta-deg", "velocities/q-rad_sec",
            "velocities/vt-fps", "position/h-sl-ft", "fcs/elevator-left-pos-deg",
            "fcs/stabilizer-pos-deg", "propulsion/engine[0]/thrust-lbs")


def _fly_pulse(fdm, column: float) -> np.ndarray:
    """Trim at the study point, then fly a 1 s column pulse; return the recorded series."""
    fdm.set_initial_conditions(aircraft.STUDY_ALTITUDE_M, aircraft.STUDY_AIRSPEED_MPS)
    properties = aircraft.configuration_properties()
    properties.update({"icing/eta-final": 0.1, "icing/t0-s": 0.0, "icing/tmax-s": 4.0})
    fdm.reset(properties)
    fdm.trim()
    column_handle = fdm.handle("pilot/column-norm")
    handles = [fdm.handle(name) for name in RECORDED]
    out = np.empty((FLIGHT_FRAMES, len(RECORDED)))
    for k in range(FLIGHT_FRAMES):
        column_handle.set(column if 50 <= k < 100 else 0.0)
        fdm.step()
        out[k] = [h.get() for h in handles]
    return out


def _fresh_flight(column: float) -> np.ndarray:
    return _fly_pulse(session(), column)


def _load_error(root: str, aircraft_name: str) -> str:
    from icerisk.fdm.session import FDMSession, ModelLoadError

    try:
        FDMSession(root=root, aircraft=aircraft_name)
    except ModelLoadError as error:
        return str(error)
    return "loaded"


BROKEN_AIRCRAFT = """<?xml version="1.0"?>
<fdm_config name="broken" version="2.0" release="ALPHA">
  <metrics> <wingarea unit="FT2"> 100 </wingarea> </metrics>
  <aerodynamics> <axis name="LIFT"> <function name="aero/coefficient/CL">
    <product> <property>no/such-property</property> </product>
  </function> </axis> </aerodynamics>
</fdm_config>
"""


def test_integrators_and_frame_time_hold_across_resets():
    fdm = session()
    icerisk.trim()  # a reset restores JSBSim's default integrators unless they are re-written
    fdm.run(3)
    assert [fdm.get(name) for name in INTEGRATOR_PROPERTIES] == [ADAMS_BASHFORTH_3] * 4
    assert fdm.dt_s == 0.02 and fdm.exec.get_delta_t() == 0.02
    assert fdm.sim_time_s == pytest.approx(0.06, abs=1e-12)


def test_handles_are_cached_and_read_back_what_is_written():
    fdm = session()
    handle = fdm.handle("pilot/column-norm")
    assert fdm.handle("pilot/column-norm") is handle
    handle.set(0.375)
    assert fdm.get("pilot/column-norm") == 0.375  # exact: a double stored and read back
    handle.set(0.0)


def test_unknown_property_raises_naming_it_and_is_not_created():
    fdm = session()
    name = "fcs/elevator-lefft-pos-deg"
    with pytest.raises(KeyError, match="elevator-lefft-pos-deg"):
        fdm.handle(name)
    with pytest.raises(KeyError, match="elevator-lefft-pos-deg"):
        fdm.set(name, 1.0)
    assert not fdm.has_property(name)
    fdm.set("pilot/column-norm", 0.125)
    with pytest.raises(KeyError, match="no-such/property"):
        fdm.set_properties({"pilot/column-norm": 0.5, "no-such/property": 1.0})
    assert fdm.get("pilot/column-norm") == 0.125  # nothing written when one name is wrong


def test_properties_read_by_the_session_exist():
    fdm = session()
    names = [*TRIM_RESIDUAL_LIMITS, "aero/qbar-area", "aero/qbar-psf", "forces/fwx-aero-lbs",
             "forces/fwz-aero-lbs", "fcs/elevator-left-pos-deg", "fcs/elevator-right-pos-deg",
             "fcs/stabilizer-pos-deg", "flight-path/gamma-deg", "velocities/mach",
             "propulsion/set-running", *(f"fcs/throttle-cmd-norm[{i}]" for i in range(4))]
    assert [name for name in names if not fdm.has_property(name)] == []
    assert fdm.engine_count == 4


def test_missing_or_unloadable_aircraft_raises_a_load_error(tmp_path):
    folder = tmp_path / "aircraft" / "broken"
    folder.mkdir(parents=True)
    (folder / "broken.xml").write_text(BROKEN_AIRCRAFT)
    with ProcessPoolExecutor(max_workers=1,
                             mp_context=multiprocessing.get_context("spawn")) as pool:
        missing = pool.submit(_load_error, str(tmp_path), "absent").result()
        broken = pool.submit(_load_error, str(tmp_path), "broken").result()
    assert "absent.xml does not exist" in missing
    assert "could not load" in broken and "broken.xml" in broken


def test_second_session_in_one_process_is_refused():
    from icerisk.fdm.session import FDMSession

    session()
    with pytest.raises(FDMError, match="already exists"):
        FDMSession()


@pytest.mark.parametrize("kwargs, message", [
    ({"altitude_m": 3000.0}, "exactly one of speed_mps and mach"),
    ({"altitude_m": 3000.0, "altitude_ft": 9000.0, "speed_mps": 120.0}, "exactly one of altitude"),
    ({"altitude_m": 20_000.0, "speed_mps": 120.0}, r"altitude_m = 20000.0 .*\[-300.0, 15000.0\]"),
    ({"altitude_m": 3000.0, "mach": 1.5}, r"mach = 1.5 .*\[0.03, 0.95\]"),
    ({"altitude_m": 3000.0, "speed_mps": math.nan}, r"speed_mps = nan"),
])
def test_initial_condition_errors_name_the_field_and_range(kwargs, message):
    with pytest.raises(ValueError, match=message):
        session().set_initial_conditions(**kwargs)


def _dirty_then_fly(column: float) -> np.ndarray:
    """Use a session for other runs through its API, then fly the reference pulse."""
    fdm = session()
    # dirty the session: another configuration, a strong opposite input, a failed trim
    fdm.set_initial_conditions(6000.0, mach=0.6)
    fdm.reset({**aircraft.configuration_properties(weight_lbf=700_000.0, flaps_deg=0.0),
               "icing/eta-final": 0.2, "icing/tmax-s": 0.0})
    fdm.trim(strict=False)  # converged or not, it leaves its state behind
    fdm.set("pilot/column-norm", -0.5)
    fdm.set("propulsion/fuel_freeze", 1.0)  # a JSBSim input that a reset does not restore
    fdm.run(300)
    fdm.set_initial_conditions(3000.0, 40.0)
    fdm.reset()
    fdm.trim(strict=False)
    return _fly_pulse(fdm, column)


@pytest.mark.slow
def test_reset_reuse_flies_exactly_like_a_fresh_session():
    """Each flight in its own new process, so the rest of the test session cannot leak in."""
    spawn = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=1, mp_context=spawn) as pool:
        fresh = pool.submit(_fresh_flight, 0.2).result()
    with ProcessPoolExecutor(max_workers=1, mp_context=spawn) as pool:
        reused = pool.submit(_dirty_then_fly, 0.2).result()
    assert np.ptp(reused[:, 0]) > 0.5  # the pulse really moved alpha (deg)
    # Same binary, same inputs: any difference at all is state leaking through the reset.
    np.testing.assert_array_equal(reused, fresh)


def test_trim_at_the_study_point_is_a_consistent_steady_state():
    result = icerisk.trim()
    assert result["converged"]
    for name, limit in TRIM_RESIDUAL_LIMITS.items():
        assert abs(result["residuals"][name]) <= limit
    # ISA at 3000 m, 120 m/s (transport-747.md, study point): q = 6547 Pa, Mach 0.365; the
    # reference rounds to 4 and 3 significant figures, hence 1e-3 relative.
    assert result["qbar_pa"] == pytest.approx(6547.0, rel=1e-3)
    assert result["mach"] == pytest.approx(0.365, rel=2e-3)
    assert result["gamma_deg"] == pytest.approx(0.0, abs=1e-6)
    assert result["theta_deg"] == pytest.approx(result["alpha_deg"], abs=1e-6)  # level, wings level
    assert 0.0 < result["throttle"] < 1.0
    assert result["elevator_deg"] == pytest.approx(0.0, abs=1e-9)  # trim is on the stabilizer
    lo, hi = aircraft.SURFACE_TRAVEL_DEG["stabilizer"]
    assert lo < result["stabilizer_deg"] < hi
    assert result["weight_lbf"] == pytest.approx(aircraft.STUDY_WEIGHT_LBF, rel=1e-6)
    fdm = session()  # the reset set every engine running, and they carry the drag
    assert [fdm.get(f"propulsion/engine[{i}]/set-running") for i in range(4)] == [1.0] * 4
    thrust_lbf = sum(fdm.get(f"propulsion/engine[{i}]/thrust-lbs") for i in range(4))
    drag_lbf = result["CD"] * result["qbar_pa"] / 47.88025898 * 5500.0  # CD q S, S = 5500 ft^2
    # level flight: thrust balances drag up to the thrust-line angle (alpha + 2.5 deg: cos 0.99)
    assert thrust_lbf == pytest.approx(drag_lbf, rel=0.02)
    assert result["flaps_deg"] == aircraft.STUDY_FLAPS_DEG


def test_trim_below_the_stall_speed_raises_the_project_error():
    with pytest.raises(TrimError, match="cannot trim transport747 .* 50.0 m/s"):
        icerisk.trim(speed_mps=50.0)
    result = icerisk.trim(speed_mps=50.0, strict=False)
    assert not result["converged"] and result["reason"]


def test_trim_rejects_bad_options_before_flying():
    with pytest.raises(ValueError, match=r"eta = 0.9 is outside the allowed range \[0.0, 0.4\]"):
        icerisk.trim(eta=0.9)
    with pytest.raises(ValueError, match="flaps_deg = 7.0 is not one of"):
        icerisk.trim(flaps_deg=7.0)


@pytest.mark.slow  # the first cli.main of a process imports every sub-command (3-8 s)
def test_cli_trim_json_equals_the_python_api(capsys):
    argv = ["trim", "--altitude-m", "3000", "--speed-mps", "120", "--flaps-deg", "10",
            "--weight-lbf", "564032", "--eta", "0.1", "--json"]
    assert cli.main(argv) == 0
    printed = json.loads(capsys.readouterr().out)
    expected = icerisk.trim(3000.0, 120.0, flaps_deg=10.0, weight_lbf=564_032.0, eta=0.1)
    assert printed == json.loads(json.dumps(expected))
    for key in ("converged", "alpha_deg", "theta_deg", "elevator_deg", "stabilizer_deg",
                "throttle"):
        assert key in printed


def test_cli_accepts_feet_and_mach_and_refuses_both_forms(capsys):
    assert cli.main(["trim", "--altitude-ft", "20000", "--mach", "0.5", "--flaps-deg", "0",
                     "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed["altitude_m"] == pytest.approx(6096.0, rel=1e-9)
    assert printed["mach"] == pytest.approx(0.5, rel=1e-9)
    assert cli.main(["trim", "--altitude-ft", "20000", "--mach", "0.5", "--flaps-deg", "0"]) == 0
    table = capsys.readouterr().out
    assert f"alpha (deg)             {printed['alpha_deg']:.3f}" in table
    with pytest.raises(SystemExit) as stop:
        cli.main(["trim", "--altitude-m", "3000", "--altitude-ft", "9000"])
    assert stop.value.code == 2
    assert "not allowed with argument" in capsys.readouterr().err


@pytest.mark.slow  # a fresh interpreter imports every sub-command (about 5 s)
def test_cli_untrimmable_condition_exits_nonzero_without_traceback():
    completed = subprocess.run(
        [sys.executable, "-m", "icerisk", "trim", "--speed-mps", "50", "--json"],
        capture_output=True, text=True, timeout=120)
    assert completed.returncode == 1
    assert "cannot trim" in completed.stderr
    assert "Traceback" not in completed.stderr and completed.stdout == ""


def test_full_trim_agrees_with_the_longitudinal_trim_of_a_symmetric_aircraft():
    longitudinal = icerisk.trim()
    fdm = session()
    fdm.set_initial_conditions(aircraft.STUDY_ALTITUDE_M, aircraft.STUDY_AIRSPEED_MPS)
    fdm.reset(aircraft.configuration_properties())
    full = fdm.trim("full")
    # The lateral axes of a symmetric aircraft trim at zero; the longitudinal solution is the
    # same up to JSBSim's trim tolerance (1e-3 ft/s^2 on wdot: about 1e-4 deg of alpha here).
    assert full.alpha_deg == pytest.approx(longitudinal["alpha_deg"], abs=1e-3)
    assert full.throttle == pytest.approx(longitudinal["throttle"], abs=1e-4)
    assert abs(fdm.get("attitude/phi-deg")) < 1e-6 and abs(fdm.get("aero/beta-deg")) < 1e-6
    with pytest.raises(ValueError, match="mode = 'sideways' is not one of"):
        fdm.trim("sideways")


def test_linearisation_leaves_the_frame_time_and_the_next_flight_alone():
    """JSBSim's FGLinearization sets dt to 0; the session must put the frame back."""
    icerisk.modes()
    fdm = session()
    assert fdm.exec.get_delta_t() == fdm.dt_s
    fdm.set_initial_conditions(3000.0, 120.0)
    fdm.reset()
    fdm.trim()
    fdm.run(50)
    assert fdm.sim_time_s == pytest.approx(50 * fdm.dt_s, rel=1e-12)
