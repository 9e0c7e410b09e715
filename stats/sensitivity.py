"""Variance-based (Sobol') sensitivity indices of a model output to independent random inputs.

Two routes:

* a Saltelli design flown elsewhere in batches: :func:`saltelli_design` gives the ``N (d + 2)``
  input points (physical units, through the inputs' scipy.stats marginals), the model is
  evaluated on them, :func:`sobol_indices` returns first- and total-order indices with
  bootstrap intervals. The design is SALib's scrambled Sobol' sequence
  (``SALib.sample.sobol``) on the unit cube and the estimators are SALib's
  (``SALib.analyze.sobol``: Saltelli et al. 2010 for the first order, Jansen for the total
  order); Sobol' indices do not change under the per-input monotone maps
  ``x_i = F_i^-1(q_i)``, so they are computed on the unit cube;
* given data, at no extra evaluation: :func:`given_data_first_order`, the first-order index of
  each input from any sample of independent inputs and outputs (a finished campaign) by the
  conditional-variance (binning) estimator with equal-count bins and the ANOVA bias correction,
  with bootstrap intervals.

References: A. Saltelli, P. Annoni, I. Azzini, F. Campolongo, M. Ratto, S. Tarantola, Variance
based sensitivity analysis of model output, Computer Physics Communications 181 (2010)
259-270. E. Plischke, An effective algorithm for computing global sensitivity indices (EASI),
Reliability Engineering & System Safety 95 (2010) 354-360.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass

import numpy as np
from SALib.analyze import sobol as salib_sobol
from SALib.sample import sobol as salib_sample
from scipy import stats as sps

from .reliability import StandardNormalTransform


@dataclass(frozen=True)
class SaltelliDesign:
    """Input points of a Saltelli design.

    Attributes
    ----------
    names : tuple of str
        Input names.
    n_base : int
        Base sample size ``N``.
    q : numpy.ndarray
        Points on the unit cube, ``(N (d + 2), d)``.
    x : numpy.ndarray
        The same points in physical units (``x_i = F_i^-1(q_i)``): evaluate the model on these,
        in this order.
    seed_int : int
        Integer seed (from the root seed) of the bootstrap of :func:`sobol_indices`.
    """

    names: tuple[str, ...]
    n_base: int
    q: np.ndarray
    x: np.ndarray
    seed_int: int


@dataclass(frozen=True)
class SobolIndices:
    """Sobol' indices of one output.

    Attributes
    ----------
    names : tuple of str
        Input names.
    first, total : numpy.ndarray
        First- and total-order indices, one per input (NaN where not estimated).
    first_low, first_high, total_low, total_high : numpy.ndarray
        Interval of level ``confidence`` of each index.
    confidence : float
        Level of the intervals.
    n_evaluations : int
        Model evaluations the indices used.
    method : str
        ``"saltelli"`` or ``"given-data"``.
    """

    names: tuple[str, ...]
    first: np.ndarray
    first_low: np.ndarray
    first_high: np.ndarray
    total: np.ndarray
    total_low: np.ndarray
    total_high: np.ndarray
    confidence: float
    n_evaluations: int
    method: str

    def to_dict(self) -> dict:
        """JSON-ready form (lists)."""
        return {k: (v.tolist() if isinstance(v, np.ndarray) else v)
                for k, v in asdict(self).items()}


def _names(names, d: int) -> tuple[str, ...]:
    if names is None:
        return tuple(f"x{i}" for i in range(d))
    if len(names) != d or len(set(names)) != d:
        raise ValueError(f"names must be {d} distinct strings (one per input), got {names!r}")
    return tuple(str(n) for n in names)


def _seed_ints(seed, count: int) -> list[int]:
    ss = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(seed)
    # SALib treats a seed of 0 as "no seed" (global generator): keep the integers >= 1.
    return [int(s) + 1 for s in ss.generate_state(count, dtype=np.uint32)]


def saltelli_design(marginals: Sequence, n_base: int, *, names=None, seed=None) -> SaltelliDesign:
    """Saltelli design for first- and total-order Sobol' indices.

    Parameters
    ----------
    marginals : sequence of scipy.stats frozen continuous distributions
        The ``d`` independent inputs.
    n_base : int
        Base sample size ``N``, a power of 2 (Sobol' sequence balance); the design has
        ``N (d + 2)`` points.
    names : sequence of str, optional
        Input names (``x0, x1, ...`` by default).
    seed : int, SeedSequence or None
        Root seed of the scrambling and of the bootstrap.

    Returns
    -------
    SaltelliDesign
    """
    transform = StandardNormalTransform(marginals)
    d = transform.d
    if isinstance(n_base, bool) or not isinstance(n_base, int | np.integer) or n_base < 2 \
            or n_base & (n_base - 1):
        raise ValueError(f"n_base must be a power of 2 >= 2, got {n_base!r}")
    names = _names(names, d)
    scramble_seed, boot_seed = _seed_ints(seed, 2)
    problem = {"num_vars": d, "names": list(names), "bounds": [[0.0, 1.0]] * d}
    q = salib_sample.sample(problem, int(n_base), calc_second_order=False, seed=scramble_seed)
    x = np.column_stack([m.ppf(q[:, i]) for i, m in enumerate(transform.marginals)])
    if not np.isfinite(x).all():
        raise ValueError("saltelli_design: a marginal gave a non-finite input at a design point")
    return SaltelliDesign(names, int(n_base), q, x, boot_seed)


def sobol_indices(design: SaltelliDesign, y, *, n_bootstrap: int = 500,
                  confidence: float = 0.95) -> SobolIndices:
    """First- and total-order Sobol' indices from the outputs of a Saltelli design.

    Parameters
    ----------
    design : SaltelliDesign
        The design the outputs belong to.
    y : array_like, shape (N (d + 2),)
        Model output at ``design.x``, in order.
    n_bootstrap : int, optional
        Bootstrap resamples of the base sample for the intervals.
    confidence : float, optional
        Level of the intervals, in (0, 1).

    Returns
    -------
    SobolIndices
        The intervals are SALib's: index +- z times the bootstrap standard deviation.
    """
    y = np.asarray(y, dtype=float)
    n_exp = design.q.shape[0]
    if y.shape != (n_exp,):
        raise ValueError(f"y must have shape ({n_exp},) (one output per design point), "
                         f"got {y.shape}")
    if not np.isfinite(y).all():
        raise ValueError(f"y is not finite at rows {np.flatnonzero(~np.isfinite(y))[:5].tolist()}")
    if np.ptp(y) == 0.0:
        raise ValueError("y is constant: Sobol' indices are undefined")
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence must be in (0, 1), got {confidence!r}")
    if n_bootstrap < 2:
        raise ValueError(f"n_bootstrap must be >= 2, got {n_bootstrap!r}")
    d = len(design.names)
    problem = {"num_vars": d, "names": list(design.names), "bounds": [[0.0, 1.0]] * d}
    s = salib_sobol.analyze(problem, y, calc_second_order=False, num_resamples=int(n_bootstrap),
                            conf_level=confidence, seed=design.seed_int)
    s1, s1c = np.asarray(s["S1"]), np.asarray(s["S1_conf"])
    st, stc = np.asarray(s["ST"]), np.asarray(s["ST_conf"])
    return SobolIndices(design.names, s1, s1 - s1c, s1 + s1c, st, st - stc, st + stc,
                        float(confidence), n_exp, "saltelli")


def _binned_first_order(ranks: np.ndarray, y: np.ndarray, n_bins: int) -> float:
    """ANOVA-corrected correlation ratio of ``y`` on equal-count bins of one input's ranks."""
    n = y.size
    bins = ranks * n_bins // n
    counts = np.bincount(bins, minlength=n_bins)
    means = np.bincount(bins, weights=y, minlength=n_bins) / counts
    sst = ((y - y.mean()) ** 2).sum()
    ssb = (counts * (means - y.mean()) ** 2).sum()
    msw = (sst - ssb) / (n - n_bins)
    return float((ssb - (n_bins - 1) * msw) / sst)


def given_data_first_order(x, y, *, n_bins: int | None = None, names=None,
                           n_bootstrap: int = 200, confidence: float = 0.95,
                           seed=None) -> SobolIndices:
    """First-order Sobol' indices from an existing sample (no extra model evaluation).

    For each input, the runs are put in ``n_bins`` bins of equal count by the input's rank, and
    ``S_i = (SS_between - (M - 1) MS_within) / SS_total`` (the between-bin share of the output
    variance, less its expected value under no effect, the ANOVA correction; ``M`` bins). The
    inputs must be independent (a Monte-Carlo campaign's draws are). Total-order indices need
    a design and are NaN here.

    Parameters
    ----------
    x : array_like, shape (n, d)
        Inputs of the runs.
    y : array_like, shape (n,)
        Output of the runs.
    n_bins : int, optional
        Bins per input, 2 .. n / 10; ``round(n ** 0.5 / 2)`` by default (at least 2).
    names : sequence of str, optional
        Input names.
    n_bootstrap : int, optional
        Bootstrap resamples of the runs; the interval is ``S_i +- z sd`` with ``sd`` their
        standard deviation (a percentile interval would inherit the upward bias that repeated
        runs in a resample give the binned estimator).
    confidence : float, optional
        Level of the intervals, in (0, 1).
    seed : int, SeedSequence or None
        Root seed of the bootstrap.

    Returns
    -------
    SobolIndices
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if x.ndim != 2 or y.shape != (x.shape[0],):
        raise ValueError(f"x must be (n, d) and y (n,), got {x.shape} and {y.shape}")
    n, d = x.shape
    for name, a in (("x", x), ("y", y)):
        if not np.isfinite(a).all():
            raise ValueError(f"{name} has non-finite values")
    if n < 40:
        raise ValueError(f"given_data_first_order needs at least 40 runs, got {n}")
    if np.ptp(y) == 0.0:
        raise ValueError("y is constant: Sobol' indices are undefined")
    m = max(2, round(n ** 0.5 / 2)) if n_bins is None else n_bins
    if isinstance(m, bool) or not isinstance(m, int | np.integer) or not 2 <= m <= n // 10:
        raise ValueError(f"n_bins must be an integer in [2, {n // 10}] (n / 10), got {m!r}")
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence must be in (0, 1), got {confidence!r}")
    if n_bootstrap < 2:
        raise ValueError(f"n_bootstrap must be >= 2, got {n_bootstrap!r}")
    names = _names(names, d)
    rng = np.random.default_rng(seed if isinstance(seed, np.random.SeedSequence)
                                else np.random.SeedSequence(seed))

    def indices(xs, ys):
        ranks = np.argsort(np.argsort(xs, axis=0, kind="stable"), axis=0, kind="stable")
        return np.array([_binned_first_order(ranks[:, i], ys, m) for i in range(d)])

    s1 = indices(x, y)
    boot = np.empty((n_bootstrap, d))
    for b in range(n_bootstrap):
        idx = rng.integers(0, n, n)
        boot[b] = indices(x[idx], y[idx])
    half = sps.norm.isf((1.0 - confidence) / 2.0) * boot.std(axis=0, ddof=1)
    nan = np.full(d, np.nan)
    return SobolIndices(names, s1, s1 - half, s1 + half, nan, nan, nan, float(confidence), n,
                        "given-data")
