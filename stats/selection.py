"""Model selection repeated on bootstrap resamples, so that risk intervals carry its uncertainty.

The analysis picks the marginal family of each oriented variable and the copula by AIC. A
bootstrap that keeps those choices fixed ignores that another sample would often have picked
another family (a GEV with ``xi = +0.1`` read as a Gumbel halves a tail probability), and its
intervals undercover. Here each resample makes the choice again, with the same criterion:

* marginals (:func:`select_marginals`): every applicable family is refitted to every resample
  (vectorised over resamples; the GEV warm-started at its full-sample fit) and each resample
  keeps its own lowest-AIC family;
* copula (:func:`select_copula`): the distinct models whose sign of dependence agrees with the
  resample's Kendall tau (:func:`sign_compatible_models`) are fitted and the lowest AIC kept. A
  model of the opposite sign ends at its independence bound and never beats Frank or Gaussian,
  which cover independence, so leaving it out changes no choice.
"""

from __future__ import annotations

import numpy as np
from scipy import stats as sps

from icerisk.stats import copulas, marginals

#: Families with one sign of dependence at rotation 0 (their rotations 90 and 270 are negative).
_ONE_SIGNED = tuple(f for f in copulas.FAMILIES if f not in copulas.RADIALLY_SYMMETRIC)


def select_marginals(xb, families, limit: float, gev_start=None) -> tuple[np.ndarray, ...]:
    """Refit every family to every row of ``xb`` and keep each row's lowest-AIC family.

    Parameters
    ----------
    xb : array_like, shape (B, n)
        Resamples of one oriented variable (maxima), one per row.
    families : sequence of str
        Candidate families (those applicable to the full sample).
    limit : float
        Critical value of the oriented variable at which the cdf is returned.
    gev_start : array_like, shape (3,), optional
        Warm start ``(xi, mu, sigma)`` of the GEV refits (the full-sample fit).

    Returns
    -------
    tuple of numpy.ndarray
        ``(f_limit, pick, failed)``: the selected cdf at ``limit`` per row (NaN where every
        fit failed), the index into ``families`` of each row's choice, and the failed mask.
    """
    xb = np.asarray(xb, dtype=float)
    rows = np.arange(xb.shape[0])
    aic = np.full((len(families), xb.shape[0]), np.inf)
    f_lim = np.full((len(families), xb.shape[0]), np.nan)
    for j, family in enumerate(families):
        with np.errstate(all="ignore"):
            p = marginals.fit_params(family, xb, start=gev_start if family == "gev" else None)
            ll = marginals.loglik(family, p, xb)
            f = marginals.cdf(family, p, np.full((xb.shape[0], 1), limit))[:, 0]
        ok = np.isfinite(ll) & np.all(np.isfinite(p), axis=-1) & np.isfinite(f)
        aic[j, ok] = 2.0 * marginals.n_params(family) - 2.0 * ll[ok]
        f_lim[j, ok] = f[ok]
    pick = np.argmin(aic, axis=0)
    failed = ~np.isfinite(aic[pick, rows])
    out = f_lim[pick, rows]
    out[failed] = np.nan
    return out, pick, failed


def sign_compatible_models(tau: float) -> list[tuple[str, int]]:
    """Distinct copula models able to follow a Kendall tau's sign (Gaussian and Frank always)."""
    rotations = (0, 180) if tau >= 0 else (90, 270)
    return ([(f, 0) for f in copulas.FAMILIES if f in copulas.RADIALLY_SYMMETRIC]
            + [(f, r) for f in _ONE_SIGNED for r in rotations])


def select_copula(u, v, starts: dict | None = None) -> copulas.CopulaFit:
    """Lowest-AIC copula among :func:`sign_compatible_models` of the pseudo-observations.

    Parameters
    ----------
    u, v : array_like, shape (n,)
        Pseudo-observations of one resample.
    starts : dict, optional
        Warm starts ``{(family, rotation): theta}`` (the full-sample fits); a model without
        one starts at the inversion of the resample's Kendall tau.

    Returns
    -------
    icerisk.stats.copulas.CopulaFit
        The selected fit (no chi-square test: only ``theta`` is needed on a resample).
    """
    tau = float(sps.kendalltau(u, v).statistic)
    starts = starts or {}
    best = None
    for family, rotation in sign_compatible_models(tau):
        start = starts.get((family, rotation))
        if start is None:
            start = copulas.theta_from_tau(family, -tau if rotation in (90, 270) else tau)
        fit = copulas.fit(u, v, family, rotation, start=start, gof=False)
        if best is None or fit.aic < best.aic - copulas.AIC_TIE:
            best = fit
    return best
