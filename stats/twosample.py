"""Two-sample credibility of an extreme sample (seed paper Fig. 7): QQ data, K-S and A-D tests.

The paper compares 3000 simulated extremes with 300 piloted tests; here a campaign can be compared
with another backend's campaign or with a user's CSV of test data.
"""

from __future__ import annotations

import numpy as np
from scipy import stats as sps

from icerisk.stats.describe import validate_sample

#: Permutations behind the two-sample Anderson-Darling p-value (resolution 1/(n + 1)).
AD_PERMUTATIONS = 199


def qq_points(a, b, n_points: int | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Matching empirical quantiles of two samples for a QQ plot.

    Parameters
    ----------
    a, b : array_like
        The two samples, in the same units.
    n_points : int, optional
        Number of plotting positions; the smaller sample size by default.

    Returns
    -------
    tuple of numpy.ndarray
        ``(probabilities, quantiles_a, quantiles_b)`` at the Hazen positions ``(i - 0.5) / m``.
    """
    a, b = np.asarray(a, float), np.asarray(b, float)
    m = int(n_points or min(a.size, b.size))
    prob = (np.arange(1, m + 1) - 0.5) / m
    return prob, np.quantile(a, prob), np.quantile(b, prob)


def compare(a, b, name: str, seed=None) -> dict:
    """Two-sample K-S and Anderson-Darling tests that ``a`` and ``b`` share one distribution.

    Parameters
    ----------
    a, b : array_like
        The reference sample (e.g. simulation) and the other sample (e.g. test data).
    name : str
        Column name, for error messages and the record.
    seed : int or numpy.random.SeedSequence, optional
        Seed of the A-D permutation p-value.

    Returns
    -------
    dict
        ``variable``, ``n_a``, ``n_b``, ``ks``, ``ks_p`` (exact or asymptotic, scipy),
        ``ad``, ``ad_p`` (permutation p-value, ``AD_PERMUTATIONS`` permutations), and the QQ
        points ``qq_prob``, ``qq_a``, ``qq_b`` (lists).
    """
    a = validate_sample(a, name, "first sample")
    b = validate_sample(b, name, "second sample")
    ks = sps.ks_2samp(a, b)
    rng = np.random.default_rng(seed)
    permutation = sps.PermutationMethod(n_resamples=AD_PERMUTATIONS, random_state=rng)
    ad = sps.anderson_ksamp([a, b], variant="midrank", method=permutation)
    prob, qa, qb = qq_points(a, b)
    return {
        "variable": name, "n_a": int(a.size), "n_b": int(b.size),
        "ks": float(ks.statistic), "ks_p": float(ks.pvalue),
        "ad": float(ad.statistic), "ad_p": float(ad.pvalue),
        "ad_permutations": AD_PERMUTATIONS,
        "qq_prob": prob.tolist(), "qq_a": qa.tolist(), "qq_b": qb.tolist(),
    }
