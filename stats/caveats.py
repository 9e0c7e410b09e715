"""Warnings on an analysis whose data cannot carry its claim, as a structured list.

:func:`collect` reads an analysis summary (``icerisk.stats.analysis``) and returns one record per
problem, ``{"code", "subject", "message", ...numbers}``, with the codes

* ``marginal_gof_fail``: the selected marginal family of a variable fails one of its own
  goodness-of-fit tests (K-S, A-D or chi-square p-value below ``ALPHA``);
* ``copula_gof_fail``: the selected copula fails its chi-square test at ``ALPHA``;
* ``fit_at_bound``: the selected copula's theta sits on a bound of its admissible range
  (Clayton 1e-6, Gumbel and Joe 1: the fit found no dependence of the family's kind);
* ``mixed_sample``: an oriented sample is better described by a two-component normal mixture
  than by its selected family (:func:`mixture_check`);
* ``tail_extrapolation``: no run of the sample had the risk event, yet the model risk is
  above the empirical upper bound (the number comes from the fitted tail alone);
* ``excluded_runs``: runs left out of the fits (ground impact, failed) were counted as events;
* ``bootstrap_failures``: resamples whose refit failed were left out of an interval.
"""

from __future__ import annotations

import numpy as np

from icerisk.stats import gof

#: Level of every test behind a warning.
ALPHA = 0.05

#: BIC advantage of the two-component mixture over the selected family that flags a mixed
#: sample: 10 is "very strong" evidence on Kass and Raftery's (1995) scale.
MIXTURE_BIC_MARGIN = 10.0

_TESTS = (("ks_p", "Kolmogorov-Smirnov"), ("ad_p", "Anderson-Darling"), ("chi2_p", "chi-square"))


def _normal_mixture_loglik(x, starts=(0.25, 0.5, 0.75), n_iter=300) -> float:
    """Maximised log-likelihood of a two-component normal mixture (EM from split starts).

    Each start splits the sample at a quantile; component variances are floored at
    ``(0.02 sd)^2`` so that no component collapses onto tied values.
    """
    x = np.asarray(x, dtype=float)
    floor = (0.02 * x.std()) ** 2
    best = -np.inf
    for q in starts:
        r = (x > np.quantile(x, q)).astype(float)  # responsibility of component 2
        ll = -np.inf
        for _ in range(n_iter):
            w = r.mean()
            if not 0.0 < w < 1.0:
                break
            m = np.array([np.average(x, weights=1 - r), np.average(x, weights=r)])
            var = np.maximum([np.average((x - m[0]) ** 2, weights=1 - r),
                              np.average((x - m[1]) ** 2, weights=r)], floor)
            logp = (np.log([1 - w, w])[:, None] - 0.5 * np.log(2 * np.pi * var)[:, None]
                    - 0.5 * (x[None, :] - m[:, None]) ** 2 / var[:, None])
            top = logp.max(axis=0)
            ll_i = top + np.log(np.exp(logp - top).sum(axis=0))
            r = np.exp(logp[1] - ll_i)
            ll_new = float(ll_i.sum())
            converged = ll_new - ll < 1e-10 * abs(ll_new)
            ll = ll_new
            if converged:
                break
        best = max(best, ll)
    return best


def mixture_check(x, best_record: dict) -> dict:
    """Compare a two-normal mixture (5 parameters) with the selected family by BIC.

    Parameters
    ----------
    x : array_like, shape (n,)
        The oriented sample.
    best_record : dict
        The rank-1 record of ``icerisk.stats.gof.fit_and_test`` for ``x`` (its ``bic``).

    Returns
    -------
    dict
        ``bic_mixture``, ``bic_selected``, ``mixed`` (True when the mixture's BIC is lower by
        more than ``MIXTURE_BIC_MARGIN``).
    """
    x = np.asarray(x, dtype=float)
    bic_mix = 5.0 * np.log(x.size) - 2.0 * _normal_mixture_loglik(x)
    bic_sel = float(best_record["bic"])
    return {"bic_mixture": float(bic_mix), "bic_selected": bic_sel,
            "mixed": bool(bic_mix < bic_sel - MIXTURE_BIC_MARGIN)}


def collect(summary: dict, oriented: dict, fits) -> list[dict]:
    """Every warning on an analysis summary (see the module docstring for the codes).

    Parameters
    ----------
    summary : dict
        ``icerisk.stats.analysis`` summary with ``marginals``, ``excluded_runs`` and ``risk``.
    oriented : dict of numpy.ndarray
        The oriented samples, keyed by raw column name.
    fits : list of icerisk.stats.copulas.CopulaFit
        The ranked copula fits.

    Returns
    -------
    list of dict
        One record per warning, in the order of the codes above.
    """
    out = []
    for var, recs in summary["marginals"].items():
        best = gof.best(recs.values())
        failed = [name for key, name in _TESTS if best.get(key) is not None and best[key] < ALPHA]
        if failed:
            out.append({"code": "marginal_gof_fail", "subject": var,
                        "message": f"the selected {best['family']} marginal of {var} fails its "
                                   f"{', '.join(failed)} test at {ALPHA:g}",
                        **{key: best[key] for key, _ in _TESTS}})
    selected = min(fits, key=lambda f: f.rank)
    name = f"{selected.family} copula rotated {selected.rotation} deg"
    if np.isfinite(selected.p) and selected.p < ALPHA:
        out.append({"code": "copula_gof_fail", "subject": "copula",
                    "message": f"the selected {name} fails its chi-square test at {ALPHA:g} "
                               f"(p = {selected.p:.3g})", "p": float(selected.p)})
    if selected.at_bound:
        out.append({"code": "fit_at_bound", "subject": "copula",
                    "message": f"the selected {name} has theta = {selected.theta:g} on a bound "
                               "of its range", "theta": float(selected.theta)})
    for var, recs in summary["marginals"].items():
        check = mixture_check(oriented[var], gof.best(recs.values()))
        if check["mixed"]:
            out.append({"code": "mixed_sample", "subject": var,
                        "message": f"{var} looks bimodal or mixed: a two-component normal "
                                   f"mixture has a BIC lower by "
                                   f"{check['bic_selected'] - check['bic_mixture']:.1f} than the "
                                   "selected family", **check})
    out += _risk_warnings(summary)
    return out


def _risk_warnings(summary: dict) -> list[dict]:
    out = []
    excl = summary["excluded_runs"]
    if excl["n_excluded"]:
        reasons = ", ".join(f"{k}: {v}" for k, v in excl["by_reason"].items())
        out.append({"code": "excluded_runs", "subject": "runs",
                    "message": f"{excl['n_excluded']} of {excl['n_total']} runs had no extremes "
                               f"to fit ({reasons}); they count as risk events in the empirical "
                               "and joint risks",
                    "n_excluded": excl["n_excluded"]})
    r = summary.get("risk")
    if not r:
        return out
    emp = r["empirical"]
    for key, e in (("v_min", emp["v_min"]), ("alpha_max", emp["alpha_max"]), ("joint", emp)):
        if e["k"] == 0 and r[key]["p"] > e["ci_high"]:
            out.append({"code": "tail_extrapolation", "subject": key,
                        "message": f"no run of {e['n']} had the {key} risk event (empirical upper "
                                   f"bound {e['ci_high']:.3g}), yet the model gives "
                                   f"{r[key]['p']:.3g}: the number comes from the fitted tail",
                        "p_model": r[key]["p"], "empirical_ci_high": e["ci_high"]})
    for key in ("v_min", "alpha_max", "joint"):
        if r[key]["n_boot_failed"]:
            out.append({"code": "bootstrap_failures", "subject": key,
                        "message": f"{r[key]['n_boot_failed']} bootstrap resamples of the {key} "
                                   "risk failed to refit and were left out of its interval",
                        "n_boot_failed": r[key]["n_boot_failed"]})
    return out
