"""Cross-model tests: the native model's mass, flight condition, aerodynamic and thrust loads
against JSBSim on a grid of states, for a stub airframe and for the project aircraft.

JSBSim runs in a child process (one FGFDMExec per process) through
``icerisk.fdm.session.FDMSession``: each state is written as initial conditions and ``run_ic``
evaluates every model once at it.
The stub airframe ``tests/jsbsim/aircraft/native_stub`` exercises every path (offset CG and
reference point, product of inertia, point mass, fuel, tilted and toed engines, six axes);
the transport747 grid adds icing, surface deflections, flaps, gear and stability-axis moments,
and is checked on both evaluators of the native model: the numpy one and the compiled kernels
(``--backend native``).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from icerisk import paths, xmlfunc
from icerisk.native import dynamics, eom
from icerisk.native.airframe import load_airframe

STUB_ROOT = Path(__file__).parent / "jsbsim"
STUB = "native_stub"
STUB_FILE = STUB_ROOT / "aircraft" / STUB / f"{STUB}.xml"

PROBE = """
import json, sys
from pathlib import Path
from icerisk.fdm.session import FDMSession
root, model, names = sys.argv[1], sys.argv[2], json.loads(sys.argv[3])
states = json.loads(sys.stdin.read())
session = FDMSession(root=Path(root), aircraft=model)
session.set_initial_conditions(altitude_ft=10000.0, speed_mps=150.0)
session.reset({})
missing = [name for name in names if not session.has_property(name)]
if missing:
    print(json.dumps({"missing": missing, "rows": []}))
    sys.exit(0)
rows = []
for state in states:
    session.set_properties(state)
    session.exec.run_ic()
    rows.append([session.get(name) for name in names])
print(json.dumps({"missing": missing, "rows": rows}))
"""

AERO_LOADS = [f"forces/fb{axis}-aero-lbs" for axis in "xyz"] + [
    f"moments/{axis}-aero-lbsft" for axis in "lmn"
]
PROP_LOADS = [f"forces/fb{axis}-prop-lbs" for axis in "xyz"] + [
    f"moments/{axis}-prop-lbsft" for axis in "lmn"
]
CONDITION = [
    "aero/alpha-rad", "aero/beta-rad", "velocities/vt-fps", "velocities/mach", "aero/qbar-psf",
    "aero/bi2vel", "aero/ci2vel", "atmosphere/density-altitude", "aero/alphadot-rad_sec",
    "velocities/p-aero-rad_sec", "velocities/q-aero-rad_sec", "velocities/r-aero-rad_sec",
    "metrics/Sw-sqft", "metrics/bw-ft", "metrics/cbarw-ft",
]  # fmt: skip
MASS = ["inertia/weight-lbs", "inertia/cg-x-in", "inertia/cg-y-in", "inertia/cg-z-in"] + [
    f"inertia/i{axes}-slugs_ft2" for axes in ("xx", "yy", "zz", "xz")
]


def run_jsbsim(
    states: list[dict[str, float]], names: list[str], root: Path = STUB_ROOT, model: str = STUB
) -> np.ndarray:
    env = {**os.environ, "JSBSIM_DEBUG": "0"}
    completed = subprocess.run(
        [sys.executable, "-c", PROBE, str(root), model, json.dumps(names)],
        input=json.dumps(states), capture_output=True, text=True, env=env, check=True,
        timeout=300,
    )  # fmt: skip
    result = json.loads(completed.stdout.strip().splitlines()[-1])
    assert result["missing"] == [], f"JSBSim lacks {result['missing']}"
    return np.array(result["rows"], dtype=float)


def grid_states(n: int) -> list[dict[str, float]]:
    rng = np.random.default_rng(np.random.SeedSequence(20261214))
    states = []
    for _ in range(n):
        states.append(
            {
                "ic/h-sl-ft": rng.uniform(1000.0, 30000.0),
                "ic/u-fps": rng.uniform(250.0, 700.0),
                "ic/v-fps": rng.uniform(-40.0, 40.0),
                "ic/w-fps": rng.uniform(-60.0, 200.0),  # alpha about -8 .. +35 deg
                "ic/p-rad_sec": rng.uniform(-0.3, 0.3),
                "ic/q-rad_sec": rng.uniform(-0.2, 0.2),
                "ic/r-rad_sec": rng.uniform(-0.2, 0.2),
                "ic/phi-rad": rng.uniform(-0.8, 0.8),
                "ic/theta-rad": rng.uniform(-0.3, 0.4),
                "ic/psi-true-rad": rng.uniform(-3.0, 3.0),
                "stub/elevator-rad": rng.uniform(-0.4, 0.3),
                "stub/eta": rng.uniform(0.0, 0.4),
                "fcs/throttle-cmd-norm[0]": rng.uniform(0.0, 1.0),
                "fcs/throttle-cmd-norm[1]": rng.uniform(0.0, 1.0),
            }
        )
    return states


@pytest.fixture(scope="module")
def airframe():
    return load_airframe(STUB_FILE)


@pytest.fixture(scope="module")
def reference(airframe):
    states = grid_states(60)
    functions = list(airframe.aero.functions)
    thrusts = [f"propulsion/engine[{i}]/thrust-lbs" for i in range(len(airframe.engines))]
    names = [*AERO_LOADS, *PROP_LOADS, *CONDITION, *MASS, *functions, *thrusts]
    table = run_jsbsim(states, names)
    columns = {name: table[:, i] for i, name in enumerate(names)}
    inputs = {key: np.array([s[key] for s in states]) for key in states[0]}
    return inputs, columns, functions, thrusts


def relative(actual, expected, floor):
    """Largest |actual - expected| / max(|expected|, floor)."""
    actual, expected = np.asarray(actual, float), np.asarray(expected, float)
    return float(np.max(np.abs(actual - expected) / np.maximum(np.abs(expected), floor)))


def test_mass_properties_equal_jsbsim(airframe, reference):
    _, jsb, _, _ = reference
    ours = {
        "inertia/weight-lbs": airframe.weight_lbs,
        "inertia/cg-x-in": airframe.cg_in[0],
        "inertia/cg-y-in": airframe.cg_in[1],
        "inertia/cg-z-in": airframe.cg_in[2],
        "inertia/ixx-slugs_ft2": airframe.inertia_slugft2[0, 0],
        "inertia/iyy-slugs_ft2": airframe.inertia_slugft2[1, 1],
        "inertia/izz-slugs_ft2": airframe.inertia_slugft2[2, 2],
        "inertia/ixz-slugs_ft2": airframe.inertia_slugft2[0, 2],
    }
    for name, value in ours.items():
        # sums of a few products of O(1e5..1e6) numbers: round-off only
        error = relative(value, jsb[name][0], 1.0)
        assert error < 1e-12, f"{name}: rel. error {error:.2e}"


def native_state(inputs) -> np.ndarray:
    n = inputs["ic/u-fps"].size
    state = np.zeros((eom.STATE_SIZE, n))
    state[2] = -inputs["ic/h-sl-ft"]
    state[eom.VELOCITY] = inputs["ic/u-fps"], inputs["ic/v-fps"], inputs["ic/w-fps"]
    state[eom.QUATERNION] = eom.quaternion_from_euler(
        inputs["ic/phi-rad"], inputs["ic/theta-rad"], inputs["ic/psi-true-rad"]
    )
    state[eom.RATES] = inputs["ic/p-rad_sec"], inputs["ic/q-rad_sec"], inputs["ic/r-rad_sec"]
    return state


def test_flight_condition_from_the_state_equals_jsbsim(airframe, reference):
    inputs, jsb, _, _ = reference
    ours = dynamics.flight_condition(airframe, native_state(inputs), jsb["aero/alphadot-rad_sec"])
    # kinematics (alpha, beta, airspeed, rate ratios): same formulas; JSBSim carries the IC
    # velocity through its ECEF/local rotations, adding ~eps |V| = 1e-13 ft/s per component:
    # relative to angles floored at 1e-3 rad that is < 1e-10
    for name in ("aero/alpha-rad", "aero/beta-rad", "velocities/vt-fps", "aero/bi2vel",
                 "aero/ci2vel", "velocities/p-aero-rad_sec", "metrics/Sw-sqft"):  # fmt: skip
        error = relative(ours[name], jsb[name], 1e-3)
        assert error < 1e-10, f"{name}: rel. error {error:.2e}"
    # atmosphere: US 1976 constants here, JSBSim's own (sea-level pressure 2116.228 psf,
    # its gas constant): density differs by < 1e-5 and the speed of sound by < 3e-6 relative
    assert relative(ours["aero/qbar-psf"], jsb["aero/qbar-psf"], 1.0) < 2e-5
    assert relative(ours["velocities/mach"], jsb["velocities/mach"], 1e-3) < 5e-6
    # density altitude equals the geometric altitude on a standard day (JSBSim inverts its
    # density model numerically): 0.01 ft
    assert (
        np.max(np.abs(ours["atmosphere/density-altitude"] - jsb["atmosphere/density-altitude"]))
        < 0.01
    )


def test_aerodynamic_loads_equal_jsbsim(airframe, reference):
    inputs, jsb, functions, _ = reference
    props = {name: jsb[name] for name in CONDITION}
    props.update({"stub/elevator-rad": inputs["stub/elevator-rad"], "stub/eta": inputs["stub/eta"]})
    loads = dynamics.aerodynamic_loads(airframe, props)
    for name in functions:
        # the same function of the same inputs in double precision
        error = relative(loads.values[name], jsb[name], 1.0)
        assert error < 1e-11, f"{name}: rel. error {error:.2e}"
    ours = [*loads.force_body_lbf, *loads.moment_body_lbft]
    for name, value in zip(AERO_LOADS, ours, strict=True):
        # body loads of O(1e5) lbf, O(1e6) lbf ft: 1e-10 relative to the largest component
        scale = np.max(np.abs(jsb[name])) + 1.0
        error = np.max(np.abs(value - jsb[name])) / scale
        assert error < 1e-10, f"{name}: error {error:.2e} of the largest value"


def test_thrust_loads_equal_jsbsim(airframe, reference):
    inputs, jsb, _, thrusts = reference
    props = {name: jsb[name] for name in CONDITION}
    per_engine = []
    for i, engine in enumerate(airframe.engines):
        throttle = inputs[f"fcs/throttle-cmd-norm[{i}]"]
        thrust = engine.turbine.thrust_lbf(engine.turbine.n2_target_pct(throttle), props)
        # table lookups of the same mach and density altitude: round-off
        error = relative(thrust, jsb[thrusts[i]], 1.0)
        assert error < 1e-11, f"engine {i} thrust: rel. error {error:.2e}"
        per_engine.append(thrust)
    force, moment = dynamics.thrust_loads(airframe, np.array(per_engine))
    for name, value in zip(PROP_LOADS, [*force, *moment], strict=True):
        scale = np.max(np.abs(jsb[name])) + 1.0
        error = np.max(np.abs(value - jsb[name])) / scale
        assert error < 1e-10, f"{name}: error {error:.2e} of the largest value"


# --------------------------------------------------------------------------------------------
# The project aircraft
# --------------------------------------------------------------------------------------------

AIRCRAFT_FILE = (
    paths.jsbsim_root() / "aircraft" / paths.AIRCRAFT_NAME / f"{paths.AIRCRAFT_NAME}.xml"
)


def test_aircraft_and_system_files_are_inside_the_native_subset():
    """Every aerodynamic, engine and system function parses with icerisk.xmlfunc, so a new
    element in the XML fails here before the two models can drift apart."""
    airframe = load_airframe(AIRCRAFT_FILE)
    assert len(airframe.aero.functions) > 20 and airframe.engines
    for system in sorted((paths.jsbsim_root() / "systems").glob("*.xml")):
        for element in xmlfunc.parse_xml_file(system).iter("function"):
            xmlfunc.parse_function(element)


def aircraft_states(n: int) -> list[dict[str, float]]:
    rng = np.random.default_rng(np.random.SeedSequence(747))
    states = []
    for _ in range(n):
        u = rng.uniform(250.0, 800.0)
        states.append(
            {
                "ic/h-sl-ft": rng.uniform(500.0, 35000.0),
                "ic/u-fps": u,
                "ic/v-fps": rng.uniform(-0.1, 0.1) * u,  # beta within about +-6 deg
                "ic/w-fps": np.tan(np.radians(rng.uniform(-6.0, 32.0))) * u,  # into the stall
                "ic/p-rad_sec": rng.uniform(-0.2, 0.2),
                "ic/q-rad_sec": rng.uniform(-0.1, 0.1),
                "ic/r-rad_sec": rng.uniform(-0.1, 0.1),
                "ic/phi-rad": rng.uniform(-0.6, 0.6),
                "ic/theta-rad": rng.uniform(-0.2, 0.4),
                "pilot/column-norm": rng.uniform(-1.0, 1.0),
                "pilot/wheel-norm": rng.uniform(-1.0, 1.0),
                "pilot/pedal-norm": rng.uniform(-1.0, 1.0),
                "fcs/pitch-trim-cmd-norm": rng.uniform(-1.0, 1.0),
                "fcs/flap-cmd-deg": float(rng.choice([0.0, 1.0, 5.0, 10.0, 20.0, 25.0, 30.0])),
                "gear/gear-cmd-norm": float(rng.integers(0, 2)),
                "icing/eta-final": rng.uniform(0.0, 0.4),
                "icing/t0-s": 0.0,
                "icing/tmax-s": 0.0,  # a step: eta = eta-final from t = 0
                "icing/shape": float(rng.integers(0, 3)),
            }
        )
    return states


@pytest.fixture(scope="module")
def aircraft():
    return load_airframe(AIRCRAFT_FILE)


@pytest.fixture(scope="module")
def aircraft_reference(aircraft):
    states = aircraft_states(80)
    inputs = sorted(aircraft.aero.inputs)
    functions = list(aircraft.aero.functions)
    names = [*AERO_LOADS, *MASS, *inputs, *functions]
    table = run_jsbsim(states, names, paths.jsbsim_root(), paths.AIRCRAFT_NAME)
    return {name: table[:, i] for i, name in enumerate(names)}, inputs, functions


def test_aircraft_mass_properties_equal_jsbsim(aircraft, aircraft_reference):
    jsb, _, _ = aircraft_reference
    ours = {
        "inertia/weight-lbs": aircraft.weight_lbs,
        "inertia/cg-x-in": aircraft.cg_in[0],
        "inertia/cg-z-in": aircraft.cg_in[2],
        "inertia/ixx-slugs_ft2": aircraft.inertia_slugft2[0, 0],
        "inertia/iyy-slugs_ft2": aircraft.inertia_slugft2[1, 1],
        "inertia/izz-slugs_ft2": aircraft.inertia_slugft2[2, 2],
        "inertia/ixz-slugs_ft2": aircraft.inertia_slugft2[0, 2],
    }
    for name, value in ours.items():
        error = relative(value, jsb[name][0], 1.0)  # round-off of a few products
        assert error < 1e-12, f"{name}: rel. error {error:.2e}"


def test_aircraft_coefficients_and_loads_equal_jsbsim(aircraft, aircraft_reference):
    """Every aero/coefficient/... and the body forces and moments, with icing, deflections,
    flaps and gear, given JSBSim's inputs (surface positions, eta, K factors, condition)."""
    jsb, inputs, functions = aircraft_reference
    # the actuators are rate limited, so the deflections spread over about 7 deg only
    assert np.ptp(jsb["icing/eta"]) > 0.2 and np.ptp(jsb["fcs/elevator-left-pos-rad"]) > 0.05
    assert np.max(jsb["aero/alpha-deg"]) > 25.0  # the grid reaches the post-stall tables
    loads = dynamics.aerodynamic_loads(aircraft, {name: jsb[name] for name in inputs})
    for name in functions:
        # the same tables and products in double precision: round-off (1e-11 relative to
        # max(|value|, 1), i.e. far below 1 lbf on terms of up to 1e6 lbf)
        error = relative(loads.values[name], jsb[name], 1.0)
        assert error < 1e-11, f"{name}: rel. error {error:.2e}"
    for name, value in zip(
        AERO_LOADS, [*loads.force_body_lbf, *loads.moment_body_lbft], strict=True
    ):
        scale = np.max(np.abs(jsb[name])) + 1.0
        error = np.max(np.abs(value - jsb[name])) / scale
        assert error < 1e-10, f"{name}: error {error:.2e} of the largest value"


@pytest.mark.slow
def test_compiled_aircraft_coefficients_and_loads_equal_jsbsim(aircraft_reference):
    """The compiled kernels on the same 80 states: every aerodynamic function (``aero_eval``)
    and the body forces and moments of the state derivative (``derivative_at_condition``)."""
    from icerisk.native.compiled import CompiledSimulator

    jsb, inputs, functions = aircraft_reference
    compiled = CompiledSimulator()
    kernels, slots = compiled.kernels, compiled.layout["a"]
    arm = np.ascontiguousarray(compiled.airframe.body_arm_ft(compiled.airframe.aero_rp_in))
    # a probe of the derivative: unit mass and inertia, no gravity, thrust, velocity or rates,
    # so that the velocity and rate derivatives are the aerodynamic body force and moment
    x = np.zeros(eom.STATE_SIZE)
    x[6] = 1.0
    unit, none = np.eye(3), np.zeros(3)
    worst = dict.fromkeys(functions, 0.0)
    body = np.empty((len(AERO_LOADS), jsb[AERO_LOADS[0]].size))
    out = np.empty(eom.STATE_SIZE)
    for i in range(body.shape[1]):
        a = np.zeros(kernels.N_A)
        for name in inputs:
            a[slots[xmlfunc.canonical_name(name)]] = jsb[name][i]
        kernels.aero_eval(a)
        for name in functions:
            error = abs(a[slots[name]] - jsb[name][i]) / max(abs(jsb[name][i]), 1.0)
            worst[name] = max(worst[name], error)
        kernels.derivative_at_condition(x, a, 1.0, unit, unit, arm, none, none, 0.0, out)
        body[:, i] = [*out[3:6], *out[10:13]]
    # the same tables and products as JSBSim in double precision: round-off, as for the numpy
    # evaluator above
    bad = {name: f"{error:.2e}" for name, error in worst.items() if error >= 1e-11}
    assert not bad, f"{len(bad)} of {len(functions)} functions differ: {bad}"
    for name, value in zip(AERO_LOADS, body, strict=True):
        scale = np.max(np.abs(jsb[name])) + 1.0
        error = np.max(np.abs(value - jsb[name])) / scale
        assert error < 1e-10, f"{name}: error {error:.2e} of the largest value"
