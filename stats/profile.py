"""Profile-likelihood interval of a GEV exceedance probability ``p = P(Y > threshold)``.

The GEV nests the Gumbel (``xi = 0``) and the bounded Weibull-type tails (``xi < 0``), so its
interval for ``p`` carries the uncertainty of the tail shape that a family picked by AIC hides.
The GEV is re-parametrised by ``(xi, sigma, p)``: with ``L = -ln(1 - p)``,

    mu = threshold - sigma (L^-xi - 1) / xi        (mu = threshold + sigma ln L at xi = 0),

and the profile log-likelihood ``l_p(p) = max over (xi, sigma) of l(xi, mu(p), sigma)`` gives the
interval ``{p : 2 (l_max - l_p(p)) <= chi2_1(confidence)}`` (Coles 2001, section 2.6.6). The
bounds are found on ``ln p`` (lower) and ``logit p`` (upper) by bracketing and Brent's method.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import optimize
from scipy import stats as sps

from icerisk.stats import marginals

#: Least GEV shape of the profile (the likelihood is unbounded below xi = -1).
XI_MIN = -1.0
#: Steps (in ln p below the estimate, and in logit p above it) tried to bracket each bound.
BRACKET_STEPS = (0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0)


def _mu(xi: float, sigma: float, p: float, threshold: float) -> float:
    log_l = math.log(-math.log1p(-p))
    if abs(xi) < 1e-8:
        return threshold + sigma * log_l
    return threshold - sigma * math.expm1(-xi * log_l) / xi


def _negloglik(t, p: float, y: np.ndarray, threshold: float) -> float:
    xi, sigma = float(t[0]), math.exp(float(t[1]))
    if xi <= XI_MIN:
        return 1e300
    mu = _mu(xi, sigma, p, threshold)
    value = float(marginals.loglik("gev", np.array([xi, mu, sigma]), y))
    return -value if math.isfinite(value) else 1e300


def profile_loglik(p: float, y, threshold: float = 1.0, starts=()) -> tuple[float, np.ndarray]:
    """``(l_p(p), (xi, ln sigma) at the maximum)`` of the GEV with ``P(Y > threshold) = p``.

    Nelder-Mead from each start ``(xi, ln sigma)``; the best is kept.
    """
    y = np.asarray(y, dtype=float)
    best = None
    for start in starts:
        r = optimize.minimize(_negloglik, np.asarray(start, dtype=float),
                              args=(p, y, threshold), method="Nelder-Mead",
                              options={"xatol": 1e-7, "fatol": 1e-7, "maxiter": 2000})
        if best is None or r.fun < best.fun:
            best = r
    return -float(best.fun), np.asarray(best.x)


def gev_exceedance_interval(y, threshold: float = 1.0, confidence: float = 0.95
                            ) -> tuple[float, float, float] | None:
    """``(p_hat, low, high)``: the GEV estimate of ``P(Y > threshold)`` and its profile interval.

    Parameters
    ----------
    y : array_like
        The sample (oriented so that large is unsafe).
    threshold : float, optional
        The limit.
    confidence : float, optional
        Level of the interval.

    Returns
    -------
    tuple of float or None
        None when the GEV fit gives ``p_hat`` of 0 or 1 (no finite ``ln p`` to profile) or a
        bound cannot be located; a bound that the data cannot reject anywhere is 0 (lower) or
        1 (upper), the conservative reading.
    """
    y = np.asarray(y, dtype=float)
    theta = marginals.fit_gev(y)
    p_hat = float(1.0 - marginals.cdf("gev", theta, [threshold])[0])
    if not 1e-300 < p_hat < 1.0 - 1e-12:
        return None
    l_max = float(marginals.loglik("gev", theta, y))
    crit = float(sps.chi2.ppf(confidence, 1))
    start = np.array([theta[0], math.log(theta[2])])
    state = {"start": start}

    def excess(p: float) -> float:
        value, at = profile_loglik(p, y, threshold, (start, state["start"]))
        state["start"] = at
        return 2.0 * (l_max - value) - crit

    def bound(to_p, t_hat: float, direction: float):
        previous = t_hat
        state["start"] = start
        for step in BRACKET_STEPS:
            t = t_hat + direction * step
            p = to_p(t)
            if not 0.0 < p < 1.0:
                return None
            if excess(p) > 0.0:
                root = optimize.brentq(lambda s: excess(to_p(s)), previous, t, xtol=1e-6)
                return to_p(root)
            previous = t
        return None

    try:
        low = bound(math.exp, math.log(p_hat), -1.0)
        high = bound(lambda t: 1.0 / (1.0 + math.exp(-t)), math.log(p_hat / (1.0 - p_hat)), 1.0)
    except (ValueError, OverflowError, FloatingPointError):
        return None
    return p_hat, (0.0 if low is None else low), (1.0 if high is None else high)
