"""Unit tests of the native model's pure parts: standard atmosphere, 6-DOF equations, RK4."""

from __future__ import annotations

import math

import numpy as np
import pytest

from icerisk.native import atmosphere, eom
from icerisk.native.integrate import rk4_step


def relative_error(actual, expected):
    actual, expected = np.asarray(actual, float), np.asarray(expected, float)
    return float(np.max(np.abs(actual - expected) / np.maximum(np.abs(expected), 1e-300)))


# U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562), Table I, geometric altitude:
# (altitude m, temperature K, pressure Pa, density kg/m^3, speed of sound m/s), as printed
# (5-6 significant digits).
US76_TABLE = [
    (0.0, 288.150, 1.01325e5, 1.2250, 340.294),
    (1000.0, 281.651, 8.98763e4, 1.11166, 336.435),
    (3000.0, 268.659, 7.01211e4, 0.909254, 328.584),
    (5000.0, 255.676, 5.40482e4, 0.736429, 320.545),
    (11000.0, 216.774, 2.26999e4, 0.364801, 295.154),
    (20000.0, 216.650, 5.52929e3, 0.0889097, 295.070),
    (32000.0, 228.490, 8.89063e2, 0.0135551, 303.025),
]


def test_standard_atmosphere_matches_the_1976_table():
    table = np.array(US76_TABLE)
    air = atmosphere.standard_atmosphere(table[:, 0])
    # the table is printed to 5-6 significant digits: 2e-5 relative covers its rounding
    for column, value in enumerate(
        (air.temperature_k, air.pressure_pa, air.density_kgpm3, air.speed_of_sound_mps), start=1
    ):
        error = relative_error(value, table[:, column])
        assert error < 2e-5, f"column {column}: max rel. error {error:.2e}"


def test_standard_atmosphere_imperial_units():
    air = atmosphere.standard_atmosphere_ft(0.0)
    # JSBSim sea-level values: 518.67 R, 2116.22 lbf/ft^2, 0.0023769 slug/ft^3, 1116.45 ft/s
    assert relative_error(air.temperature_r, 518.67) < 1e-12
    assert relative_error(air.pressure_psf, 2116.2166) < 1e-7  # 101325 Pa exactly
    assert relative_error(air.density_slugpft3, 0.00237689) < 2e-6
    assert relative_error(air.speed_of_sound_fps, 1116.45) < 5e-6
    assert relative_error(air.density_ratio, 1.0) < 1e-12


def test_standard_atmosphere_rejects_bad_altitude():
    with pytest.raises(ValueError, match="altitude_m must be finite and within"):
        atmosphere.standard_atmosphere([1000.0, math.nan])
    with pytest.raises(ValueError, match="within"):
        atmosphere.standard_atmosphere(90_000.0)
    with pytest.raises(ValueError, match="within"):  # a NaN beside it does not hide it
        atmosphere.standard_atmosphere([90_000.0, math.nan], nan_for_non_finite=True)


def test_standard_atmosphere_of_a_diverged_draw_is_nan():
    """In a batch, a non-finite altitude gives NaN air and leaves the other draws exact."""
    air = atmosphere.standard_atmosphere([1000.0, math.nan], nan_for_non_finite=True)
    alone = atmosphere.standard_atmosphere(1000.0)
    for name in ("temperature_k", "pressure_pa", "density_kgpm3", "speed_of_sound_mps"):
        got = getattr(air, name)
        assert got[0] == getattr(alone, name) and math.isnan(got[1]), name


def make_state(u=0.0, v=0.0, w=0.0, phi=0.0, theta=0.0, psi=0.0, p=0.0, q=0.0, r=0.0):
    state = np.zeros(eom.STATE_SIZE)
    state[eom.VELOCITY] = (u, v, w)
    state[eom.QUATERNION] = eom.quaternion_from_euler(phi, theta, psi)
    state[eom.RATES] = (p, q, r)
    return state


MASS = 20_000.0  # slug
G = 32.174
INERTIA = np.array([[1.8e7, 0.0, -9.7e5], [0.0, 3.3e7, 0.0], [-9.7e5, 0.0, 4.97e7]])
INVERSE = np.linalg.inv(INERTIA)


def derivative(state, force=(0.0, 0.0, 0.0), moment=(0.0, 0.0, 0.0)):
    return eom.rigid_body_derivative(
        state, np.array(force), np.array(moment), MASS, INERTIA, INVERSE, G
    )


def test_euler_quaternion_round_trip():
    angles = (0.3, -0.4, 2.5)
    back = eom.euler_from_quaternion(eom.quaternion_from_euler(*angles))
    assert np.allclose(back, angles, rtol=0, atol=1e-14)  # a few ulp of O(1) angles


def test_level_flight_with_lift_equal_weight_is_an_equilibrium():
    state = make_state(u=400.0)
    xdot = derivative(state, force=(0.0, 0.0, -MASS * G))
    assert np.allclose(xdot[eom.VELOCITY], 0.0, atol=1e-12)
    assert np.allclose(xdot[eom.QUATERNION], 0.0, atol=0.0)
    assert np.allclose(xdot[eom.POSITION], (400.0, 0.0, 0.0), rtol=1e-15)


def test_translational_equations_by_hand():
    # pitched up 10 deg, rolled 20 deg, rates p, q, r; hand-derived:
    # udot = X/m - g sin(theta) + r v - q w
    # vdot = Y/m + g cos(theta) sin(phi) + p w - r u
    # wdot = Z/m + g cos(theta) cos(phi) + q u - p v
    u, v, w, p, q, r = 300.0, 10.0, 30.0, 0.05, 0.1, -0.02
    phi, theta = math.radians(20.0), math.radians(10.0)
    force = (1.0e5, -2.0e4, -6.0e5)
    xdot = derivative(make_state(u, v, w, phi, theta, 0.3, p, q, r), force=force)
    expected = (
        force[0] / MASS - G * math.sin(theta) + r * v - q * w,
        force[1] / MASS + G * math.cos(theta) * math.sin(phi) + p * w - r * u,
        force[2] / MASS + G * math.cos(theta) * math.cos(phi) + q * u - p * v,
    )
    assert relative_error(xdot[eom.VELOCITY], expected) < 1e-13  # round-off of O(10) sums


def test_rotational_equations_by_hand():
    # Stevens & Lewis eq. 1.7-20 with Ixy = Iyz = 0, Gamma = Ixx Izz - Ixz^2
    ixx, iyy, izz, ixz = 1.8e7, 3.3e7, 4.97e7, 9.7e5
    p, q, r = 0.2, -0.1, 0.3
    moment = (2.0e6, -1.0e6, 5.0e5)
    gamma = ixx * izz - ixz**2
    c1 = ((iyy - izz) * izz - ixz**2) / gamma
    c2 = (ixx - iyy + izz) * ixz / gamma
    c3, c4 = izz / gamma, ixz / gamma
    c5, c6, c7 = (izz - ixx) / iyy, ixz / iyy, 1.0 / iyy
    c8 = (ixx * (ixx - iyy) + ixz**2) / gamma
    c9 = ixx / gamma
    ell, m, n = moment
    expected = (
        (c1 * r + c2 * p) * q + c3 * ell + c4 * n,
        c5 * p * r - c6 * (p * p - r * r) + c7 * m,
        (c8 * p - c2 * r) * q + c4 * ell + c9 * n,
    )
    xdot = derivative(make_state(u=200.0, p=p, q=q, r=r), moment=moment)
    assert relative_error(xdot[eom.RATES], expected) < 1e-12


def test_quaternion_rate_matches_euler_kinematics():
    phi, theta, psi, p, q, r = 0.4, 0.2, -1.0, 0.1, -0.05, 0.08
    qdot = derivative(make_state(u=100.0, phi=phi, theta=theta, psi=psi, p=p, q=q, r=r))[
        eom.QUATERNION
    ]
    quaternion = eom.quaternion_from_euler(phi, theta, psi)
    h = 1e-6
    rates = (
        np.array(eom.euler_from_quaternion(quaternion + h * qdot))
        - np.array(eom.euler_from_quaternion(quaternion - h * qdot))
    ) / (2 * h)
    expected = (
        p + math.tan(theta) * (q * math.sin(phi) + r * math.cos(phi)),
        q * math.cos(phi) - r * math.sin(phi),
        (q * math.sin(phi) + r * math.cos(phi)) / math.cos(theta),
    )
    # central difference, step 1e-6: truncation O(h^2) ~ 1e-12, round-off ~ eps / h ~ 1e-10
    assert np.allclose(rates, expected, rtol=0, atol=1e-9)


def test_navigation_equation_heading_east():
    xdot = derivative(make_state(u=100.0, w=5.0, psi=math.pi / 2))
    assert np.allclose(xdot[eom.POSITION], (0.0, 100.0, 5.0), rtol=0, atol=1e-12)


def test_batched_derivative_equals_single_calls():
    rng = np.random.default_rng(np.random.SeedSequence(11))
    states = np.stack(
        [make_state(*rng.uniform(-1, 1, 9) * [300, 20, 30, 0.5, 0.3, 3, 0.2, 0.2, 0.2])
         for _ in range(5)], axis=1
    )  # fmt: skip
    forces, moments = rng.normal(0, 1e5, (3, 5)), rng.normal(0, 1e6, (3, 5))
    batched = eom.rigid_body_derivative(states, forces, moments, MASS, INERTIA, INVERSE, G)
    for i in range(5):
        single = derivative(states[:, i], forces[:, i], moments[:, i])
        # (3, 3) @ (3, B) and @ (3,) may sum in a different order: a few ulp
        assert np.allclose(batched[:, i], single, rtol=1e-14, atol=1e-300)


def test_rk4_step_is_the_fourth_order_taylor_polynomial_for_linear_systems():
    # for x' = A x one RK4 step is exactly (I + hA + (hA)^2/2 + (hA)^3/6 + (hA)^4/24) x
    a = np.array([[-0.5, 2.0], [-3.0, -0.1]])
    x0, h = np.array([1.0, -2.0]), 0.02
    ha = h * a
    taylor = np.eye(2) + ha + ha @ ha / 2 + ha @ ha @ ha / 6 + ha @ ha @ ha @ ha / 24
    x1, stages = rk4_step(lambda x: a @ x, x0, h)
    assert relative_error(x1, taylor @ x0) < 1e-14
    assert np.array_equal(stages[0], a @ x0)


def test_rk4_global_error_is_fourth_order():
    def error(h):
        x = np.array([1.0])
        for _ in range(round(1.0 / h)):
            x, _ = rk4_step(lambda y: -2.0 * y, x, h)
        return abs(x[0] - math.exp(-2.0))

    order = math.log2(error(0.1) / error(0.05))
    assert 3.8 < order < 4.2, f"observed order {order:.2f}"  # asymptotic order 4
