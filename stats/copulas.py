"""Bivariate one-parameter copulas with rotations: densities, fits, goodness of fit, ranking.

Families (parameter ``theta`` and its admissible range, see ``THETA_BOUNDS``):

========== =================================================== ==========================
family     C(u, v) at rotation 0                               Kendall tau
========== =================================================== ==========================
gaussian   Phi2(Phi^-1(u), Phi^-1(v); rho = theta)             2/pi asin(theta)
frank      -1/theta log(1 + (e^-theta u - 1)(e^-theta v - 1)    1 - 4/theta (1 - D1(theta))
           / (e^-theta - 1))
clayton    (u^-theta + v^-theta - 1)^(-1/theta)                 theta / (theta + 2)
gumbel     exp(-((-log u)^theta + (-log v)^theta)^(1/theta))    1 - 1/theta
joe        1 - (a + b - a b)^(1/theta), a = (1-u)^theta,        1 + 4/theta^2 int_0^1
           b = (1-v)^theta                                      t log t (1-t)^(2/theta-2) dt
========== =================================================== ==========================

``D1`` is the Debye function ``D1(x) = 1/x int_0^x t / (e^t - 1) dt``.  Gaussian and Frank
cover both signs of dependence; Clayton, Gumbel and Joe only positive dependence, with a lower
tail (Clayton) or an upper tail (Gumbel, Joe).

Rotation convention (angles in degrees, as in R's VineCopula).  If ``(U, V)`` has the
rotation-0 copula ``C``, the rotated copula is the law of

* 0:   ``(U, V)``;          ``C0(u, v) = C(u, v)``
* 90:  ``(1 - U, V)``;      ``C90(u, v) = v - C(1 - u, v)``
* 180: ``(1 - U, 1 - V)``;  ``C180(u, v) = u + v - 1 + C(1 - u, 1 - v)`` (survival copula)
* 270: ``(U, 1 - V)``;      ``C270(u, v) = u - C(u, 1 - v)``

so the densities are ``c(1-u, v)``, ``c(1-u, 1-v)`` and ``c(u, 1-v)``, Kendall's tau changes
sign at 90 and 270, and a lower tail at (0, 0) moves to (1, 0) at 90, to (1, 1) at 180 and to
(0, 1) at 270.  Rotations of the radially symmetric Gaussian and Frank copulas add no new model
(180 equals 0, 270 equals 90, and 90 equals 0 with ``-theta``).  ``fit_all`` fits and ranks
every rotation all the same (equivalents tie); ``fit_distinct`` fits each distinct model once
(``DISTINCT_MODELS``: the symmetric families at rotation 0 only, which covers both signs of
dependence), which is what the analysis reports.

Fits maximise the log-likelihood of pseudo-observations ``ranks / (n + 1)`` (canonical
maximum likelihood) with a bounded Brent search around the Kendall-tau inversion.
Every density is evaluated in logs with expressions free of cancellation; inputs are clipped to
``[CLIP, 1 - CLIP]``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from scipy import integrate, optimize, special
from scipy import stats as sps

FAMILIES: tuple[str, ...] = ("gaussian", "frank", "clayton", "gumbel", "joe")
ROTATIONS: tuple[int, ...] = (0, 90, 180, 270)

#: Admissible ``theta`` of each family (closed interval used by the optimiser).  The upper ends
#: correspond to Kendall's tau of about 0.96-0.99, beyond any sample this project meets.
THETA_BOUNDS: dict[str, tuple[float, float]] = {
    "gaussian": (-0.9999, 0.9999),
    "frank": (-100.0, 100.0),
    "clayton": (1e-6, 100.0),
    "gumbel": (1.0, 100.0),
    "joe": (1.0, 100.0),
}

#: Families whose copula is radially symmetric: their rotations are reparametrisations.
RADIALLY_SYMMETRIC: frozenset[str] = frozenset({"gaussian", "frank"})

#: Each distinct (family, rotation) model once: rotation 0 of the radially symmetric families
#: (theta of either sign), every rotation of the others.
DISTINCT_MODELS: tuple[tuple[str, int], ...] = tuple(
    (f, r) for f in FAMILIES for r in ROTATIONS if f not in RADIALLY_SYMMETRIC or r == 0)

#: Fewest pairs a fit accepts.
MIN_PAIRS = 30

#: Arguments of the copula functions are clipped to ``[CLIP, 1 - CLIP]``.
CLIP = 1e-12

#: Smallest expected count of a cell of the chi-square test (cells are merged to reach it).
MIN_EXPECTED = 5.0

#: Two AIC values closer than this are a tie in the ranking (the optimiser's resolution).
AIC_TIE = 1e-4


class CopulaInputError(ValueError):
    """Bad input to a copula function; the message names the argument and the allowed range."""


# --------------------------------------------------------------------------- input checks


def _check_family(family: str) -> str:
    if family not in FAMILIES:
        raise CopulaInputError(
            f"icerisk.stats.copulas: family {family!r} is unknown; allowed: {', '.join(FAMILIES)}"
        )
    return family


def _check_rotation(rotation) -> int:
    if isinstance(rotation, bool) or rotation not in ROTATIONS:
        raise CopulaInputError(
            f"icerisk.stats.copulas: rotation {rotation!r} is not allowed; "
            f"allowed (degrees): {', '.join(map(str, ROTATIONS))}"
        )
    return int(rotation)


def _check_theta(family: str, theta) -> float:
    lo, hi = THETA_BOUNDS[family]
    value = float(theta)
    if not (lo <= value <= hi):
        raise CopulaInputError(
            f"icerisk.stats.copulas: theta of the {family} copula is {value!r}; allowed range "
            f"[{lo}, {hi}]"
        )
    return value


def _check_unit(x, name: str, *, closed: bool) -> np.ndarray:
    arr = np.asarray(x, dtype=float)
    bad = ~np.isfinite(arr)
    if bad.any():
        first = int(np.flatnonzero(bad.ravel())[0])
        raise CopulaInputError(
            f"icerisk.stats.copulas: argument '{name}' holds {int(bad.sum())} non-finite value(s) "
            f"(first at flat index {first}); values must be finite numbers in "
            f"{'[0, 1]' if closed else '(0, 1)'}"
        )
    outside = (arr < 0.0) | (arr > 1.0) if closed else (arr <= 0.0) | (arr >= 1.0)
    if outside.any():
        first = int(np.flatnonzero(outside.ravel())[0])
        raise CopulaInputError(
            f"icerisk.stats.copulas: argument '{name}' holds {int(outside.sum())} value(s) outside "
            f"{'[0, 1]' if closed else 'the open interval (0, 1)'} (first at flat index "
            f"{first}: {arr.ravel()[first]!r})"
            + ("" if closed else "; pass pseudo-observations ranks / (n + 1)")
        )
    return arr


def _check_pairs(u, v) -> tuple[np.ndarray, np.ndarray]:
    """Validate a sample of pseudo-observations for a fit."""
    u_arr = _check_unit(u, "u", closed=False)
    v_arr = _check_unit(v, "v", closed=False)
    for name, arr in (("u", u_arr), ("v", v_arr)):
        if arr.ndim != 1:
            raise CopulaInputError(
                f"icerisk.stats.copulas: argument '{name}' must be 1-D, got shape {arr.shape}"
            )
    if u_arr.size != v_arr.size:
        raise CopulaInputError(
            f"icerisk.stats.copulas: 'u' and 'v' must have the same length, got {u_arr.size} "
            f"and {v_arr.size}"
        )
    if u_arr.size < MIN_PAIRS:
        raise CopulaInputError(
            f"icerisk.stats.copulas: {u_arr.size} pairs given; a copula fit needs at least "
            f"{MIN_PAIRS}"
        )
    for name, arr in (("u", u_arr), ("v", v_arr)):
        if np.ptp(arr) == 0.0:
            raise CopulaInputError(
                f"icerisk.stats.copulas: argument '{name}' is constant ({arr[0]!r}); "
                "a copula fit needs a spread of values"
            )
    return u_arr, v_arr


# --------------------------------------------------------------------------- Gaussian


def _gaussian_logpdf(u, v, rho):
    x, y = special.ndtri(u), special.ndtri(v)
    one_m_r2 = (1.0 - rho) * (1.0 + rho)
    return -0.5 * np.log(one_m_r2) - (rho * rho * (x * x + y * y) - 2.0 * rho * x * y) / (
        2.0 * one_m_r2
    )


def _bivariate_normal_cdf(h, k, rho):
    """P(X <= h, Y <= k) of a standard bivariate normal, by Owen's T function."""
    h, k = np.broadcast_arrays(np.asarray(h, float), np.asarray(k, float))
    r = math.sqrt((1.0 - rho) * (1.0 + rho))
    h_zero, k_zero = h == 0.0, k == 0.0
    h_safe = np.where(h_zero, 1.0, h)
    k_safe = np.where(k_zero, 1.0, k)
    t_h = np.where(h_zero, 0.0, special.owens_t(h, (k - rho * h) / (h_safe * r)))
    t_k = np.where(k_zero, 0.0, special.owens_t(k, (h - rho * k) / (k_safe * r)))
    # Owen (1956): beta = 1/2 when h k < 0; the T(0, +-inf) = +-1/4 limits of a zero
    # argument are folded into beta = 1/4.
    beta = np.where(h * k < 0.0, 0.5, 0.0)
    beta = np.where(h_zero ^ k_zero, 0.25, beta)
    out = 0.5 * (special.ndtr(h) + special.ndtr(k)) - t_h - t_k - beta
    both_zero = h_zero & k_zero
    return np.where(both_zero, 0.25 + math.asin(rho) / (2.0 * math.pi), out)


def _gaussian_cdf(u, v, rho):
    return np.clip(_bivariate_normal_cdf(special.ndtri(u), special.ndtri(v), rho), 0.0, 1.0)


def _gaussian_sample(n, rho, rng):
    z = rng.standard_normal((n, 2))
    w = rho * z[:, 0] + math.sqrt((1.0 - rho) * (1.0 + rho)) * z[:, 1]
    return special.ndtr(z[:, 0]), special.ndtr(w)


def _gaussian_tau(rho):
    return 2.0 / math.pi * math.asin(rho)


def _gaussian_tau_inverse(tau):
    return math.sin(math.pi * tau / 2.0)


# --------------------------------------------------------------------------- Frank
# Frank satisfies c(u, v; theta) = c(1 - u, v; -theta).  Every function below evaluates the
# negative-parameter form, a = |theta|, in which no term cancels.


def _frank_logpdf(u, v, theta):
    if theta == 0.0:
        return np.zeros(np.broadcast(u, v).shape)
    a = abs(theta)
    uu = 1.0 - u if theta > 0.0 else u
    denom = np.expm1(a * uu) * np.expm1(a * v) + math.expm1(a)
    return math.log(a) + math.log(math.expm1(a)) + a * (uu + v) - 2.0 * np.log(denom)


def _frank_cdf_negative(u, v, a):
    """C(u, v; -a) for a > 0."""
    return np.log1p(np.expm1(a * u) * np.expm1(a * v) / math.expm1(a)) / a


def _frank_cdf(u, v, theta):
    if theta == 0.0:
        return u * v
    if theta < 0.0:
        return _frank_cdf_negative(u, v, -theta)
    return np.clip(u - _frank_cdf_negative(u, 1.0 - v, theta), 0.0, 1.0)


def _frank_sample(n, theta, rng):
    u, w = rng.random(n), rng.random(n)
    if theta == 0.0:
        return u, w
    a = abs(theta)
    # Inverse of the conditional cdf dC/du of C(.; -a), written without cancellation.
    y = w * math.expm1(a) / (np.exp(a * u) * (1.0 - w) + w)
    v = np.log1p(y) / a
    return u, (1.0 - v if theta > 0.0 else v)


def _debye1(x):
    """Debye function D1(x) for x > 0."""
    value, _ = integrate.quad(lambda t: t / math.expm1(t) if t > 0.0 else 1.0, 0.0, x,
                              epsabs=0.0, epsrel=1e-13, limit=200)
    return value / x


def _frank_tau(theta):
    a = abs(theta)
    if a < 1e-2:
        # Series 1 - 4/a (1 - D1(a)) = a/9 - a^3/900 + O(a^5); the closed form cancels here.
        tau = a / 9.0 - a**3 / 900.0
    else:
        tau = 1.0 - 4.0 / a * (1.0 - _debye1(a))
    return math.copysign(tau, theta)


# --------------------------------------------------------------------------- Clayton


def _clayton_log_sum(u, v, theta):
    """log(u^-theta + v^-theta - 1) without overflow or cancellation."""
    a = -theta * np.log(u)
    b = -theta * np.log(v)
    big, small = np.maximum(a, b), np.minimum(a, b)
    return big + np.log1p(np.expm1(small - big) - np.expm1(-big))


def _clayton_logpdf(u, v, theta):
    log_sum = _clayton_log_sum(u, v, theta)
    return (math.log1p(theta) - (1.0 + theta) * (np.log(u) + np.log(v))
            - (2.0 + 1.0 / theta) * log_sum)


def _clayton_cdf(u, v, theta):
    return np.exp(-_clayton_log_sum(u, v, theta) / theta)


def _clayton_sample(n, theta, rng):
    u, w = _open_uniform(rng, n), _open_uniform(rng, n)
    # Inverse of dC/du: v = ((w^(-theta/(1+theta)) - 1) u^-theta + 1)^(-1/theta), in logs.
    t = np.expm1(-theta / (1.0 + theta) * np.log(w)) * np.exp(-theta * np.log(u))
    return u, np.exp(-np.log1p(t) / theta)


# --------------------------------------------------------------------------- Gumbel


def _gumbel_parts(u, v, theta):
    x, y = -np.log(u), -np.log(v)
    log_s = np.logaddexp(theta * np.log(x), theta * np.log(y))  # log(x^theta + y^theta)
    return x, y, log_s, np.exp(log_s / theta)


def _gumbel_logpdf(u, v, theta):
    x, y, log_s, a = _gumbel_parts(u, v, theta)
    return (-a + x + y + (theta - 1.0) * (np.log(x) + np.log(y))
            + (1.0 - 2.0 * theta) / theta * log_s + np.log(a + theta - 1.0))


def _gumbel_cdf(u, v, theta):
    return np.exp(-_gumbel_parts(u, v, theta)[3])


def _gumbel_log_h(u, v, theta):
    """log dC/du, the conditional cdf of V given U = u."""
    x, _, log_s, a = _gumbel_parts(u, v, theta)
    return -a + x + (theta - 1.0) * np.log(x) + (1.0 / theta - 1.0) * log_s


# --------------------------------------------------------------------------- Joe


def _joe_parts(u, v, theta):
    """log(1-u), log(1-v), 1 - (1-v)^theta and log S, S = a + b - a b."""
    lu, lv = np.log1p(-u), np.log1p(-v)
    la, lb = theta * lu, theta * lv  # log a, log b
    one_m_a, one_m_b = -np.expm1(la), -np.expm1(lb)
    # S = a + b (1 - a) = 1 - (1 - a)(1 - b): the first form for small S, the second near 1.
    prod = one_m_a * one_m_b
    log_s = np.where(prod < 0.5, np.log1p(-np.minimum(prod, 0.5)),
                     np.logaddexp(la, lb + np.log(one_m_a)))
    return lu, lv, one_m_b, log_s


def _joe_logpdf(u, v, theta):
    lu, lv, _, log_s = _joe_parts(u, v, theta)
    return ((1.0 / theta - 2.0) * log_s + (theta - 1.0) * (lu + lv)
            + np.log(theta - 1.0 + np.exp(log_s)))


def _joe_cdf(u, v, theta):
    return -np.expm1(_joe_parts(u, v, theta)[3] / theta)


def _joe_log_h(u, v, theta):
    """log dC/du, the conditional cdf of V given U = u."""
    lu, _, one_m_b, log_s = _joe_parts(u, v, theta)
    return (theta - 1.0) * lu + np.log(one_m_b) + (1.0 / theta - 1.0) * log_s


def _joe_tau(theta):
    if theta == 1.0:
        return 0.0
    # int_0^1 t log t (1-t)^(2/theta-2) dt = -int_0^1 g(t) (1-t)^(2/theta-1) dt with the
    # smooth g(t) = -t log t / (1 - t); the algebraic weight takes the endpoint singularity.
    def g(t):
        return 1.0 if t >= 1.0 else (-t * math.log(t) / (1.0 - t) if t > 0.0 else 0.0)

    value, _ = integrate.quad(g, 0.0, 1.0, weight="alg", wvar=(0.0, 2.0 / theta - 1.0),
                              epsabs=0.0, epsrel=1e-12, limit=200)
    return 1.0 - 4.0 / theta**2 * value


# --------------------------------------------------------------------------- sampling helpers


def _open_uniform(rng, n):
    return np.clip(rng.random(n), CLIP, 1.0 - CLIP)


def _conditional_inversion(log_h: Callable, n: int, theta: float, rng) -> tuple:
    """Sample by inverting the conditional cdf h(v | u) = dC/du with vectorised bisection."""
    u, log_w = _open_uniform(rng, n), np.log(_open_uniform(rng, n))
    lo, hi = np.zeros(n), np.ones(n)
    for _ in range(56):  # 2^-56 < 1.5e-17: below the spacing of doubles near 1
        mid = 0.5 * (lo + hi)
        below = log_h(u, np.clip(mid, CLIP, 1.0 - CLIP), theta) < log_w
        lo = np.where(below, mid, lo)
        hi = np.where(below, hi, mid)
    return u, 0.5 * (lo + hi)


# --------------------------------------------------------------------------- registry


@dataclass(frozen=True)
class _Family:
    logpdf: Callable
    cdf: Callable
    sample: Callable
    tau: Callable
    tau_inverse: Callable | None  # closed form; None: numerical inversion of ``tau``


_REGISTRY: dict[str, _Family] = {
    "gaussian": _Family(_gaussian_logpdf, _gaussian_cdf, _gaussian_sample, _gaussian_tau,
                        _gaussian_tau_inverse),
    "frank": _Family(_frank_logpdf, _frank_cdf, _frank_sample, _frank_tau, None),
    "clayton": _Family(_clayton_logpdf, _clayton_cdf, _clayton_sample,
                       lambda t: t / (t + 2.0), lambda tau: 2.0 * tau / (1.0 - tau)),
    "gumbel": _Family(_gumbel_logpdf, _gumbel_cdf,
                      lambda n, t, rng: _conditional_inversion(_gumbel_log_h, n, t, rng),
                      lambda t: 1.0 - 1.0 / t, lambda tau: 1.0 / (1.0 - tau)),
    "joe": _Family(_joe_logpdf, _joe_cdf,
                   lambda n, t, rng: _conditional_inversion(_joe_log_h, n, t, rng),
                   _joe_tau, None),
}


def _base_tau_range(family: str) -> tuple[float, float]:
    lo, hi = THETA_BOUNDS[family]
    tau = _REGISTRY[family].tau
    return tau(lo), tau(hi)


def theta_from_tau(family: str, tau: float) -> float:
    """Parameter of the rotation-0 copula with a given Kendall's tau.

    Parameters
    ----------
    family : str
        One of ``FAMILIES``.
    tau : float
        Kendall's tau in [-1, 1].  Values outside the family's range (for example a negative
        tau for Clayton, Gumbel or Joe) give the nearest bound of ``THETA_BOUNDS``.

    Returns
    -------
    float
        ``theta`` within ``THETA_BOUNDS[family]``.
    """
    _check_family(family)
    tau = float(tau)
    if not -1.0 <= tau <= 1.0:
        raise CopulaInputError(f"icerisk.stats.copulas: tau is {tau!r}; allowed range [-1, 1]")
    lo, hi = THETA_BOUNDS[family]
    tau_lo, tau_hi = _base_tau_range(family)
    if tau <= tau_lo:
        return lo
    if tau >= tau_hi:
        return hi
    fam = _REGISTRY[family]
    if fam.tau_inverse is not None:
        return float(np.clip(fam.tau_inverse(tau), lo, hi))
    return optimize.brentq(lambda t: fam.tau(t) - tau, lo, hi, xtol=1e-12, rtol=1e-12)


# --------------------------------------------------------------------------- rotations


def _to_base(u, v, rotation):
    """Points at which the rotation-0 density is evaluated for a rotated copula."""
    if rotation == 90:
        return 1.0 - u, v
    if rotation == 180:
        return 1.0 - u, 1.0 - v
    if rotation == 270:
        return u, 1.0 - v
    return u, v


def _rotated_cdf(base_cdf: Callable, u, v, rotation):
    if rotation == 90:
        return v - base_cdf(1.0 - u, v)
    if rotation == 180:
        return u + v - 1.0 + base_cdf(1.0 - u, 1.0 - v)
    if rotation == 270:
        return u - base_cdf(u, 1.0 - v)
    return base_cdf(u, v)


# --------------------------------------------------------------------------- public classes


@dataclass(frozen=True)
class Copula:
    """A bivariate copula of one of ``FAMILIES``, rotated by ``rotation`` degrees.

    Parameters
    ----------
    family : str
        ``'gaussian'``, ``'frank'``, ``'clayton'``, ``'gumbel'`` or ``'joe'``.
    rotation : int
        0, 90, 180 or 270 (degrees); convention in the module docstring.
    theta : float
        Parameter of the rotation-0 family, within ``THETA_BOUNDS[family]``.
    """

    family: str
    rotation: int
    theta: float

    def __post_init__(self):
        _check_family(self.family)
        object.__setattr__(self, "rotation", _check_rotation(self.rotation))
        object.__setattr__(self, "theta", _check_theta(self.family, self.theta))

    def _args(self, u, v):
        u_arr = np.clip(_check_unit(u, "u", closed=True), CLIP, 1.0 - CLIP)
        v_arr = np.clip(_check_unit(v, "v", closed=True), CLIP, 1.0 - CLIP)
        return np.broadcast_arrays(u_arr, v_arr)

    def logpdf(self, u, v) -> np.ndarray:
        """Log density at ``(u, v)`` (arrays broadcast; values in [0, 1], clipped to ``CLIP``)."""
        u_arr, v_arr = self._args(u, v)
        bu, bv = _to_base(u_arr, v_arr, self.rotation)
        return _REGISTRY[self.family].logpdf(bu, bv, self.theta)

    def pdf(self, u, v) -> np.ndarray:
        """Density c(u, v) (arrays broadcast; values in [0, 1], clipped to ``CLIP``)."""
        return np.exp(self.logpdf(u, v))

    def cdf(self, u, v) -> np.ndarray:
        """Distribution function C(u, v) = P(U <= u, V <= v) (arrays broadcast, in [0, 1])."""
        u_raw, v_raw = np.broadcast_arrays(_check_unit(u, "u", closed=True),
                                           _check_unit(v, "v", closed=True))
        u_arr, v_arr = np.clip(u_raw, CLIP, 1.0 - CLIP), np.clip(v_raw, CLIP, 1.0 - CLIP)
        base = _REGISTRY[self.family].cdf
        out = _rotated_cdf(lambda a, b: base(a, b, self.theta), u_arr, v_arr, self.rotation)
        # Frechet-Hoeffding bounds absorb rounding of the rotated forms; on the edges of the
        # square C(u, 0) = C(0, v) = 0, C(u, 1) = u and C(1, v) = v hold exactly.
        out = np.clip(out, np.maximum(u_arr + v_arr - 1.0, 0.0), np.minimum(u_arr, v_arr))
        out = np.where(u_raw == 1.0, v_raw, np.where(v_raw == 1.0, u_raw, out))
        return np.where((u_raw == 0.0) | (v_raw == 0.0), 0.0, out)

    def sample(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """Draw ``n`` pairs.

        Parameters
        ----------
        n : int
            Number of pairs, at least 1.
        rng : numpy.random.Generator
            Source of randomness (no global state is used).

        Returns
        -------
        numpy.ndarray
            Shape ``(n, 2)``: columns ``u`` and ``v``, uniform margins, values in
            ``[CLIP, 1 - CLIP]``.
        """
        if not isinstance(rng, np.random.Generator):
            raise CopulaInputError(
                f"icerisk.stats.copulas: argument 'rng' must be a numpy.random.Generator, got "
                f"{type(rng).__name__}"
            )
        if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
            raise CopulaInputError(
                f"icerisk.stats.copulas: argument 'n' must be an integer >= 1, got {n!r}"
            )
        u, v = _REGISTRY[self.family].sample(int(n), self.theta, rng)
        if self.rotation in (90, 180):
            u = 1.0 - u
        if self.rotation in (180, 270):
            v = 1.0 - v
        return np.clip(np.column_stack([u, v]), CLIP, 1.0 - CLIP)

    def kendall_tau(self) -> float:
        """Kendall's tau of the rotated copula (closed form; sign flips at 90 and 270)."""
        tau = _REGISTRY[self.family].tau(self.theta)
        return -tau if self.rotation in (90, 270) else tau


@dataclass(frozen=True)
class CopulaFit(Copula):
    """A copula fitted to pseudo-observations, with its goodness of fit and rank.

    Attributes
    ----------
    family, rotation, theta
        The fitted copula (see ``Copula``).
    loglik : float
        Maximised log-likelihood of the pseudo-observations.
    aic, bic : float
        ``2 - 2 loglik`` and ``log(n) - 2 loglik`` (one parameter).
    chi2 : float
        Pearson statistic on the cells of the pseudo-observations (see ``chi_square_gof``).
    p : float
        Its p-value; NaN when the merged grid leaves no degree of freedom (``chi2``, ``p``
        and ``dof`` are NaN after ``fit(..., gof=False)``).
    rank : int
        1 for the best model of a ``fit_all`` call; 0 for a single ``fit``.
    n : int
        Number of pairs.
    dof : float
        Effective degrees of freedom of the chi-square test (see ``chi_square_gof``).
    at_bound : bool
        True if ``theta`` ended on a bound of ``THETA_BOUNDS`` (typically a rotation whose sign
        of dependence is opposite to the sample's, or a sample at independence for Gumbel/Joe).
    """

    loglik: float
    aic: float
    bic: float
    chi2: float
    p: float
    rank: int
    n: int
    dof: float
    at_bound: bool

    def to_dict(self) -> dict:
        """The JSON record: family, rotation, theta, loglik, aic, bic, chi2, p, rank, at_bound."""
        return {
            "family": self.family,
            "rotation": self.rotation,
            "theta": float(self.theta),
            "loglik": float(self.loglik),
            "aic": float(self.aic),
            "bic": float(self.bic),
            "chi2": None if math.isnan(self.chi2) else float(self.chi2),
            "p": None if math.isnan(self.p) else float(self.p),
            "rank": int(self.rank),
            "at_bound": bool(self.at_bound),
        }


# --------------------------------------------------------------------------- public functions


def pseudo_observations(x) -> np.ndarray:
    """Column-wise ranks divided by ``n + 1``.

    Parameters
    ----------
    x : array_like
        Shape ``(n,)`` or ``(n, d)``, finite values in any units.  Ties get their average rank.

    Returns
    -------
    numpy.ndarray
        Same shape as ``x``, values in (0, 1).
    """
    arr = np.asarray(x, dtype=float)
    if arr.ndim not in (1, 2) or arr.shape[0] == 0:
        raise CopulaInputError(
            f"icerisk.stats.copulas: argument 'x' must have shape (n,) or (n, d) with n >= 1, "
            f"got {arr.shape}"
        )
    bad = ~np.isfinite(arr)
    if bad.any():
        row = int(np.argwhere(bad)[0][0])
        raise CopulaInputError(
            f"icerisk.stats.copulas: argument 'x' holds {int(bad.sum())} non-finite value(s) "
            f"(first in row {row}); values must be finite numbers"
        )
    return sps.rankdata(arr, axis=0) / (arr.shape[0] + 1.0)


def grid_size(n: int) -> int:
    """Cells per axis of the chi-square grid: ``clip(floor(sqrt(n / 10)), 3, 10)``.

    With ``k`` cells per axis an independent sample puts ``n / k^2 >= 10`` pairs in each cell.
    """
    return int(np.clip(math.floor(math.sqrt(n / 10.0)), 3, 10))


def _merge_cells(expected: np.ndarray) -> np.ndarray:
    """Group labels of a k x k grid such that every group's expected count >= MIN_EXPECTED.

    Repeatedly joins the group with the smallest expected count to its edge-adjacent group
    with the smallest expected count.
    """
    k = expected.shape[0]
    labels = np.arange(k * k).reshape(k, k)
    while True:
        ids, inverse = np.unique(labels, return_inverse=True)
        totals = np.bincount(inverse.ravel(), weights=expected.ravel())
        if ids.size == 1 or totals.min() >= MIN_EXPECTED:
            return labels
        small = ids[int(np.argmin(totals))]
        mask = labels == small
        ring = np.zeros_like(mask)
        ring[1:, :] |= mask[:-1, :]
        ring[:-1, :] |= mask[1:, :]
        ring[:, 1:] |= mask[:, :-1]
        ring[:, :-1] |= mask[:, 1:]
        neighbours = np.unique(labels[ring & ~mask])
        partner = neighbours[int(np.argmin(totals[np.searchsorted(ids, neighbours)]))]
        labels[labels == partner] = small


def _cell_probabilities(copula: Copula, k: int) -> np.ndarray:
    """Rectangle probabilities of the k x k grid with edges i / k, shape (k, k)."""
    edges = np.arange(k + 1) / k
    grid = np.empty((k + 1, k + 1))
    grid[0, :], grid[:, 0] = 0.0, 0.0
    grid[k, :], grid[:, k] = edges, edges
    inner = edges[1:-1]
    grid[1:k, 1:k] = copula.cdf(inner[:, None], inner[None, :])
    return np.clip(grid[1:, 1:] - grid[:-1, 1:] - grid[1:, :-1] + grid[:-1, :-1], 0.0, None)


def _rank_cell_operator(copula: Copula, k: int) -> np.ndarray:
    """Linear map from C-Brownian-bridge cell increments to empirical-copula cell increments.

    The empirical copula process of rank-based data tends to ``G(x, y) = B(x, y) -
    C_u(x, y) B(x, 1) - C_v(x, y) B(1, y)`` with ``B`` a C-Brownian bridge (Fermanian,
    Radulovic and Wegkamp, 2004).  At the grid corners ``G`` is linear in the bridge's cell
    increments ``W`` (covariance ``diag(prob) - prob prob^T``); differencing the corners gives
    the cell increments of ``G`` as ``A W``.  Returns ``A``, shape ``(k^2, k^2)``, cells in
    row-major order (u index first).
    """
    inner = np.arange(1, k) / k
    step = 1e-6
    x, y = inner[:, None], inner[None, :]
    c_u = (copula.cdf(x + step, y) - copula.cdf(x - step, y)) / (2.0 * step)
    c_v = (copula.cdf(x, y + step) - copula.cdf(x, y - step)) / (2.0 * step)
    cell_i, cell_j = np.divmod(np.arange(k * k), k)
    before_i = cell_i[None, :] < np.arange(1, k)[:, None]  # (corner r, cell): i < r
    before_j = cell_j[None, :] < np.arange(1, k)[:, None]
    corners = np.zeros((k + 1, k + 1, k * k))  # G at boundary corners is 0 (fixed margins)
    corners[1:k, 1:k] = (
        (before_i[:, None, :] & before_j[None, :, :])
        - c_u[:, :, None] * before_i[:, None, :]
        - c_v[:, :, None] * before_j[None, :, :]
    )
    a = corners[1:, 1:] - corners[:-1, 1:] - corners[1:, :-1] + corners[:-1, :-1]
    return a.reshape(k * k, k * k)


def _theta_derivative(copula: Copula, k: int) -> np.ndarray:
    """d prob / d theta of the grid cells (central difference, one-sided at a bound)."""
    lo, hi = THETA_BOUNDS[copula.family]
    step = 1e-5 * max(1.0, abs(copula.theta))
    t_lo, t_hi = max(lo, copula.theta - step), min(hi, copula.theta + step)
    p_lo = _cell_probabilities(Copula(copula.family, copula.rotation, t_lo), k)
    p_hi = _cell_probabilities(Copula(copula.family, copula.rotation, t_hi), k)
    return ((p_hi - p_lo) / (t_hi - t_lo)).ravel()


def chi_square_gof(u, v, copula: Copula, k: int | None = None) -> tuple[float, float, float]:
    """Pearson chi-square test of a fitted copula on a k x k grid of pseudo-observations.

    The unit square is cut into ``k x k`` equiprobable cells (edges ``i / k``); the expected
    count of a cell is ``n`` times its rectangle probability under ``copula``.  Cells are
    merged (``_merge_cells``) until each expected count is at least ``MIN_EXPECTED``.

    For rank-based pseudo-observations the statistic is not chi-square with ``cells - 2``
    degrees of freedom: the margins are fixed by the ranks and the cell counts inherit the
    covariance of the empirical copula process (``_rank_cell_operator``).  Its asymptotic law
    is ``sum_j lambda_j chi2_1``, ``lambda_j`` the eigenvalues of that covariance scaled by
    the expected frequencies, after projecting out the direction of the fitted parameter
    (``d prob / d theta``), which removes one degree of freedom as a minimum-chi-square fit
    would.  The p-value is the Satterthwaite approximation ``a chi2_b`` with the mean and
    variance of that law, ``a = sum lambda^2 / sum lambda`` and ``b = (sum lambda)^2 /
    sum lambda^2`` (computed from traces).  Without dependence and merging, ``lambda`` is 1
    on ``(k - 1)^2 - 1`` directions, the contingency-table value.  The p-value is calibrated
    from a few hundred pairs up; below about 200 pairs (3 x 3 grid, merged cells) it rejects
    a true model about twice as often as nominal (docs/copulas.md).

    Parameters
    ----------
    u, v : array_like
        Rank-based pseudo-observations in (0, 1), same length.
    copula : Copula
        The model fitted to ``u, v``.
    k : int, optional
        Cells per axis (default ``grid_size(n)``), at least 2.

    Returns
    -------
    tuple of (float, float, float)
        Statistic, p-value, effective degrees of freedom ``b``.  The p-value is NaN when
        ``b`` is below 0.5 (too few merged cells to test anything).
    """
    u_arr, v_arr = _check_pairs(u, v)
    n = u_arr.size
    k = grid_size(n) if k is None else int(k)
    if k < 2:
        raise CopulaInputError(f"icerisk.stats.copulas: grid size k is {k}; allowed k >= 2")
    prob = _cell_probabilities(copula, k)
    iu = np.minimum((u_arr * k).astype(int), k - 1)
    iv = np.minimum((v_arr * k).astype(int), k - 1)
    observed = np.zeros((k, k))
    np.add.at(observed, (iu, iv), 1.0)

    labels = _merge_cells(n * prob)
    ids, inverse = np.unique(labels, return_inverse=True)
    inverse = inverse.ravel()
    obs_g = np.bincount(inverse, weights=observed.ravel())
    prob_g = np.bincount(inverse, weights=prob.ravel())
    stat = float(np.sum((obs_g - n * prob_g) ** 2 / (n * prob_g)))

    # Covariance of the scaled group deviations, written with elementwise numpy only: BLAS
    # threads spinning between tiny calls slow a loaded 2-core machine tenfold.
    group_op = np.zeros((ids.size, k * k))
    np.add.at(group_op, inverse, _rank_cell_operator(copula, k))
    p_cells = prob.ravel()
    mean_part = (group_op * p_cells).sum(axis=1)
    scale = 1.0 / np.sqrt(prob_g)
    cov = np.einsum("ic,jc->ij", group_op * p_cells, group_op) - np.outer(mean_part, mean_part)
    cov *= np.outer(scale, scale)
    q = scale * np.bincount(inverse, weights=_theta_derivative(copula, k))
    if q @ q > 0.0:  # project out the fitted parameter's direction
        q /= math.sqrt(q @ q)
        cq = (cov * q).sum(axis=1)
        cov = cov - np.outer(q, cq) - np.outer(cq, q) + (q @ cq) * np.outer(q, q)
    trace, trace_sq = float(np.trace(cov)), float(np.sum(cov * cov))
    if trace <= 0.0:
        return stat, math.nan, 0.0
    a = trace_sq / trace  # Satterthwaite: a chi2_b with the law's mean and variance
    dof = trace * trace / trace_sq
    p = float(sps.chi2.sf(stat / a, dof)) if dof >= 0.5 else math.nan
    return stat, p, dof

def fit(u, v, family: str, rotation: int = 0, *, start: float | None = None,
        gof: bool = True) -> CopulaFit:
    """Maximum-likelihood fit of one copula family and rotation to pseudo-observations.

    Parameters
    ----------
    u, v : array_like
        Pseudo-observations (``pseudo_observations``), 1-D, same length >= ``MIN_PAIRS``,
        values in the open interval (0, 1).
    family : str
        One of ``FAMILIES``.
    rotation : int, optional
        0, 90, 180 or 270 degrees.
    start : float, optional
        Starting ``theta`` (within ``THETA_BOUNDS[family]``).  Default: the inversion of the
        sample's Kendall tau (sign changed at 90 and 270), clipped to the bounds.  Pass it when
        refitting many resamples to skip the tau computation.
    gof : bool, optional
        Run the chi-square test (default).  ``False`` leaves ``chi2``, ``p`` and ``dof`` NaN
        and halves the time of a refit (bootstrap resamples need only ``theta``).

    Returns
    -------
    CopulaFit
        With ``rank = 0`` (rankings are made by ``fit_all``).

    Raises
    ------
    CopulaInputError
        For NaN, values outside (0, 1), unequal lengths, fewer than ``MIN_PAIRS`` pairs, a
        constant argument, an unknown family or rotation, or a start outside the bounds.
    """
    u_arr, v_arr = _check_pairs(u, v)
    _check_family(family)
    rotation = _check_rotation(rotation)
    if start is None:
        tau = sps.kendalltau(u_arr, v_arr).statistic
        start = theta_from_tau(family, -tau if rotation in (90, 270) else tau)
    else:
        start = _check_theta(family, start)
    return _fit_checked(u_arr, v_arr, family, rotation, start, gof=bool(gof))


# Monotone maps of theta to a bounded, roughly Kendall-tau-like scale z (and back), in which the
# likelihood is searched: a bracket of fixed width in z suits every family and parameter.
_Z_SCALE: dict[str, tuple[Callable, Callable]] = {
    "gaussian": (lambda t: t, lambda z: z),
    "frank": (lambda t: t / (abs(t) + 9.0), lambda z: 9.0 * z / (1.0 - abs(z))),
    "clayton": (lambda t: t / (t + 2.0), lambda z: 2.0 * z / (1.0 - z)),
    "gumbel": (lambda t: 1.0 - 1.0 / t, lambda z: 1.0 / (1.0 - z)),
    "joe": (lambda t: 1.0 - 1.0 / t, lambda z: 1.0 / (1.0 - z)),
}

#: Half-width of the first search bracket around the start, on the z scale.
_BRACKET = 0.15


def _maximise(negloglik: Callable, family: str, start: float) -> float:
    """Bounded Brent search for the theta minimising ``negloglik``.

    The search starts on ``z(start) +- _BRACKET`` and is repeated on the whole admissible
    range if the optimum lands on an inner end of that bracket.  Pure Python/numpy (no BLAS).
    """
    lo, hi = THETA_BOUNDS[family]
    to_z, from_z = _Z_SCALE[family]
    z_lo, z_hi = to_z(lo), to_z(hi)

    def objective(z):
        return negloglik(float(np.clip(from_z(z), lo, hi)))

    z0 = to_z(start)
    brackets = [(max(z_lo, z0 - _BRACKET), min(z_hi, z0 + _BRACKET)), (z_lo, z_hi)]
    for b_lo, b_hi in brackets:
        res = optimize.minimize_scalar(objective, bounds=(b_lo, b_hi), method="bounded",
                                       options={"xatol": 1e-9})
        z = float(res.x)
        inner_end = (b_lo > z_lo and z - b_lo < 1e-6) or (b_hi < z_hi and b_hi - z < 1e-6)
        if not inner_end:
            break
    theta = float(np.clip(from_z(z), lo, hi))
    # Brent never evaluates the bracket ends: take a bound if it is at least as good.
    for bound in (lo, hi):
        if negloglik(bound) <= negloglik(theta):
            theta = bound
    return theta


def _fit_checked(u, v, family, rotation, start, *, gof=True) -> CopulaFit:
    lo, hi = THETA_BOUNDS[family]
    bu, bv = _to_base(np.clip(u, CLIP, 1.0 - CLIP), np.clip(v, CLIP, 1.0 - CLIP), rotation)
    logpdf = _REGISTRY[family].logpdf

    def negloglik(theta):
        value = -float(np.sum(logpdf(bu, bv, theta)))
        return value if math.isfinite(value) else 1e300

    theta = _maximise(negloglik, family, start)
    loglik = -negloglik(theta)
    n = u.size
    model = Copula(family, rotation, theta)
    chi2, p, dof = chi_square_gof(u, v, model) if gof else (math.nan, math.nan, math.nan)
    return CopulaFit(family=family, rotation=rotation, theta=theta, loglik=loglik,
                     aic=2.0 - 2.0 * loglik, bic=math.log(n) - 2.0 * loglik, chi2=chi2, p=p,
                     rank=0, n=n, dof=dof,
                     at_bound=bool(min(theta - lo, hi - theta) <= 1e-6 * (hi - lo)))


def fit_all(u, v, families: Sequence[str] = FAMILIES,
            rotations: Sequence[int] = ROTATIONS) -> list[CopulaFit]:
    """Fit every family at every rotation and rank the fits by AIC.

    Parameters
    ----------
    u, v : array_like
        Pseudo-observations, as for ``fit``.
    families : sequence of str, optional
        Subset of ``FAMILIES`` (default all), without repeats.
    rotations : sequence of int, optional
        Subset of ``ROTATIONS`` (default all), without repeats.

    Returns
    -------
    list of CopulaFit
        Sorted best first, ``rank`` 1, 2, ...  All families have one parameter, so AIC, BIC
        and likelihood give the same order.  AIC values within ``AIC_TIE`` of the first of a
        run of near-equal values are a tie, broken by the order of ``families`` and then of
        ``rotations`` (so the equivalent Gaussian/Frank rotations rank 0 before 90 before
        180 before 270).  Rotations that cannot follow the sample's sign of dependence end
        with ``theta`` on a bound (``at_bound``) at about independence and rank low.
    """
    u_arr, v_arr = _check_pairs(u, v)
    families = [_check_family(f) for f in families]
    rotations = [_check_rotation(r) for r in rotations]
    for name, items in (("families", families), ("rotations", rotations)):
        if not items or len(set(items)) != len(items):
            raise CopulaInputError(
                f"icerisk.stats.copulas: argument '{name}' must be non-empty without repeats, got "
                f"{items!r}"
            )
    return _fit_and_rank(u_arr, v_arr, [(f, r) for f in families for r in rotations])


def fit_distinct(u, v, models: Sequence[tuple[str, int]] = DISTINCT_MODELS) -> list[CopulaFit]:
    """Fit each distinct copula model once and rank the fits by AIC.

    Parameters
    ----------
    u, v : array_like
        Pseudo-observations, as for ``fit``.
    models : sequence of (str, int), optional
        ``(family, rotation)`` pairs, without repeats; ``DISTINCT_MODELS`` by default (14
        models: Gaussian and Frank at rotation 0, which take theta of either sign, and
        Clayton, Gumbel and Joe at every rotation).

    Returns
    -------
    list of CopulaFit
        Sorted best first, ranked as in ``fit_all`` (ties broken by the order of ``models``).
    """
    u_arr, v_arr = _check_pairs(u, v)
    models = [(_check_family(f), _check_rotation(r)) for f, r in models]
    if not models or len(set(models)) != len(models):
        raise CopulaInputError(
            "icerisk.stats.copulas: argument 'models' must be non-empty without repeats, got "
            f"{models!r}"
        )
    return _fit_and_rank(u_arr, v_arr, models)


def _fit_and_rank(u_arr, v_arr, models) -> list[CopulaFit]:
    tau = sps.kendalltau(u_arr, v_arr).statistic
    fits = []
    for family, rotation in models:
        start = theta_from_tau(family, -tau if rotation in (90, 270) else tau)
        fits.append(_fit_checked(u_arr, v_arr, family, rotation, start))
    order = sorted(range(len(fits)), key=lambda i: fits[i].aic)
    ranked, i = [], 0
    while i < len(order):
        j = i
        while j < len(order) and fits[order[j]].aic - fits[order[i]].aic <= AIC_TIE:
            j += 1
        ranked.extend(sorted(order[i:j]))  # fits were built in the order of ``models``
        i = j
    return [dataclasses.replace(fits[idx], rank=r) for r, idx in enumerate(ranked, start=1)]


def chi_square_bootstrap_p(u, v, fitted: CopulaFit, n_boot: int,
                           rng: np.random.Generator) -> float:
    """Parametric-bootstrap p-value of the chi-square statistic, valid for small samples.

    Each replicate draws ``n`` pairs from ``fitted``, turns them into pseudo-observations,
    refits the same family and rotation (started at ``fitted.theta``) and recomputes the
    statistic on the same grid.  The asymptotic p-value of ``chi_square_gof`` is liberal below
    about 200 pairs; this one is exact up to Monte-Carlo error (about
    ``sqrt(p (1 - p) / n_boot)``).

    Parameters
    ----------
    u, v : array_like
        The pseudo-observations ``fitted`` was fitted to.
    fitted : CopulaFit
        The fit under test (its ``chi2`` is the observed statistic).
    n_boot : int
        Number of replicates, at least 1 (19 gives the coarsest test at 5 %).
    rng : numpy.random.Generator
        Source of randomness.

    Returns
    -------
    float
        ``(1 + #{replicate statistic >= observed}) / (n_boot + 1)``.
    """
    u_arr, v_arr = _check_pairs(u, v)
    if not isinstance(fitted, CopulaFit) or math.isnan(fitted.chi2) or fitted.n != u_arr.size:
        raise CopulaInputError(
            "icerisk.stats.copulas: argument 'fitted' must be the CopulaFit of these u, v with its "
            "chi-square statistic (fit(..., gof=True))"
        )
    if isinstance(n_boot, bool) or not isinstance(n_boot, int | np.integer) or n_boot < 1:
        raise CopulaInputError(
            f"icerisk.stats.copulas: argument 'n_boot' must be an integer >= 1, got {n_boot!r}"
        )
    exceed = 0
    for _ in range(int(n_boot)):
        x = pseudo_observations(fitted.sample(u_arr.size, rng))
        replicate = _fit_checked(x[:, 0], x[:, 1], fitted.family, fitted.rotation,
                                 fitted.theta)
        exceed += replicate.chi2 >= fitted.chi2
    return (1.0 + exceed) / (n_boot + 1.0)
