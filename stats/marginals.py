"""Extreme-value marginals: six families, vectorised maximum-likelihood fits, cdf, pdf, quantiles.

All functions work on batches: a sample array of shape ``(..., n)`` is fitted along its last axis
and gives parameters of shape ``(..., k)``, so the parametric bootstrap refits hundreds of samples
in one call. The fitted variable is always oriented as a *maximum* (large = dangerous, see
``icerisk.stats.analysis``); the families and their parameters (in the order of ``PARAM_NAMES``) are

======================  =============================  =======================================
family                  parameters                     distribution function F(y)
======================  =============================  =======================================
``gev``                 ``xi``, ``mu``, ``sigma``      exp(-(1 + xi z)^(-1/xi)), z=(y-mu)/sigma
``normal``              ``mu``, ``sigma``              Phi(z)
``lognormal``           ``mu_log``, ``sigma_log``      Phi((log y - mu_log)/sigma_log), y > 0
``weibull``             ``shape``, ``scale``           1 - exp(-(y/scale)^shape), y > 0
``exponential``         ``scale``                      1 - exp(-y/scale), y > 0
``gumbel``              ``mu``, ``sigma``              exp(-exp(-z))  (EV type I of maxima)
======================  =============================  =======================================

``xi > 0`` is a heavy upper tail (Frechet type), ``xi < 0`` a bounded upper tail (Weibull type);
scipy's ``genextreme`` uses ``c = -xi``. ``mu``, ``sigma`` and ``scale`` are in the units of the
fitted variable; ``mu_log`` is in log-units, ``shape``, ``sigma_log`` and ``xi`` are dimensionless.
The three positive-support families have no location parameter (as in MATLAB's ``fitdist``).
"""

from __future__ import annotations

import numpy as np
from scipy import special

FAMILIES: tuple[str, ...] = ("gev", "normal", "lognormal", "weibull", "exponential", "gumbel")

PARAM_NAMES: dict[str, tuple[str, ...]] = {
    "gev": ("xi", "mu", "sigma"),
    "normal": ("mu", "sigma"),
    "lognormal": ("mu_log", "sigma_log"),
    "weibull": ("shape", "scale"),
    "exponential": ("scale",),
    "gumbel": ("mu", "sigma"),
}

#: Families defined only for a strictly positive variable.
POSITIVE_SUPPORT: frozenset[str] = frozenset({"lognormal", "weibull", "exponential"})

_XI_SMALL = 1e-6  # below this |xi| the GEV uses its series expansion about the Gumbel limit
_XI_MIN = -1.0  # the GEV likelihood is unbounded for xi <= -1
_BHHH_STEPS = 8  # GEV fit steps with the BHHH curvature before switching to the Hessian
#: A GEV start must have ``1 + xi z >= _T_MARGIN`` at every observation: a start on the support
#: boundary has unbounded scores and a rank-one BHHH matrix.
_T_MARGIN = 0.05


def check_family(family: str) -> str:
    """Return ``family`` if it is one of ``FAMILIES``, else raise ``ValueError`` naming them."""
    if family not in PARAM_NAMES:
        raise ValueError(f"unknown marginal family {family!r}; allowed: {', '.join(FAMILIES)}")
    return family


def n_params(family: str) -> int:
    """Number of fitted parameters of ``family``."""
    return len(PARAM_NAMES[check_family(family)])


def _split(params) -> list[np.ndarray]:
    p = np.asarray(params, dtype=float)
    return [p[..., j : j + 1] for j in range(p.shape[-1])]


# --------------------------------------------------------------------------- GEV core
def _gev_y(xi, z):
    """Return ``log1p(xi z)/xi`` (``z`` at xi = 0) and ``t = 1 + xi z``; NaN where t <= 0."""
    t = 1.0 + xi * z
    with np.errstate(invalid="ignore", divide="ignore"):
        small = np.abs(xi) < _XI_SMALL
        if np.any(small):
            safe_xi = np.where(small, 1.0, xi)
            y = np.where(small, z - 0.5 * xi * z * z, np.log1p(xi * z) / safe_xi)
        else:
            y = np.log1p(xi * z) / xi
    return np.where(t > 0, y, np.nan), t


def _gev_score(theta, x):
    """Per-observation log-density and score of the GEV in ``theta = (mu, log sigma, xi)``.

    Returns ``logpdf (B, n)``, ``score (B, n, 3)``, feasible mask ``(B,)`` (all t > 0, xi > -1).
    """
    mu, s, xi = theta[:, 0:1], theta[:, 1:2], theta[:, 2:3]
    sigma = np.exp(s)
    z = (x - mu) / sigma
    y, t = _gev_y(xi, z)
    feasible = np.all(t > 0, axis=-1) & (theta[:, 2] > _XI_MIN) & np.all(np.isfinite(theta), -1)
    score = np.empty(z.shape + (3,))
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        w = np.exp(-y)
        logpdf = -s - (1.0 + xi) * y - w
        inv_t = 1.0 / t
        z_t = z * inv_t
        score[..., 0] = ((1.0 + xi) - w) * inv_t / sigma
        score[..., 1] = z_t * (1.0 - w) - inv_t
        small = np.abs(xi) < _XI_SMALL
        if np.any(small):
            safe_xi = np.where(small, 1.0, xi)
            q = np.where(small, 0.5 * z * z - (2.0 / 3.0) * xi * z**3, (y - z_t) / safe_xi)
        else:
            q = (y - z_t) / xi
        score[..., 2] = (1.0 - w) * q - z_t
    return logpdf, score, feasible


def gev_lmoment_start(x) -> np.ndarray:
    """Hosking's (1985) L-moment estimates of the GEV, ``(..., 3)`` as ``(xi, mu, sigma)``.

    Parameters
    ----------
    x : array_like, shape (..., n)
        Samples of maxima.
    """
    xs = np.sort(np.asarray(x, dtype=float), axis=-1)
    n = xs.shape[-1]
    i = np.arange(n, dtype=float)
    b0 = xs.mean(axis=-1)
    b1 = (xs * (i / (n - 1))).mean(axis=-1)
    b2 = (xs * (i * (i - 1) / ((n - 1) * (n - 2)))).mean(axis=-1)
    l2 = 2.0 * b1 - b0
    l3 = 6.0 * b2 - 6.0 * b1 + b0
    t3 = l3 / l2
    c = 2.0 / (3.0 + t3) - np.log(2.0) / np.log(3.0)
    k = 7.8590 * c + 2.9554 * c * c  # Hosking's k = -xi
    k = np.clip(k, -0.95, 0.95)
    k_safe = np.where(np.abs(k) < 1e-6, 1e-6, k)
    g = special.gamma(1.0 + k_safe)
    sigma = l2 * k_safe / ((1.0 - 2.0 ** (-k_safe)) * g)
    mu = b0 - sigma * (1.0 - g) / k_safe
    return np.stack([-k, mu, sigma], axis=-1)


def _make_feasible(theta, x):
    """Shrink xi toward 0 until every observation is strictly inside the support.

    ``1 + xi z`` must be at least ``_T_MARGIN`` at every observation (at xi = 0 it is 1, so the
    shrinking always ends); a non-finite start is replaced by xi = 0 at the sample's moments.
    """
    theta = theta.copy()
    bad = ~np.all(np.isfinite(theta), axis=-1)
    if bad.any():
        sd = np.maximum(x[bad].std(-1), 1e-300)
        theta[bad] = np.stack([x[bad].mean(-1), np.log(sd), np.zeros(bad.sum())], -1)
    for _ in range(60):
        z = (x - theta[:, 0:1]) / np.exp(theta[:, 1:2])
        ok = np.all(1.0 + theta[:, 2:3] * z >= _T_MARGIN, axis=-1) & (theta[:, 2] > _XI_MIN)
        if ok.all():
            break
        theta[~ok, 2] *= 0.5
    return theta


def _solve(a, b):
    """Batched ``solve(a, b)``; a row whose matrix is singular or not finite gets NaN."""
    out = np.full(b.shape, np.nan)
    finite = np.all(np.isfinite(a), axis=(1, 2)) & np.all(np.isfinite(b), axis=(1, 2))
    idx = np.flatnonzero(finite)
    try:
        out[idx] = np.linalg.solve(a[idx], b[idx])
        return out
    except np.linalg.LinAlgError:  # one singular row aborts a batched solve
        pass
    s = np.linalg.svd(a[idx], compute_uv=False)  # batched, never raises
    idx = idx[s[:, -1] > 1e-14 * s[:, 0]]
    try:
        out[idx] = np.linalg.solve(a[idx], b[idx])
    except np.linalg.LinAlgError:  # numerically borderline rows: one at a time
        for i in idx:
            try:
                out[i] = np.linalg.solve(a[i], b[i])
            except np.linalg.LinAlgError:
                pass
    return out


def _curvature(theta, x, g, opg):
    """Negative Hessian of the log-likelihood where positive definite, else ``opg``."""
    h = 1e-6 * np.maximum(1.0, np.abs(theta))
    cols = []
    for j in range(3):
        shifted = theta.copy()
        shifted[:, j] += h[:, j]
        _, sj, _ = _gev_score(shifted, x)
        cols.append((sj.sum(axis=1) - g) / h[:, j : j + 1])
    neg_h = -np.stack(cols, axis=-1)
    neg_h = 0.5 * (neg_h + np.swapaxes(neg_h, 1, 2))
    finite = np.all(np.isfinite(neg_h), axis=(1, 2))
    safe = np.where(finite[:, None, None], neg_h, opg)
    # Sylvester's criterion: positive definite iff the leading principal minors are > 0
    minor2 = safe[:, 0, 0] * safe[:, 1, 1] - safe[:, 0, 1] * safe[:, 1, 0]
    definite = finite & (safe[:, 0, 0] > 0) & (minor2 > 0) & (np.linalg.det(safe) > 0)
    return np.where(definite[:, None, None], safe, opg)


def _gev_fit_theta(x, theta0, max_iter=200, tol=1e-9):
    """Levenberg-Marquardt ascent of the GEV log-likelihood, vectorised over rows of ``x``.

    The curvature is the outer product of the per-observation scores (BHHH, one score
    evaluation per step; it equals the Fisher information at the optimum of a well-specified
    model, so large samples from a warm start converge in a few steps). Rows still running after
    ``_BHHH_STEPS`` steps switch to the negative Hessian (forward differences of the analytic
    score) where it is positive definite, which converges quadratically on small samples.
    A step is kept only if it stays in the support and raises the likelihood; the damping
    ``lam`` falls after a success and rises after a failure (a singular system counts as a
    failure of that row alone, never of the batch).
    """
    theta = _make_feasible(theta0, x)
    lam = np.full(theta.shape[0], 1e-3)
    logpdf, score, _ = _gev_score(theta, x)
    ll = logpdf.sum(-1)
    active = np.ones(theta.shape[0], dtype=bool)
    for iteration in range(max_iter):
        if not active.any():
            break
        idx = np.flatnonzero(active)
        sc = score[idx]
        g = sc.sum(axis=1)
        curv = np.matmul(np.swapaxes(sc, 1, 2), sc)  # BHHH: sum of score outer products
        if iteration >= _BHHH_STEPS:
            curv = _curvature(theta[idx], x[idx], g, curv)
        diag = np.einsum("bii->bi", curv)
        a = curv + (lam[idx, None] * diag + 1e-12)[:, :, None] * np.eye(3)
        step = _solve(a, g[..., None])[..., 0]
        solved = np.all(np.isfinite(step), axis=-1)  # a singular system is a failed step
        cand = theta[idx] + np.where(solved[:, None], step, 0.0)
        lp_c, sc_c, ok = _gev_score(cand, x[idx])
        ll_c = np.where(ok & solved, lp_c.sum(-1), -np.inf)
        better = np.isfinite(ll_c) & (ll_c >= ll[idx])
        gain = np.where(better, ll_c - ll[idx], 0.0)
        acc = idx[better]
        theta[acc] = cand[better]
        ll[acc] = ll_c[better]
        score[acc] = sc_c[better]
        lam[acc] = np.maximum(lam[acc] / 10.0, 1e-9)
        lam[idx[~better]] *= 10.0
        # Newton decrement: converged when the predicted gain is negligible.
        newton = _solve(curv + 1e-12 * np.eye(3), g[..., None])[..., 0]
        decrement = np.einsum("bi,bi->b", g, newton)
        done = (better & (gain < tol * np.maximum(1.0, np.abs(ll[idx])))) | (decrement < 1e-10)
        done |= lam[idx] > 1e12
        active[idx[done]] = False
    return theta, ll


def _to_theta(params):
    p = np.asarray(params, dtype=float)
    return np.stack([p[..., 1], np.log(p[..., 2]), p[..., 0]], axis=-1)


def _from_theta(theta):
    return np.stack([theta[..., 2], theta[..., 0], np.exp(theta[..., 1])], axis=-1)


def fit_gev(x, start=None) -> np.ndarray:
    """Maximum-likelihood GEV fit of each row of ``x``; returns ``(..., 3)`` as ``(xi, mu, sigma)``.

    Parameters
    ----------
    x : array_like, shape (..., n)
        Samples of maxima.
    start : array_like, shape (3,) or (..., 3), optional
        A warm start ``(xi, mu, sigma)`` (e.g. the parameters a bootstrap sample was drawn
        from). Without it the fit runs from several starts -- Hosking's L-moment estimates,
        the Gumbel (xi = 0) fit, and xi = -0.2 / +0.2 with moment-matched mu, sigma -- and keeps
        the highest likelihood of each row.
    """
    x = np.asarray(x, dtype=float)
    lead = x.shape[:-1]
    xb = x.reshape(-1, x.shape[-1])
    if start is not None:
        st = np.broadcast_to(np.asarray(start, dtype=float), lead + (3,)).reshape(-1, 3)
        theta, _ = _gev_fit_theta(xb, _to_theta(st))
        return _from_theta(theta).reshape(lead + (3,))
    starts = [gev_lmoment_start(xb)]
    gum = fit_gumbel(xb)
    starts.append(np.stack([np.zeros(len(xb)), gum[:, 0], gum[:, 1]], -1))
    sd = xb.std(axis=-1)
    for xi0 in (-0.2, 0.2):
        g1 = special.gamma(1.0 - xi0)
        g2 = special.gamma(1.0 - 2.0 * xi0)
        sigma0 = sd * abs(xi0) / np.sqrt(g2 - g1 * g1)
        mu0 = xb.mean(-1) - sigma0 * (g1 - 1.0) / xi0
        starts.append(np.stack([np.full(len(xb), xi0), mu0, sigma0], -1))
    best_ll = np.full(len(xb), -np.inf)
    best = np.zeros((len(xb), 3))
    for st in starts:
        theta, ll = _gev_fit_theta(xb, _to_theta(st))
        take = ll > best_ll
        best[take] = _from_theta(theta)[take]
        best_ll[take] = ll[take]
    return best.reshape(lead + (3,))


# --------------------------------------------------------------------------- other fits
def fit_gumbel(x) -> np.ndarray:
    """Maximum-likelihood Gumbel (maxima) fit of each row; returns ``(..., 2)`` as ``(mu, sigma)``.

    Solves ``sigma = mean(y) - sum(y e^(-y/sigma)) / sum(e^(-y/sigma))`` by Newton's method.
    """
    x = np.asarray(x, dtype=float)
    m = x.mean(-1, keepdims=True)
    xc = x - m
    sigma = xc.std(-1, keepdims=True) * np.sqrt(6.0) / np.pi
    for _ in range(100):
        e = -xc / sigma
        w = np.exp(e - e.max(-1, keepdims=True))
        sw = w.sum(-1, keepdims=True)
        a = (xc * w).sum(-1, keepdims=True) / sw
        var_w = (xc * xc * w).sum(-1, keepdims=True) / sw - a * a
        f = sigma + a
        fp = 1.0 + var_w / (sigma * sigma)
        new = np.maximum(sigma - f / fp, 0.5 * sigma)
        converged = np.all(np.abs(new - sigma) <= 1e-12 * sigma)
        sigma = new
        if converged:
            break
    e = -xc / sigma
    emax = e.max(-1, keepdims=True)
    mu = m - sigma * (emax + np.log(np.exp(e - emax).mean(-1, keepdims=True)))
    return np.concatenate([mu, sigma], axis=-1)


def fit_weibull(x) -> np.ndarray:
    """Maximum-likelihood two-parameter Weibull fit; returns ``(..., 2)`` as ``(shape, scale)``.

    Solves the profile equation ``sum(y^k log y)/sum(y^k) - 1/k - mean(log y) = 0`` for the
    shape k by safeguarded Newton steps (the left side increases with k).
    """
    x = np.asarray(x, dtype=float)
    lx = np.log(x)
    lx = lx - lx.max(-1, keepdims=True)  # scale-free: the shape equation is scale invariant
    mlx = lx.mean(-1, keepdims=True)
    k = np.pi / (np.sqrt(6.0) * lx.std(-1, keepdims=True))
    for _ in range(100):
        w = np.exp(k * lx)
        sw = w.sum(-1, keepdims=True)
        a = (w * lx).sum(-1, keepdims=True) / sw
        b = (w * lx * lx).sum(-1, keepdims=True) / sw
        h = a - 1.0 / k - mlx
        hp = (b - a * a) + 1.0 / (k * k)
        new = np.clip(k - h / hp, 0.2 * k, 5.0 * k)
        converged = np.all(np.abs(new - k) <= 1e-12 * k)
        k = new
        if converged:
            break
    lxr = np.log(x)
    top = lxr.max(-1, keepdims=True)
    scale = np.exp(top + np.log(np.exp(k * (lxr - top)).mean(-1, keepdims=True)) / k)
    return np.concatenate([k, scale], axis=-1)


def fit_params(family: str, x, start=None) -> np.ndarray:
    """Maximum-likelihood parameters of ``family`` for each row of ``x``.

    Parameters
    ----------
    family : str
        One of ``FAMILIES``.
    x : array_like, shape (..., n)
        Samples (strictly positive for the families in ``POSITIVE_SUPPORT``).
    start : array_like, optional
        Warm start, used by the iterative GEV fit only.

    Returns
    -------
    numpy.ndarray, shape (..., k)
        Parameters in the order of ``PARAM_NAMES[family]``.
    """
    check_family(family)
    x = np.asarray(x, dtype=float)
    if family in POSITIVE_SUPPORT and np.any(x <= 0):
        raise ValueError(f"the {family} family needs strictly positive values")
    if family == "gev":
        return fit_gev(x, start)
    if family == "gumbel":
        return fit_gumbel(x)
    if family == "weibull":
        return fit_weibull(x)
    if family == "normal":
        return np.stack([x.mean(-1), x.std(-1)], axis=-1)
    if family == "lognormal":
        lx = np.log(x)
        return np.stack([lx.mean(-1), lx.std(-1)], axis=-1)
    return x.mean(-1)[..., None]  # exponential


# --------------------------------------------------------------------------- distribution
def cdf(family: str, params, x) -> np.ndarray:
    """Distribution function F(x) of a family.

    Parameters
    ----------
    family : str
        One of ``FAMILIES``.
    params : array_like, shape (k,) or (..., k)
        Parameters in the order of ``PARAM_NAMES[family]``; leading axes broadcast against
        those of ``x``.
    x : array_like, shape (n,) or (..., n)
        Values of the fitted variable (its units).

    Returns
    -------
    numpy.ndarray
        F(x) in [0, 1] (0 below and 1 above the support).
    """
    x = np.asarray(x, dtype=float)
    p = _split(params)
    if family == "gev":
        xi, mu, sigma = p
        y, t = _gev_y(xi, (x - mu) / sigma)
        with np.errstate(over="ignore"):
            inside = np.exp(-np.exp(-y))
        outside = np.where(xi > 0, 0.0, 1.0)  # below the lower / above the upper endpoint
        return np.where(t > 0, inside, outside)
    if family == "normal":
        return special.ndtr((x - p[0]) / p[1])
    if family == "gumbel":
        return np.exp(-np.exp(-(x - p[0]) / p[1]))
    with np.errstate(divide="ignore", invalid="ignore"):
        if family == "lognormal":
            return np.where(x > 0, special.ndtr((np.log(x) - p[0]) / p[1]), 0.0)
        if family == "weibull":
            return np.where(x > 0, -np.expm1(-((np.maximum(x, 0) / p[1]) ** p[0])), 0.0)
        if family == "exponential":
            return np.where(x > 0, -np.expm1(-x / p[0]), 0.0)
    raise ValueError(check_family(family))


def logpdf(family: str, params, x) -> np.ndarray:
    """Log-density of a family (``-inf`` outside the support).

    Parameters and broadcasting as in :func:`cdf`; the density is per unit of ``x``.
    """
    x = np.asarray(x, dtype=float)
    p = _split(params)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        if family == "gev":
            xi, mu, sigma = p
            y, _ = _gev_y(xi, (x - mu) / sigma)
            out = -np.log(sigma) - (1.0 + xi) * y - np.exp(-y)
            return np.where(np.isnan(y), -np.inf, out)
        if family == "normal":
            z = (x - p[0]) / p[1]
            return -0.5 * z * z - np.log(p[1]) - 0.5 * np.log(2.0 * np.pi)
        if family == "gumbel":
            z = (x - p[0]) / p[1]
            return -np.log(p[1]) - z - np.exp(-z)
        pos = (x >= 0) if family == "exponential" else (x > 0)
        xp = np.where(pos, x, 1.0)
        if family == "lognormal":
            z = (np.log(xp) - p[0]) / p[1]
            out = -0.5 * z * z - np.log(p[1] * xp) - 0.5 * np.log(2.0 * np.pi)
        elif family == "weibull":
            k, lam = p
            out = np.log(k / lam) + (k - 1.0) * np.log(xp / lam) - (xp / lam) ** k
        elif family == "exponential":
            out = -np.log(p[0]) - xp / p[0]
        else:
            raise ValueError(check_family(family))
        return np.where(pos, out, -np.inf)


def ppf(family: str, params, u) -> np.ndarray:
    """Quantile function, the inverse of :func:`cdf`.

    Parameters
    ----------
    family : str
        One of ``FAMILIES``.
    params : array_like, shape (k,) or (..., k)
        Parameters, broadcast as in :func:`cdf`.
    u : array_like
        Probabilities in (0, 1).

    Returns
    -------
    numpy.ndarray
        Quantiles in the units of the fitted variable.
    """
    u = np.asarray(u, dtype=float)
    p = _split(params)
    if family == "gev":
        xi, mu, sigma = p
        a = -np.log(-np.log(u))  # Gumbel reduced variate
        small = np.abs(xi) < _XI_SMALL
        safe = np.where(small, 1.0, xi)
        red = np.where(small, a + 0.5 * xi * a * a, np.expm1(xi * a) / safe)
        return mu + sigma * red
    if family == "normal":
        return p[0] + p[1] * special.ndtri(u)
    if family == "gumbel":
        return p[0] - p[1] * np.log(-np.log(u))
    if family == "lognormal":
        return np.exp(p[0] + p[1] * special.ndtri(u))
    if family == "weibull":
        return p[1] * (-np.log1p(-u)) ** (1.0 / p[0])
    if family == "exponential":
        return -p[0] * np.log1p(-u)
    raise ValueError(check_family(family))


def sample(family: str, params, size: int, rng: np.random.Generator, n_rep: int | None = None):
    """Random sample of a fitted family by inversion of the cdf.

    Parameters
    ----------
    family : str
        One of ``FAMILIES``.
    params : array_like, shape (k,)
        Parameters in the order of ``PARAM_NAMES[family]``.
    size : int
        Values per sample.
    rng : numpy.random.Generator
        Source of the uniforms (no global random state).
    n_rep : int, optional
        Number of independent samples; the result is then ``(n_rep, size)``.

    Returns
    -------
    numpy.ndarray
        Shape ``(size,)`` or ``(n_rep, size)``.
    """
    shape = (size,) if n_rep is None else (n_rep, size)
    u = rng.random(shape)
    u = np.clip(u, 1e-300, 1.0 - 1e-16)
    return ppf(family, np.asarray(params, dtype=float), u)


def loglik(family: str, params, x) -> np.ndarray:
    """Log-likelihood of each row of ``x`` under ``params``."""
    return logpdf(family, params, x).sum(axis=-1)


def params_dict(family: str, params) -> dict[str, float]:
    """Name the parameters of a single fit: ``{"xi": ..., "mu": ..., "sigma": ...}``."""
    return {k: float(v) for k, v in zip(PARAM_NAMES[check_family(family)], params, strict=True)}
