"""Flight safety window arithmetic: colour a time history, integrate the spectrum, compute R.

Seed paper section 5.1: each safety parameter's value at each instant takes a colour from its
break points (:mod:`icerisk.window.palette`); the integrated safety spectrum xi(t) is the most
dangerous colour over all parameters at that instant (paper Eq. 28); the fractions P_g, P_y,
P_r, P_b of the four colours over the forecast interval, weighted by the risk gains, give the
risk value R = P_b V_b + P_r V_r + P_y V_y + P_g V_g of one flight condition.

The colouring functions are pure functions on arrays; :func:`envelope_references` evaluates
the reference quantities that resolve the break points (stall AOA, stall speed, maximum
operating speed, structural load limits) at every instant of a flight.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from icerisk import aircraft
from icerisk.native.atmosphere import GAMMA_AIR, standard_atmosphere
from icerisk.window.palette import (
    BLACK_DEEP,
    BLACK_LIGHT,
    CLASS_NAMES,
    GREEN,
    RED_DARK,
    RED_LIGHT,
    SHADE_CLASS,
    SHADE_RANK,
    YELLOW_DARK,
    YELLOW_LIGHT,
    Breaks,
    Palette,
)

# Shades entered on each side when 0, 1, 2, 3 or 4 break points have been crossed.
_LOW_SHADES = np.array([GREEN, YELLOW_LIGHT, RED_LIGHT, BLACK_LIGHT, BLACK_DEEP], dtype=np.int8)
_HIGH_SHADES = np.array([GREEN, YELLOW_DARK, RED_DARK, BLACK_LIGHT, BLACK_DEEP], dtype=np.int8)


@dataclass(frozen=True)
class Spectrum:
    """Safety spectra of one flight.

    Attributes
    ----------
    shades : dict of str to numpy.ndarray
        Per-parameter shade codes ``(T,)`` (see :mod:`icerisk.window.palette`), in palette order.
    integrated : numpy.ndarray
        Integrated spectrum xi(t) as shade codes ``(T,)``.
    fractions : dict of str to float
        ``{"green": P_g, "yellow": P_y, "red": P_r, "black": P_b}`` of the integrated spectrum.
    risk : float
        Risk value R.
    """

    shades: dict[str, np.ndarray]
    integrated: np.ndarray
    fractions: dict[str, float]
    risk: float


def colour_parameter(values: np.ndarray, breaks: Breaks) -> np.ndarray:
    """Shade code of one parameter at each instant.

    Parameters
    ----------
    values : numpy.ndarray
        Parameter values ``(T,)`` in the parameter's unit.
    breaks : Breaks
        Low and/or high break points, arrays ``(T, 4)`` (``a < b < c < d`` in each row).

    Returns
    -------
    numpy.ndarray
        ``int8`` shade codes ``(T,)``; a value on a break point takes the more severe shade.
        NaN values are coloured deep black (a non-finite state is a lost flight).

    Raises
    ------
    ValueError
        If the shapes disagree or neither side is given.
    """
    values = np.asarray(values, dtype=float)
    if values.ndim != 1:
        raise ValueError(f"values must be 1-D (T,), got shape {values.shape}")
    if breaks.low is None and breaks.high is None:
        raise ValueError("breaks must have a low and/or a high side")
    shades = np.zeros(values.shape, dtype=np.int8)
    rank = np.zeros(values.shape, dtype=np.int8)
    for points, side_shades, crossed in (
        (breaks.low, _LOW_SHADES, lambda v, p: np.sum(v[:, None] <= p, axis=1)),
        (breaks.high, _HIGH_SHADES, lambda v, p: np.sum(v[:, None] >= p, axis=1)),
    ):
        if points is None:
            continue
        if points.shape != (values.size, 4):
            raise ValueError(f"break points must have shape ({values.size}, 4), got {points.shape}")
        side = side_shades[crossed(values, points)]
        worse = SHADE_RANK[side] > rank
        shades = np.where(worse, side, shades)
        rank = SHADE_RANK[shades]
    return np.where(np.isnan(values), np.int8(BLACK_DEEP), shades).astype(np.int8)


def integrate_spectrum(shades: Mapping[str, np.ndarray]) -> np.ndarray:
    """Integrated safety spectrum xi(t): the most severe shade over all parameters (Eq. 28).

    Parameters
    ----------
    shades : mapping of str to numpy.ndarray
        Shade codes ``(T,)`` of each parameter; ties go to the first parameter.

    Returns
    -------
    numpy.ndarray
        ``int8`` shade codes ``(T,)``.
    """
    if not shades:
        raise ValueError("need the spectrum of at least one parameter")
    stack = np.stack([np.asarray(s, dtype=np.int8) for s in shades.values()])
    worst = np.argmax(SHADE_RANK[stack], axis=0)
    return np.take_along_axis(stack, worst[None, :], axis=0)[0]


def colour_fractions(spectrum: np.ndarray) -> dict[str, float]:
    """Fractions of the forecast interval spent in each colour class.

    Parameters
    ----------
    spectrum : numpy.ndarray
        Shade codes ``(T,)`` at equally spaced instants.

    Returns
    -------
    dict of str to float
        ``{"green": P_g, "yellow": P_y, "red": P_r, "black": P_b}``, summing to 1.
    """
    spectrum = np.asarray(spectrum)
    if spectrum.size == 0:
        raise ValueError("the spectrum is empty")
    counts = np.bincount(SHADE_CLASS[spectrum], minlength=4)
    return {name: float(c) / spectrum.size for name, c in zip(CLASS_NAMES, counts, strict=True)}


def risk_value(fractions: Mapping[str, float], gains: Mapping[str, float]) -> float:
    """Risk value R = P_b V_b + P_r V_r + P_y V_y + P_g V_g.

    Parameters
    ----------
    fractions : mapping
        Colour fractions keyed ``green, yellow, red, black`` (each in [0, 1], sum 1).
    gains : mapping
        Risk gains with the same keys.
    """
    total = sum(fractions[k] for k in CLASS_NAMES)
    if not np.isclose(total, 1.0, atol=1e-9) or min(fractions[k] for k in CLASS_NAMES) < 0.0:
        raise ValueError(f"colour fractions must be >= 0 and sum to 1, got {dict(fractions)}")
    return float(sum(fractions[k] * gains[k] for k in CLASS_NAMES))


def assess(
    history: Mapping[str, np.ndarray],
    palette: Palette,
    references: Mapping[str, np.ndarray],
) -> Spectrum:
    """Colour a time history and return its spectra, colour fractions and risk value.

    Parameters
    ----------
    history : mapping of str to numpy.ndarray
        Channels ``(T,)`` at equally spaced instants over the forecast interval, holding at
        least the channel of every palette parameter (e.g. ``alpha_deg``, ``airspeed_mps``).
    palette : Palette
        Break-point rules and risk gains.
    references : mapping of str to numpy.ndarray
        Reference quantities over the same instants (see :meth:`Palette.references_needed`).

    Raises
    ------
    KeyError
        If a channel the palette needs is missing (the message lists what is there).
    """
    missing = [p.channel for p in palette.parameters if p.channel not in history]
    if missing:
        raise KeyError(f"time history lacks channels {missing}; has {sorted(history)}")
    n_samples = int(np.asarray(history[palette.parameters[0].channel]).size)
    breaks = palette.break_points(references, n_samples)
    shades = {
        p.name: colour_parameter(np.asarray(history[p.channel]), breaks[p.name])
        for p in palette.parameters
    }
    integrated = integrate_spectrum(shades)
    fractions = colour_fractions(integrated)
    return Spectrum(
        shades=shades,
        integrated=integrated,
        fractions=fractions,
        risk=risk_value(fractions, palette.gains),
    )


#: Maximum operating Mach number MMO of the 747-100/200 class.
MMO = 0.92
#: Sea-level standard pressure (Pa) and speed of sound (m/s), for the CAS conversion.
_P0_PA = 101_325.0
_A0_MPS = 340.294
_MPS_PER_KT = 1852.0 / 3600.0
#: Limit manoeuvring load factors (g) of CS/FAR 25.337 (flaps up: +2.5 for a transport of this
#: weight, -1.0) and 25.345 (flaps extended: +2.0, 0.0).
NZ_LIMITS_FLAPS_UP_G = (-1.0, 2.5)
NZ_LIMITS_FLAPS_DOWN_G = (0.0, 2.0)


def cas_to_tas_mps(cas_mps: np.ndarray, altitude_m: np.ndarray) -> np.ndarray:
    """True airspeed (m/s) of a calibrated airspeed (m/s) at an altitude (m), ISA, subsonic.

    Uses the compressible pitot relations: impact pressure from CAS at sea level, then the Mach
    number at the local static pressure, times the local speed of sound.
    """
    air = standard_atmosphere(altitude_m)
    k = (GAMMA_AIR - 1.0) / 2.0
    e = GAMMA_AIR / (GAMMA_AIR - 1.0)
    qc = _P0_PA * ((1.0 + k * (np.asarray(cas_mps) / _A0_MPS) ** 2) ** e - 1.0)
    mach = np.sqrt(((qc / air.pressure_pa + 1.0) ** (1.0 / e) - 1.0) / k)
    return mach * air.speed_of_sound_mps


def max_operating_speed_mps(flaps_deg: float, altitude_m: np.ndarray) -> np.ndarray:
    """Maximum operating true airspeed (m/s): the least of VMO (or the flap placard) and MMO.

    Parameters
    ----------
    flaps_deg : float
        Flap setting (deg); the placard speeds (CAS) are :data:`icerisk.aircraft.FLAP_PLACARD_KT`
        (flaps 0: VMO = 365 KCAS).
    altitude_m : numpy.ndarray
        Altitude (m) at each instant.
    """
    if flaps_deg not in aircraft.FLAP_PLACARD_KT:
        raise ValueError(
            f"flaps_deg = {flaps_deg}: allowed: {sorted(aircraft.FLAP_PLACARD_KT)} deg"
        )
    altitude_m = np.asarray(altitude_m, dtype=float)
    placard = cas_to_tas_mps(aircraft.FLAP_PLACARD_KT[flaps_deg] * _MPS_PER_KT, altitude_m)
    return np.minimum(placard, MMO * standard_atmosphere(altitude_m).speed_of_sound_mps)


def envelope_references(
    history: Mapping[str, np.ndarray], weight_lbf: float, flaps_deg: float, ice_shape: str = "all"
) -> dict[str, np.ndarray]:
    """Reference quantities of the palette at every instant of a flight.

    Parameters
    ----------
    history : mapping of str to numpy.ndarray
        Channels ``mach``, ``eta`` and ``altitude_m``, each ``(T,)``.
    weight_lbf : float
        Gross weight (lbf).
    flaps_deg : float
        Flap setting (deg).
    ice_shape : {"all", "tail", "wing"}
        Ice shape whose lift-slope factor sets the iced stall speed.

    Returns
    -------
    dict of str to numpy.ndarray
        ``alpha_stall_deg`` (:func:`icerisk.envelope.stall_alpha_deg` at the flap setting, Mach
        and eta of each instant), ``stall_speed_mps`` (:func:`icerisk.envelope.stall_speed_mps`,
        true airspeed), ``max_operating_speed_mps``, ``nz_limit_max_g``, ``nz_limit_min_g``.
        Non-finite samples (a flight that diverged) take the last finite value.
    """
    from icerisk import envelope

    mach, eta, altitude = (_hold_finite(np.asarray(history[k], dtype=float), k)
                           for k in ("mach", "eta", "altitude_m"))
    # A diverging flight may leave the envelope's input ranges; its later samples are lost
    # (deep black) anyway, so the references are evaluated at the nearest valid input.
    mach = np.clip(mach, 0.0, 0.95)
    eta = np.clip(eta, 0.0, 0.4)
    altitude = np.clip(altitude, -300.0, 15_000.0)
    low, high = NZ_LIMITS_FLAPS_UP_G if flaps_deg == 0.0 else NZ_LIMITS_FLAPS_DOWN_G
    n = mach.size
    return {
        "alpha_stall_deg": np.broadcast_to(
            envelope.stall_alpha_deg(flaps_deg, mach, eta, shape=ice_shape), (n,)).astype(float),
        "stall_speed_mps": np.broadcast_to(
            envelope.stall_speed_mps(weight_lbf, flaps_deg, mach, eta, altitude, shape=ice_shape),
            (n,),
        ).astype(float),
        "max_operating_speed_mps": max_operating_speed_mps(flaps_deg, altitude),
        "nz_limit_max_g": np.full(n, high),
        "nz_limit_min_g": np.full(n, low),
    }


def climb_rate_mps(time_s: np.ndarray, altitude_m: np.ndarray) -> np.ndarray:
    """Rate of climb (m/s, positive up) from an altitude history (second-order differences)."""
    time_s, altitude_m = np.asarray(time_s, dtype=float), np.asarray(altitude_m, dtype=float)
    if time_s.size < 2:
        return np.zeros_like(altitude_m)
    return np.gradient(altitude_m, time_s)


def _hold_finite(values: np.ndarray, name: str) -> np.ndarray:
    finite = np.isfinite(values)
    if not finite.any():
        raise ValueError(f"channel {name!r} has no finite sample")
    index = np.maximum.accumulate(np.where(finite, np.arange(values.size), 0))
    first = int(np.argmax(finite))
    index[:first] = first
    return values[index]
