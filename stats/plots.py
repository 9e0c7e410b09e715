"""Figures of the statistical analysis: analogues of the seed paper's Figs 7-10 (PNG files)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from icerisk.stats import (
    copulas,  # noqa: E402
    marginals,  # noqa: E402
)

VARIABLES = ("v_min_mps", "alpha_max_deg")
LABELS = {"v_min_mps": "minimum airspeed V_min (m/s)",
          "alpha_max_deg": "maximum angle of attack alpha_max (deg)"}
#: One line style per family so the curves stay apart in grey-scale print.
STYLES = {"gev": ("-", 2.2), "normal": ("--", 1.6), "lognormal": (":", 1.8),
          "weibull": ("-.", 1.6), "exponential": ((0, (5, 1, 1, 1, 1, 1)), 1.4),
          "gumbel": ((0, (1, 1)), 1.6)}
CMAP = "cividis"


def _oriented_label(info: dict) -> str:
    units = "dimensionless" if info["units"] == "1" else info["units"]
    if info["v_ref_mps"] is not None:
        units += f"; V_ref = {info['v_ref_mps']:.4g} m/s"
    return f"{info['fitted_variable']} ({units})"


def _params(rec: dict) -> np.ndarray:
    return np.array(list(rec["params"].values()))


def fig7_credibility(result, path: Path) -> Path:
    """Scatter of the paired extremes and QQ plots (against a second sample or the best fit)."""
    s = result.summary
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.8))
    ax = axes[0]
    ax.scatter(result.raw["v_min_mps"], result.raw["alpha_max_deg"], s=6, alpha=0.5,
               color="tab:blue", label=f"sample (n = {s['n']})")
    if result.compare_raw is not None:
        ax.scatter(result.compare_raw["v_min_mps"], result.compare_raw["alpha_max_deg"], s=10,
                   marker="x", color="tab:red", label="comparison sample")
    ax.set_xlabel(LABELS["v_min_mps"])
    ax.set_ylabel(LABELS["alpha_max_deg"])
    ax.set_title("Extremes of each run")
    ax.legend(loc="best")
    for ax, name in zip(axes[1:], VARIABLES, strict=True):
        if result.compare_raw is not None:
            rec = s["twosample"][name]
            ax.plot(rec["qq_a"], rec["qq_b"], "o", ms=3, color="tab:blue",
                    label=f"K-S p = {rec['ks_p']:.3g}, A-D p = {rec['ad_p']:.3g}")
            ax.set_xlabel(f"sample quantile of {LABELS[name]}")
            ax.set_ylabel("comparison-sample quantile (same units)")
            ax.set_title(f"QQ plot, {name}: sample vs comparison")
            lo, hi = min(rec["qq_a"][0], rec["qq_b"][0]), max(rec["qq_a"][-1], rec["qq_b"][-1])
        else:
            best = next(r for r in s["marginals"][name].values() if r.get("rank") == 1)
            y = np.sort(result.oriented[name])
            prob = (np.arange(1, y.size + 1) - 0.5) / y.size
            model = marginals.ppf(best["family"], _params(best), prob)
            ax.plot(model, y, "o", ms=3, color="tab:blue",
                    label=f"best fit: {best['family']} (K-S p = {best['ks_p']:.3g})")
            label = _oriented_label(s["variables"][name])
            ax.set_xlabel(f"{best['family']} model quantile of {label}")
            ax.set_ylabel("sample quantile (same variable)")
            ax.set_title(f"QQ plot, {name}: sample vs best marginal")
            lo, hi = min(model[0], y[0]), max(model[-1], y[-1])
        ax.plot([lo, hi], [lo, hi], color="black", lw=1, label="y = x")
        ax.legend(loc="upper left")
        ax.grid(alpha=0.3)
    fig.suptitle("Credibility of the extreme sample (analogue of paper Fig. 7)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def fig8_marginals(result, path: Path) -> Path:
    """Histogram and empirical cdf of each oriented variable with the six fitted families."""
    s = result.summary
    fig, axes = plt.subplots(2, 2, figsize=(13, 9))
    for col, name in enumerate(VARIABLES):
        y = result.oriented[name]
        info = s["variables"][name]
        lo, hi = np.quantile(y, [0.0005, 0.9995])
        pad = 0.1 * (hi - lo)
        grid = np.linspace(lo - pad, hi + pad, 400)
        ax_pdf, ax_cdf = axes[0, col], axes[1, col]
        ax_pdf.hist(y, bins=50, density=True, color="0.8", edgecolor="0.5", label="sample")
        ys = np.sort(y)
        ax_cdf.step(ys, np.arange(1, ys.size + 1) / ys.size, where="post", color="0.4",
                    lw=3, alpha=0.6, label="empirical")
        for fam, rec in s["marginals"][name].items():
            if not rec["applicable"]:
                continue
            ls, lw = STYLES[fam]
            label = f"{fam} (rank {rec['rank']}, AIC {rec['aic']:.5g})"
            p = _params(rec)
            ax_pdf.plot(grid, np.exp(marginals.logpdf(fam, p, grid)), ls=ls, lw=lw, label=label)
            ax_cdf.plot(grid, marginals.cdf(fam, p, grid), ls=ls, lw=lw, label=fam)
        for ax in (ax_pdf, ax_cdf):
            if info["limit"] is not None:
                ax.axvline(info["limit"], color="red", lw=1.2, label="critical value")
            ax.set_xlabel(_oriented_label(info))
            ax.grid(alpha=0.3)
            ax.set_xlim(grid[0], grid[-1])
        ax_pdf.set_ylabel("probability density (1 / unit of the variable)")
        ax_cdf.set_ylabel("cumulative probability")
        ax_pdf.set_title(f"{name}: density, oriented as maxima")
        ax_cdf.set_title(f"{name}: distribution function")
        ax_pdf.legend(fontsize=8, loc="upper right")
        ax_cdf.legend(fontsize=8, loc="lower right")
    fig.suptitle("Marginal fits of the extremes (analogue of paper Fig. 8)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def fig9_joint_histogram(result, path: Path) -> Path:
    """Two-dimensional histogram of the paired raw extremes."""
    v, a = result.raw["v_min_mps"], result.raw["alpha_max_deg"]
    fig, ax = plt.subplots(figsize=(7.5, 6))
    counts, xe, ye, img = ax.hist2d(v, a, bins=25, cmap=CMAP, cmin=1)
    fig.colorbar(img, ax=ax, label="runs per cell")
    limits = (("v_c_mps", ax.axvline, "V_c (m/s)", "red", "--"),
              ("alpha_c_deg", ax.axhline, "alpha_c (deg)", "darkorange", "-."))
    for key, axis, label, colour, ls in limits:
        if key in result.raw:
            val = result.raw[key]
            if np.ptp(val) == 0:
                axis(val[0], color=colour, lw=1.8, ls=ls, label=f"{label} = {val[0]:.4g}")
            else:
                axis(np.median(val), color=colour, lw=1.8, ls=ls,
                     label=f"median {label} = {np.median(val):.4g} (varies by run)")
    ax.set_xlabel(LABELS["v_min_mps"])
    ax.set_ylabel(LABELS["alpha_max_deg"])
    ax.set_title("Joint histogram of the extremes (analogue of paper Fig. 9)")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="best", framealpha=0.9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def fig10_copula_densities(result, path: Path) -> Path:
    """Density of the best rotation of each copula family over the oriented pseudo-observations."""
    best_of_family = {}
    for f in sorted(result.copula_fits, key=lambda f: f.rank):
        best_of_family.setdefault(f.family, f)
    fits = list(best_of_family.values())
    u = copulas.pseudo_observations(result.oriented["v_min_mps"])
    w = copulas.pseudo_observations(result.oriented["alpha_max_deg"])
    g = np.linspace(0.01, 0.99, 99)
    gu, gv = np.meshgrid(g, g, indexing="xy")
    fig, axes = plt.subplots(1, len(fits), figsize=(4.2 * len(fits), 4.4), squeeze=False)
    vmax = 0.0
    dens = []
    for f in fits:
        d = np.log10(np.clip(f.pdf(gu, gv), 1e-3, None))
        dens.append(d)
        vmax = max(vmax, float(np.max(d)))
    step = max(1, u.size // 300)
    for ax, f, d in zip(axes[0], fits, dens, strict=True):
        img = ax.contourf(gu, gv, d, levels=np.linspace(-1.0, np.ceil(2 * max(vmax, 0.5)) / 2,
                                                         16), cmap=CMAP, extend="both")
        ax.scatter(u[::step], w[::step], s=3, color="red", alpha=0.6,
                   label=f"data (every {step}th pair)")
        ax.set_title(f"{f.family} {f.rotation} deg, theta = {f.theta:.3g}\n"
                     f"rank {f.rank}, AIC {f.aic:.4g}", fontsize=10)
        ax.set_xlabel("u: pseudo-obs. of oriented v_min (1)")
        ax.set_aspect("equal")
    axes[0, 0].set_ylabel("v: pseudo-obs. of oriented alpha_max (1)")
    axes[0, 0].legend(loc="lower right", fontsize=8)
    fig.colorbar(img, ax=axes[0].tolist(), label="log10 copula density", shrink=0.85)
    fig.suptitle("Copula densities, best rotation of each family (analogue of paper Fig. 10)")
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


def all_figures(result, out_dir) -> list[Path]:
    """Write Figs 7-10 into ``out_dir``; return their paths."""
    out = Path(out_dir)
    return [
        fig7_credibility(result, out / "fig7_credibility.png"),
        fig8_marginals(result, out / "fig8_marginals.png"),
        fig9_joint_histogram(result, out / "fig9_joint_histogram.png"),
        fig10_copula_densities(result, out / "fig10_copula_densities.png"),
    ]
