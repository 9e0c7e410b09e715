"""Trim and modal analysis of the aircraft: ``icerisk.trim(...)`` and ``icerisk.modes(...)``.

Both fly the process's JSBSim session (:func:`icerisk.fdm.session.session`): initial conditions,
reset with the configuration of :mod:`icerisk.aircraft` (gross weight, CG, flaps, gear; any
option left out takes the study configuration there), a constant icing severity ``eta``,
then JSBSim's longitudinal trim (alpha, throttles, stabilizer via ``fcs/pitch-trim-cmd-norm``;
elevators at zero column).

How the modes are identified
----------------------------
JSBSim's linearisation (:meth:`icerisk.fdm.session.FDMSession.linearize`) gives the state matrix
over ``Vt, Alpha, Theta, Q, Beta, Phi, P, Psi, R, Latitude, Longitude, Alt``. The classical
decoupled models are taken from it as sub-matrices:

* longitudinal ``[Vt, Alpha, Theta, Q]``; the altitude state (density gradient) and the
  position states are left out, as in the textbook four-state model;
* lateral-directional ``[Beta, Phi, P, R]``; heading ``Psi`` has no aerodynamic effect and
  only adds a zero eigenvalue.

At a wings-level symmetric trim the cross blocks are zero up to finite-difference noise; the
result reports ``coupling``, the largest shift of an eigenvalue of the eight-state matrix from
its block eigenvalue (rad/s), so a user sees when the split stops being valid.

Longitudinal: the four eigenvalues are ordered by modulus; the two largest form the short
period and the two smallest the phugoid (time-scale separation; a ratio of moduli under 3
raises :class:`ModeIdentificationError`). Either pair may be real (over-damped); its natural
frequency is then ``sqrt(l1 l2)`` and its damping ratio ``-(l1 + l2) / (2 wn)`` (>= 1).
Lateral: the single complex pair is the Dutch roll; of the two real roots the larger in modulus
is the roll subsidence and the smaller the spiral. Any other pattern (a coupled roll-spiral
oscillation, an over-damped Dutch roll) raises :class:`ModeIdentificationError` naming the
eigenvalues rather than mislabelling a mode.
"""

from __future__ import annotations

import math

import numpy as np

from icerisk import aircraft
from icerisk.fdm.session import session

LONGITUDINAL_STATES = ("Vt", "Alpha", "Theta", "Q")
LATERAL_STATES = ("Beta", "Phi", "P", "R")
#: Minimum ratio |short period| / |phugoid| of the eigenvalue moduli for the split by size.
MIN_TIME_SCALE_RATIO = 3.0
#: Imaginary parts below this (rad/s) count as a real root.
REAL_ROOT_TOLERANCE_RAD_S = 1e-9


#: Allowed icing severity (the reference model warns against values above about 0.4).
ETA_RANGE = (0.0, 0.4)
#: Icing shapes of ``icing/shape`` (docs/interfaces.md).
ICING_SHAPES = {"all": 0, "tail": 1, "wing": 2}


class ModeIdentificationError(RuntimeError):
    """The eigenvalues do not show the expected pattern of modes."""


def oscillatory_mode(pair: np.ndarray) -> dict:
    """Return the description of a second-order mode from its two eigenvalues.

    Parameters
    ----------
    pair : numpy.ndarray
        Two eigenvalues (1/s): a complex-conjugate pair or two real roots.

    Returns
    -------
    dict
        ``eigenvalue`` [re, im] (1/s; the root with im >= 0, for a real pair the slower
        root), ``eigenvalues`` (both, as [re, im]), ``wn_rad_s`` natural frequency,
        ``zeta`` damping ratio, ``period_s`` damped period (None for a real pair).
    """
    first, second = (complex(value) for value in pair)
    product, total = (first * second).real, (first + second).real
    wn = math.sqrt(abs(product))
    zeta = -total / (2.0 * wn) if wn > 0 else math.nan
    oscillating = abs(first.imag) > REAL_ROOT_TOLERANCE_RAD_S
    if oscillating:
        root = first if first.imag > 0 else second
        period = 2.0 * math.pi / abs(root.imag)
    else:
        root = min((first, second), key=abs)
        period = None
    return {
        "eigenvalue": [root.real, abs(root.imag) if oscillating else 0.0],
        "eigenvalues": [[value.real, value.imag] for value in (first, second)],
        "wn_rad_s": wn,
        "zeta": zeta,
        "period_s": period,
    }


def real_mode(root: complex) -> dict:
    """Return ``eigenvalue`` [re, 0] and ``time_constant_s`` = -1/re of a first-order mode.

    A negative time constant means a divergent mode (its time to double is
    ``-time_constant_s * ln 2``); a root at exactly zero has none (None).
    """
    re = complex(root).real
    return {"eigenvalue": [re, 0.0], "time_constant_s": -1.0 / re if re != 0 else None}


def longitudinal_modes(eigenvalues: np.ndarray) -> dict:
    """Split the four longitudinal eigenvalues into short period and phugoid (see module doc)."""
    roots = np.asarray(eigenvalues, dtype=complex)
    if roots.shape != (4,):
        raise ModeIdentificationError(f"longitudinal: expected 4 eigenvalues, got {roots}")
    ordered = roots[np.argsort(np.abs(roots), kind="stable")]
    phugoid, short_period = ordered[:2], ordered[2:]
    ratio = np.abs(short_period).min() / max(np.abs(phugoid).max(), 1e-300)
    if ratio < MIN_TIME_SCALE_RATIO:
        raise ModeIdentificationError(
            f"longitudinal: short period and phugoid not separated in time scale "
            f"(modulus ratio {ratio:.2f} < {MIN_TIME_SCALE_RATIO}); eigenvalues {roots}")
    return {"short_period": oscillatory_mode(short_period), "phugoid": oscillatory_mode(phugoid)}


def lateral_modes(eigenvalues: np.ndarray) -> dict:
    """Identify Dutch roll, roll subsidence and spiral from the four lateral eigenvalues."""
    roots = np.asarray(eigenvalues, dtype=complex)
    if roots.shape != (4,):
        raise ModeIdentificationError(f"lateral: expected 4 eigenvalues, got {roots}")
    complex_roots = roots[np.abs(roots.imag) > REAL_ROOT_TOLERANCE_RAD_S]
    real_roots = roots[np.abs(roots.imag) <= REAL_ROOT_TOLERANCE_RAD_S].real
    if complex_roots.size != 2 or real_roots.size != 2:
        raise ModeIdentificationError(
            "lateral: expected one complex pair (Dutch roll) and two real roots (roll, spiral); "
            f"eigenvalues {roots}")
    spiral, roll = real_roots[np.argsort(np.abs(real_roots))]
    return {"dutch_roll": oscillatory_mode(complex_roots), "roll": real_mode(roll),
            "spiral": real_mode(spiral)}


def identify_modes(A: np.ndarray, state_names: tuple[str, ...]) -> dict:
    """Return the five classical modes of a linearised aircraft.

    Parameters
    ----------
    A : numpy.ndarray
        State matrix (n, n) in JSBSim's state order and units.
    state_names : tuple of str
        JSBSim state names, containing ``LONGITUDINAL_STATES`` and ``LATERAL_STATES``.

    Returns
    -------
    dict
        ``short_period``, ``phugoid``, ``dutch_roll`` (see :func:`oscillatory_mode`), ``roll``,
        ``spiral`` (see :func:`real_mode`) and ``coupling`` (rad/s, see module docstring).
    """
    A = np.asarray(A, dtype=float)
    missing = [name for name in (*LONGITUDINAL_STATES, *LATERAL_STATES) if name not in state_names]
    if missing:
        raise KeyError(f"state matrix lacks states {missing}; it has {tuple(state_names)}")
    lon = [state_names.index(name) for name in LONGITUDINAL_STATES]
    lat = [state_names.index(name) for name in LATERAL_STATES]
    lon_roots = np.linalg.eigvals(A[np.ix_(lon, lon)])
    lat_roots = np.linalg.eigvals(A[np.ix_(lat, lat)])
    both = lon + lat
    coupled_roots = np.linalg.eigvals(A[np.ix_(both, both)])
    block_roots = np.concatenate([lon_roots, lat_roots])
    coupling = float(max(np.abs(block_roots - root).min() for root in coupled_roots))
    return {**longitudinal_modes(lon_roots), **lateral_modes(lat_roots), "coupling": coupling}


def _run_properties(flaps_deg, weight_lbf, cg_mac, gear_down, eta, icing_shape) -> dict:
    """Return the property values of a configuration with a constant icing severity."""
    study = aircraft.study_configuration()
    eta = float(eta)
    if not ETA_RANGE[0] <= eta <= ETA_RANGE[1]:
        raise ValueError(f"trim: eta = {eta!r} is outside the allowed range {list(ETA_RANGE)}")
    if icing_shape not in ICING_SHAPES:
        raise ValueError(f"trim: icing_shape = {icing_shape!r} is not one of "
                         f"{sorted(ICING_SHAPES)}")
    values = aircraft.configuration_properties(
        weight_lbf=study.weight_lbf if weight_lbf is None else weight_lbf,
        cg_mac=study.cg_mac if cg_mac is None else cg_mac,
        flaps_deg=study.flaps_deg if flaps_deg is None else flaps_deg,
        gear_down=study.gear_down if gear_down is None else bool(gear_down))
    # t0 = tmax = 0: eta equals eta_final from the first frame on (systems/icing.xml)
    values.update({"icing/eta-final": eta, "icing/t0-s": 0.0, "icing/tmax-s": 0.0,
                   "icing/shape": float(ICING_SHAPES[icing_shape])})
    return values


def _trim_session(altitude_m, speed_mps, altitude_ft, mach, flaps_deg, weight_lbf, cg_mac,
                  gear_down, eta, icing_shape, strict):
    study = aircraft.study_configuration()
    if altitude_m is None and altitude_ft is None:
        altitude_m = study.altitude_m
    if speed_mps is None and mach is None:
        speed_mps = study.airspeed_mps
    properties = _run_properties(flaps_deg, weight_lbf, cg_mac, gear_down, eta, icing_shape)
    fdm = session()
    fdm.set_initial_conditions(altitude_m, speed_mps, altitude_ft=altitude_ft, mach=mach)
    fdm.reset(properties)
    result = fdm.trim("longitudinal", strict=strict)
    summary = {
        "converged": result.converged, "reason": result.reason,
        "alpha_deg": result.alpha_deg, "theta_deg": result.theta_deg,
        "gamma_deg": result.gamma_deg, "elevator_deg": result.elevator_deg,
        "elevator_left_deg": result.elevator_left_deg,
        "elevator_right_deg": result.elevator_right_deg,
        "stabilizer_deg": result.stabilizer_deg, "throttle": result.throttle,
        "CL": result.cl, "CD": result.cd, "mach": result.mach, "qbar_pa": result.qbar_pa,
        "true_airspeed_mps": result.true_airspeed_mps, "altitude_m": result.altitude_m,
        "weight_lbf": result.weight_lbf,
        "cg_mac": study.cg_mac if cg_mac is None else float(cg_mac),
        "flaps_deg": properties[aircraft.FLAP_COMMAND],
        "gear_down": properties[aircraft.GEAR_COMMAND] > 0.5,
        "eta": float(eta), "icing_shape": icing_shape,
        "residuals": result.residuals,
    }
    return fdm, summary


def trim(altitude_m: float | None = None, speed_mps: float | None = None, *,
         altitude_ft: float | None = None, mach: float | None = None,
         flaps_deg: float | None = None, weight_lbf: float | None = None,
         cg_mac: float | None = None, gear_down: bool | None = None, eta: float = 0.0,
         icing_shape: str = "all", strict: bool = True) -> dict:
    """Trim the aircraft in steady wings-level level flight.

    Parameters
    ----------
    altitude_m, altitude_ft : float, optional
        Altitude above sea level (m or ft; at most one). Default: the study altitude.
    speed_mps, mach : float, optional
        True airspeed (m/s) or Mach number (at most one). Default: the study airspeed.
    flaps_deg, weight_lbf, cg_mac, gear_down : optional
        Flap setting (deg), gross weight (lbf), CG (fraction of MAC), gear extended; each
        defaults to the study configuration of :mod:`icerisk.aircraft`.
    eta : float
        Constant icing severity factor, 0..0.4 (0: clean).
    icing_shape : {"all", "tail", "wing"}
        Published set of icing factors K.
    strict : bool
        Raise :class:`icerisk.fdm.session.TrimError` when the trim fails (default); if False return
        the state with ``converged`` False and the ``reason``.

    Returns
    -------
    dict
        ``converged``, ``reason``, ``alpha_deg``, ``theta_deg``, ``gamma_deg``,
        ``elevator_deg`` (mean of both sides) and each side, ``stabilizer_deg``, ``throttle``
        (0..1, mean lever), ``CL``, ``CD`` (wind axes), ``mach``, ``qbar_pa``,
        ``true_airspeed_mps``, ``altitude_m``, ``weight_lbf``, the configuration
        (``cg_mac``, ``flaps_deg``, ``gear_down``, ``eta``, ``icing_shape``) and the trim
        ``residuals`` (ft/s^2, rad/s^2).

    Raises
    ------
    ValueError
        If an argument is outside its range (message names the field and the range).
    icerisk.fdm.session.TrimError
        If the aircraft cannot be trimmed there (e.g. below the stall speed).
    """
    return _trim_session(altitude_m, speed_mps, altitude_ft, mach, flaps_deg, weight_lbf,
                         cg_mac, gear_down, eta, icing_shape, strict)[1]


def modes(altitude_m: float | None = None, speed_mps: float | None = None, *,
          altitude_ft: float | None = None, mach: float | None = None,
          flaps_deg: float | None = None, weight_lbf: float | None = None,
          cg_mac: float | None = None, gear_down: bool | None = None, eta: float = 0.0,
          icing_shape: str = "all") -> dict:
    """Trim the aircraft, linearise it and return its classical modes.

    Parameters are those of :func:`trim` (the trim must converge).

    Returns
    -------
    dict
        ``trim`` (the :func:`trim` result), ``short_period``, ``phugoid``, ``dutch_roll``
        (``eigenvalue`` [re, im] in 1/s, ``eigenvalues``, ``wn_rad_s``, ``zeta``,
        ``period_s``), ``roll``, ``spiral`` (``eigenvalue``, ``time_constant_s``) and
        ``coupling`` (1/s); see the module docstring for how the modes are identified.

    Raises
    ------
    icerisk.fdm.session.TrimError
        If the trim fails.
    ModeIdentificationError
        If the eigenvalues do not show the expected modes.
    """
    fdm, summary = _trim_session(altitude_m, speed_mps, altitude_ft, mach, flaps_deg,
                                 weight_lbf, cg_mac, gear_down, eta, icing_shape, strict=True)
    model = fdm.linearize()
    return {"trim": summary, **identify_modes(model.A, model.state_names)}
