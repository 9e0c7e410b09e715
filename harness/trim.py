"""Trim and modal analysis of the aircraft: ``harness.trim(...)`` and ``harness.modes(...)``.

How the modes are identified
----------------------------
JSBSim's linearisation (:meth:`harness.fdm.FDMSession.linearize`) gives the state matrix over
``Vt, Alpha, Theta, Q, Beta, Phi, P, Psi, R, Latitude, Longitude, Alt``. The classical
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

LONGITUDINAL_STATES = ("Vt", "Alpha", "Theta", "Q")
LATERAL_STATES = ("Beta", "Phi", "P", "R")
#: Minimum ratio |short period| / |phugoid| of the eigenvalue moduli for the split by size.
MIN_TIME_SCALE_RATIO = 3.0
#: Imaginary parts below this (rad/s) count as a real root.
REAL_ROOT_TOLERANCE_RAD_S = 1e-9


class ModeIdentificationError(ValueError):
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
    ``-time_constant_s * ln 2``).
    """
    re = complex(root).real
    return {"eigenvalue": [re, 0.0], "time_constant_s": -1.0 / re if re != 0 else math.inf}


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
