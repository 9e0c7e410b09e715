"""Flat-earth 6-DOF rigid-body equations of motion with quaternion attitude (pure functions).

Frames: NED (north, east, down) is inertial; body axes x forward, y right, z down. The state
of a batch of B aircraft is an array of shape ``(13, B)``:

========  ===========================================  =========
rows      quantity                                     unit
========  ===========================================  =========
0..2      position north, east, down                   ft
3..5      body velocity u, v, w (relative to the air   ft/s
          mass when there is no wind)
6..9      attitude quaternion q0 (scalar), q1, q2, q3  --
          (rotation body -> NED)
10..12    body angular rates p, q, r                   rad/s
========  ===========================================  =========

The equations (Stevens & Lewis, *Aircraft Control and Simulation*, 3rd ed., eqs. 1.7-18 to
1.7-21, with the quaternion kinematics of eq. 1.8-15)::

    d(pos_ned)/dt = C_bn v_b
    dv_b/dt      = F_b / m + C_bn^T g_ned - omega x v_b
    dq/dt        = 1/2 q (x) (0, omega)
    domega/dt    = J^-1 (M_b - omega x J omega)
"""

from __future__ import annotations

import numpy as np

STATE_SIZE = 13
POSITION = slice(0, 3)
VELOCITY = slice(3, 6)
QUATERNION = slice(6, 10)
RATES = slice(10, 13)


def dcm_body_to_ned(quaternion: np.ndarray) -> np.ndarray:
    """Direction-cosine matrix from body to NED axes.

    Parameters
    ----------
    quaternion : numpy.ndarray
        Unit quaternion(s) ``(q0, q1, q2, q3)``, shape (4,) or (4, B), scalar first.

    Returns
    -------
    numpy.ndarray
        Shape (3, 3) or (3, 3, B): ``v_ned = C @ v_body``.
    """
    q0, q1, q2, q3 = quaternion
    return np.array(
        [
            [
                q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3,
                2 * (q1 * q2 - q0 * q3),
                2 * (q1 * q3 + q0 * q2),
            ],
            [
                2 * (q1 * q2 + q0 * q3),
                q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3,
                2 * (q2 * q3 - q0 * q1),
            ],
            [
                2 * (q1 * q3 - q0 * q2),
                2 * (q2 * q3 + q0 * q1),
                q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3,
            ],
        ]
    )


def quaternion_from_euler(phi_rad, theta_rad, psi_rad) -> np.ndarray:
    """Unit quaternion (body -> NED) of the 3-2-1 Euler angles (roll, pitch, yaw in rad)."""
    cf, sf = np.cos(np.multiply(phi_rad, 0.5)), np.sin(np.multiply(phi_rad, 0.5))
    ct, st = np.cos(np.multiply(theta_rad, 0.5)), np.sin(np.multiply(theta_rad, 0.5))
    cp, sp = np.cos(np.multiply(psi_rad, 0.5)), np.sin(np.multiply(psi_rad, 0.5))
    return np.array(
        [
            cf * ct * cp + sf * st * sp,
            sf * ct * cp - cf * st * sp,
            cf * st * cp + sf * ct * sp,
            cf * ct * sp - sf * st * cp,
        ]
    )


def euler_from_quaternion(quaternion: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """3-2-1 Euler angles (phi, theta, psi in rad; psi in (-pi, pi]) of a unit quaternion."""
    q0, q1, q2, q3 = quaternion
    phi = np.arctan2(2 * (q0 * q1 + q2 * q3), 1 - 2 * (q1 * q1 + q2 * q2))
    theta = np.arcsin(np.clip(2 * (q0 * q2 - q1 * q3), -1.0, 1.0))
    psi = np.arctan2(2 * (q0 * q3 + q1 * q2), 1 - 2 * (q2 * q2 + q3 * q3))
    return phi, theta, psi


def gravity_body(quaternion: np.ndarray, gravity_fps2) -> np.ndarray:
    """Gravity acceleration (ft/s^2) in body axes: ``C_bn^T (0, 0, g)``; shape (3,) or (3, B)."""
    q0, q1, q2, q3 = quaternion
    return np.multiply(
        gravity_fps2,
        np.array(
            [
                2 * (q1 * q3 - q0 * q2),
                2 * (q2 * q3 + q0 * q1),
                q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3,
            ]
        ),
    )


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Vector product of (3,) or (3, B) arrays along the first axis."""
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


def _matvec(matrix: np.ndarray, vector: np.ndarray) -> np.ndarray:
    if matrix.ndim == 2:
        return matrix @ vector
    return np.einsum("ij...,j...->i...", matrix, vector)


def rigid_body_derivative(
    state: np.ndarray,
    force_body_lbf: np.ndarray,
    moment_body_lbft: np.ndarray,
    mass_slug,
    inertia_slugft2: np.ndarray,
    inertia_inverse: np.ndarray,
    gravity_fps2,
) -> np.ndarray:
    """Time derivative of the 13-element rigid-body state.

    Parameters
    ----------
    state : numpy.ndarray
        Shape (13,) or (13, B), layout in the module docstring.
    force_body_lbf : numpy.ndarray
        External force without gravity (aerodynamic + thrust) in body axes, (3,) or (3, B).
    moment_body_lbft : numpy.ndarray
        External moment about the centre of gravity in body axes, (3,) or (3, B).
    mass_slug : float or numpy.ndarray
        Mass (slug), scalar or (B,).
    inertia_slugft2, inertia_inverse : numpy.ndarray
        Inertia tensor about the centre of gravity in body axes and its inverse, (3, 3) or
        (3, 3, B).
    gravity_fps2 : float or numpy.ndarray
        Gravity acceleration (ft/s^2), along NED down.

    Returns
    -------
    numpy.ndarray
        d(state)/dt, same shape as ``state``.
    """
    velocity = state[VELOCITY]
    quaternion = state[QUATERNION]
    omega = state[RATES]
    p, q, r = omega
    q0, q1, q2, q3 = quaternion

    derivative = np.empty_like(state)
    derivative[POSITION] = _matvec(dcm_body_to_ned(quaternion), velocity)
    derivative[VELOCITY] = (
        force_body_lbf / mass_slug + gravity_body(quaternion, gravity_fps2) - cross(omega, velocity)
    )
    derivative[QUATERNION] = 0.5 * np.array(
        [
            -q1 * p - q2 * q - q3 * r,
            q0 * p + q2 * r - q3 * q,
            q0 * q + q3 * p - q1 * r,
            q0 * r + q1 * q - q2 * p,
        ]
    )
    angular_momentum = _matvec(inertia_slugft2, omega)
    derivative[RATES] = _matvec(inertia_inverse, moment_body_lbft - cross(omega, angular_momentum))
    return derivative


def normalize_quaternion(state: np.ndarray) -> np.ndarray:
    """Return ``state`` with its quaternion rows scaled to unit norm (in place and returned)."""
    state[QUATERNION] /= np.sqrt(np.sum(state[QUATERNION] ** 2, axis=0))
    return state
