"""Input checks and descriptive statistics of extreme samples (seed paper Table 1).

Every public entry point of ``stats`` validates its samples here first, so bad input is
reported with the name of the offending column before any fitting starts.
"""

from __future__ import annotations

import numpy as np
from scipy import stats as sps

#: Smallest sample the extreme-value fits and goodness-of-fit tests accept.
MIN_SAMPLES = 30


#: Physical range of each extreme column: ``(low, high, low_inclusive, units)``; ``high`` is
#: inclusive. 400 m/s is above any airspeed of a subsonic transport (Mach 1.2 at sea level);
#: an angle of attack is an angle, within +-180 deg; a stall angle of attack is positive and
#: below 90 deg.
EXTREME_RANGES: dict[str, tuple[float, float, bool, str]] = {
    "v_min_mps": (0.0, 400.0, False, "m/s"),
    "alpha_max_deg": (-180.0, 180.0, True, "deg"),
    "v_c_mps": (0.0, 400.0, False, "m/s"),
    "alpha_c_deg": (0.0, 90.0, False, "deg"),
}

#: Columns every source of extremes must hold.
REQUIRED_EXTREMES: tuple[str, ...] = ("v_min_mps", "alpha_max_deg")


class SampleError(ValueError):
    """A sample is unusable (NaN, too short, constant, missing); the message names the column."""


def validate_extremes(columns, source: str = "input", rows=None, row_name: str = "row") -> None:
    """Refuse a value missing or outside its physical range, naming its row and column.

    Parameters
    ----------
    columns : mapping of str to array_like
        Columns of run extremes by name (``EXTREME_RANGES``; other names are not checked).
        ``v_min_mps`` and ``alpha_max_deg`` are required.
    source : str, optional
        Where the values come from (a file name), used in error messages.
    rows : sequence, optional
        Label of each row in messages (file line numbers, run indices); 1, 2, ... by default.
    row_name : str, optional
        What a row is called in messages (``"row"``, ``"line"``, ``"ok run"``).

    Raises
    ------
    SampleError
        For a missing required column, a value that is not a finite number (NaN), or one
        outside its range, with the first offending row, the column and the allowed range.
    """
    for name in REQUIRED_EXTREMES:
        if name not in columns or columns[name] is None:
            raise SampleError(f"{source}: column '{name}' is missing")
    for name, (lo, hi, lo_incl, units) in EXTREME_RANGES.items():
        if name not in columns or columns[name] is None:
            continue
        arr = np.asarray(columns[name], dtype=float).ravel()
        labels = rows if rows is not None else range(1, arr.size + 1)
        with np.errstate(invalid="ignore"):
            inside = (arr >= lo if lo_incl else arr > lo) & (arr <= hi)
        bad = np.flatnonzero(~inside)
        if bad.size == 0:
            continue
        i = int(bad[0])
        value = float(arr[i])
        what = ("is not a number (missing or NaN)" if np.isnan(value)
                else f"value {value:g} is outside its physical range")
        raise SampleError(
            f"{source}: {row_name} {labels[i]}, column '{name}': {what}; '{name}' must be "
            f"{'>=' if lo_incl else '>'} {lo:g} and <= {hi:g} ({units}) in every row "
            f"({bad.size} row(s) fail)")


def validate_sample(x, name: str, source: str = "input") -> np.ndarray:
    """Return ``x`` as a 1-D float array after checking it is usable.

    Parameters
    ----------
    x : array_like
        The sample (one value per run).
    name : str
        Column name used in error messages, e.g. ``"v_min_mps"``.
    source : str, optional
        Where the sample comes from (a file name), used in error messages.

    Returns
    -------
    numpy.ndarray
        The sample as ``float64``, shape ``(n,)``.

    Raises
    ------
    SampleError
        If the sample is not 1-D, holds non-finite values, has fewer than
        ``MIN_SAMPLES`` values, or is constant.
    """
    if x is None:
        raise SampleError(f"{source}: column '{name}' is missing")
    arr = np.asarray(x, dtype=float)
    if arr.ndim != 1:
        raise SampleError(f"{source}: column '{name}' must be 1-D, got shape {arr.shape}")
    bad = ~np.isfinite(arr)
    if bad.any():
        first = int(np.flatnonzero(bad)[0])
        raise SampleError(
            f"{source}: column '{name}' has {int(bad.sum())} non-finite value(s) "
            f"(first at row {first}); all values must be finite numbers"
        )
    if arr.size < MIN_SAMPLES:
        raise SampleError(
            f"{source}: column '{name}' has {arr.size} value(s); at least {MIN_SAMPLES} are needed"
        )
    if np.ptp(arr) == 0.0:
        raise SampleError(
            f"{source}: column '{name}' is constant ({arr[0]!r}); a fit needs a spread of values"
        )
    return arr


def describe(x, name: str = "x") -> dict:
    """Median, variance, skewness and Pearson kurtosis of one extreme sample.

    Parameters
    ----------
    x : array_like
        The sample, in its own units.
    name : str, optional
        Column name (for error messages).

    Returns
    -------
    dict
        ``n``; ``mean``, ``median`` (units of ``x``); ``variance`` (units squared, ``ddof=1``);
        ``std``; ``skewness`` (bias-corrected sample skewness, 0 for a normal law);
        ``kurtosis`` (bias-corrected Pearson kurtosis, 3 for a normal law, > 3 heavy tails);
        ``min``, ``max``.
    """
    arr = validate_sample(x, name)
    return {
        "n": int(arr.size),
        "mean": float(np.mean(arr)),
        "median": float(np.median(arr)),
        "variance": float(np.var(arr, ddof=1)),
        "std": float(np.std(arr, ddof=1)),
        "skewness": float(sps.skew(arr, bias=False)),
        "kurtosis": float(sps.kurtosis(arr, fisher=False, bias=False)),
        "min": float(np.min(arr)),
        "max": float(np.max(arr)),
    }
