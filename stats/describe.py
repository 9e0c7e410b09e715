"""Input checks and descriptive statistics of extreme samples (seed paper Table 1).

Every public entry point of ``stats`` validates its samples here first, so bad input is
reported with the name of the offending column before any fitting starts.
"""

from __future__ import annotations

import numpy as np
from scipy import stats as sps

#: Smallest sample the extreme-value fits and goodness-of-fit tests accept.
MIN_SAMPLES = 30


class SampleError(ValueError):
    """A sample is unusable (NaN, too short, constant, missing); the message names the column."""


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
