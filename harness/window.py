"""Flight safety window arithmetic: colour a time history, integrate the spectrum, compute R.

Seed paper section 5.1: each safety parameter's value at each instant takes a colour from its
break points (:mod:`harness.palette`); the integrated safety spectrum xi(t) is the most
dangerous colour over all parameters at that instant (paper Eq. 28); the fractions P_g, P_y,
P_r, P_b of the four colours over the forecast interval, weighted by the risk gains, give the
risk value R = P_b V_b + P_r V_r + P_y V_y + P_g V_g of one flight condition.

All functions here are pure functions on arrays; the envelope references that resolve the
break points come from :mod:`harness.window_refs`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from harness.palette import (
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
        Per-parameter shade codes ``(T,)`` (see :mod:`harness.palette`), in palette order.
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
        Reference quantities over the same instants (see :mod:`harness.window_refs`).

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
