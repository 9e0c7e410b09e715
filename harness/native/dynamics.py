"""Forces, moments and the state derivative of the native aircraft, batched over B draws.

The flight condition is computed from the 13-element state (:mod:`icerisk.native.eom`) under
JSBSim's property names, the aircraft's aerodynamic functions are evaluated on it with
:mod:`icerisk.xmlfunc`, and the axis sums are turned into body forces and moments about the CG
as FGAerodynamics does:

* wind-axis forces ``(-D, S, -L)`` rotated to body axes by ``Tw2b(alpha, beta)``;
* moments = axis moments (rotated from stability to body axes when the file says so)
  + ``r_AERORP x F_aero`` (the arm from the CG to the reference point);
* thrust of each engine along its thruster axis at its location.

Still air, a flat non-rotating Earth and gravity ``g(h) = g_n(lat) (R / (R + h))^2`` are
assumed, with ``g_n`` the WGS84 normal gravity (which includes the centrifugal part of the
Earth's rotation) and R the equatorial radius; what the flat Earth leaves out (Coriolis, the
curvature term V^2 / R) is stated where the two models are compared.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from icerisk.native import eom
from icerisk.native.airframe import Airframe
from icerisk.native.atmosphere import standard_atmosphere_ft

EARTH_RADIUS_FT = 6_378_137.0 / 0.3048
RAD_TO_DEG = 180.0 / np.pi

#: Flight-condition properties the native model computes from the state (JSBSim names).
STATE_PROPERTIES = (
    "velocities/vt-fps", "velocities/mach", "velocities/u-fps", "velocities/v-fps",
    "velocities/w-fps", "velocities/p-rad_sec", "velocities/q-rad_sec", "velocities/r-rad_sec",
    "velocities/p-aero-rad_sec", "velocities/q-aero-rad_sec", "velocities/r-aero-rad_sec",
    "aero/alpha-rad", "aero/alpha-deg", "aero/beta-rad", "aero/beta-deg", "aero/mag-beta-rad",
    "aero/qbar-psf", "aero/bi2vel", "aero/ci2vel", "aero/alphadot-rad_sec",
    "aero/alphadot-deg_sec", "position/h-sl-ft", "position/h-agl-ft",
    "atmosphere/density-altitude", "atmosphere/rho-slugs_ft3", "atmosphere/sigma",
    "metrics/Sw-sqft", "metrics/bw-ft", "metrics/cbarw-ft", "attitude/phi-rad",
    "attitude/theta-rad", "attitude/psi-rad", "aero/h_b-mac-ft", "aero/h_b-cg-ft",
)  # fmt: skip


def normal_gravity_fps2(latitude_rad=0.0) -> np.ndarray:
    """WGS84 normal gravity at sea level (ft/s^2), Somigliana's formula.

    It is the gravity a plumb line measures on the ellipsoid: attraction plus the centrifugal
    acceleration of the Earth's rotation (9.7803 m/s^2 at the equator, 9.8322 at the poles).
    """
    s2 = np.sin(latitude_rad) ** 2
    return (
        9.7803253359 * (1.0 + 0.00193185265241 * s2) / np.sqrt(1.0 - 0.00669437999013 * s2) / 0.3048
    )


def gravity_fps2(altitude_ft, latitude_rad=0.0) -> np.ndarray:
    """Gravity (ft/s^2) at a geometric altitude (ft): normal gravity at the latitude, scaled
    by the inverse square of the distance from the Earth's centre."""
    ratio = EARTH_RADIUS_FT / (EARTH_RADIUS_FT + np.asarray(altitude_ft, dtype=float))
    return normal_gravity_fps2(latitude_rad) * ratio * ratio


def flight_condition(
    airframe: Airframe, state: np.ndarray, alphadot_rad_s
) -> dict[str, np.ndarray]:
    """Flight-condition properties of ``state`` (13, B) under their JSBSim names.

    Parameters
    ----------
    airframe : Airframe
        Geometry (wing area, span, chord).
    state : numpy.ndarray
        Rigid-body state (13, B).
    alphadot_rad_s : float or numpy.ndarray
        Angle-of-attack rate (rad/s), held from the previous frame like JSBSim's one-frame lag.
    """
    u, v, w = state[eom.VELOCITY]
    p, q, r = state[eom.RATES]
    altitude_ft = -state[2]
    uw2 = u * u + w * w
    vt = np.sqrt(uw2 + v * v)
    alpha = np.arctan2(w, u)
    beta = np.arctan2(v, np.sqrt(uw2))
    air = standard_atmosphere_ft(altitude_ft, nan_for_non_finite=True)
    phi, theta, psi = eom.euler_from_quaternion(state[eom.QUATERNION])
    half_over_v = 0.5 / np.maximum(vt, 1e-6)
    h_over_b = altitude_ft / airframe.span_ft
    return {
        "velocities/vt-fps": vt,
        "velocities/mach": vt / air.speed_of_sound_fps,
        "velocities/u-fps": u,
        "velocities/v-fps": v,
        "velocities/w-fps": w,
        "velocities/p-rad_sec": p,
        "velocities/q-rad_sec": q,
        "velocities/r-rad_sec": r,
        "velocities/p-aero-rad_sec": p,
        "velocities/q-aero-rad_sec": q,
        "velocities/r-aero-rad_sec": r,
        "aero/alpha-rad": alpha,
        "aero/alpha-deg": alpha * RAD_TO_DEG,
        "aero/beta-rad": beta,
        "aero/beta-deg": beta * RAD_TO_DEG,
        "aero/mag-beta-rad": np.abs(beta),
        "aero/qbar-psf": 0.5 * air.density_slugpft3 * vt * vt,
        "aero/bi2vel": airframe.span_ft * half_over_v,
        "aero/ci2vel": airframe.chord_ft * half_over_v,
        "aero/alphadot-rad_sec": alphadot_rad_s + 0.0 * u,
        "aero/alphadot-deg_sec": (alphadot_rad_s + 0.0 * u) * RAD_TO_DEG,
        "position/h-sl-ft": altitude_ft,
        "position/h-agl-ft": altitude_ft,
        "atmosphere/density-altitude": altitude_ft,
        "atmosphere/rho-slugs_ft3": air.density_slugpft3,
        "atmosphere/sigma": air.density_ratio,
        "metrics/Sw-sqft": airframe.wing_area_ft2 + 0.0 * u,
        "metrics/bw-ft": airframe.span_ft + 0.0 * u,
        "metrics/cbarw-ft": airframe.chord_ft + 0.0 * u,
        "attitude/phi-rad": phi,
        "attitude/theta-rad": theta,
        "attitude/psi-rad": psi,
        "aero/h_b-mac-ft": h_over_b,
        "aero/h_b-cg-ft": h_over_b,
    }


@dataclass
class AeroResult:
    """Aerodynamic loads of a batch: body forces (lbf) and moments about the CG (lbf ft)."""

    force_body_lbf: np.ndarray
    moment_body_lbft: np.ndarray
    values: dict[str, np.ndarray] = field(repr=False)


def aerodynamic_loads(
    airframe: Airframe, props: Mapping[str, np.ndarray], same_frame: bool = False
) -> AeroResult:
    """Evaluate the aerodynamic functions and assemble body forces and CG moments.

    Parameters
    ----------
    airframe : Airframe
        The aircraft (its ``aero`` function set and reference point).
    props : mapping
        Every input of ``airframe.aero`` (flight condition, surfaces, icing), arrays (B,).
    same_frame : bool
        The surfaces, icing and configuration inputs are those of the previous call (a later
        stage of the same integration step): reuse their cached sub-expressions.

    Returns
    -------
    AeroResult
        Forces (3, B), moments (3, B) and every evaluated function value.
    """
    values = airframe.aero.evaluate(props, same_frame=same_frame)
    drag = airframe.aero.axis_sum("DRAG", values) if "DRAG" in airframe.aero.axes else 0.0
    side = airframe.aero.axis_sum("SIDE", values) if "SIDE" in airframe.aero.axes else 0.0
    lift = airframe.aero.axis_sum("LIFT", values) if "LIFT" in airframe.aero.axes else 0.0
    alpha, beta = props["aero/alpha-rad"], props["aero/beta-rad"]
    shape = np.shape(alpha)
    wind = np.array([-np.broadcast_to(drag, shape), np.broadcast_to(side, shape),
                     -np.broadcast_to(lift, shape)])  # fmt: skip
    ca, sa = np.cos(alpha), np.sin(alpha)
    cb, sb = np.cos(beta), np.sin(beta)
    force = np.array(
        [
            ca * cb * wind[0] - ca * sb * wind[1] - sa * wind[2],
            sb * wind[0] + cb * wind[1],
            sa * cb * wind[0] - sa * sb * wind[1] + ca * wind[2],
        ]
    )
    moment = np.array(
        [
            np.broadcast_to(airframe.aero.axis_sum(axis, values), shape)
            if axis in airframe.aero.axes
            else np.zeros(shape)
            for axis in ("ROLL", "PITCH", "YAW")
        ]
    )
    if airframe.moments_in_stability_axes:  # Ts2b: rotate by alpha about the y axis
        roll, pitch, yaw = moment
        moment = np.array([ca * roll - sa * yaw, pitch, sa * roll + ca * yaw])
    arm = airframe.body_arm_ft(airframe.aero_rp_in)
    moment = moment + eom.cross(arm[:, None] if force.ndim == 2 else arm, force)
    return AeroResult(force, moment, values)


def thrust_loads(airframe: Airframe, thrust_lbf: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Body force (3, B) and CG moment (3, B) of the engines' thrusts ``thrust_lbf`` (E, B)."""
    force = 0.0
    moment = 0.0
    for engine, thrust in zip(airframe.engines, thrust_lbf, strict=True):
        direction = engine.thrust_direction_body()[:, None]
        f = direction * thrust
        arm = airframe.body_arm_ft(engine.location_in)[:, None]
        force = force + f
        moment = moment + eom.cross(arm, f)
    return force, moment
