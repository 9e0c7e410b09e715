"""Figures of the flight safety window: spectrum strips (paper Fig. 12) and R maps (Figs 13-14)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import BoundaryNorm, LinearSegmentedColormap, ListedColormap  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
from matplotlib.patheffects import withStroke  # noqa: E402

from icerisk.window.palette import (  # noqa: E402
    CLASS_HEX,
    CLASS_MEANINGS,
    CLASS_NAMES,
    GAIN_KEYS,
    SHADE_HEX,
    SHADE_NAMES,
    Palette,
)
from icerisk.window.spectrum import Spectrum  # noqa: E402


@dataclass(frozen=True)
class MapPanel:
    """One R map: a grid of risk values over two command axes.

    Attributes
    ----------
    title : str
        Panel title (e.g. ``"clean, V_c = 120 m/s"``).
    x, y : numpy.ndarray
        Cell-centre coordinates of the two axes, shapes ``(nx,)`` and ``(ny,)``.
    risk : numpy.ndarray
        R of each cell, shape ``(ny, nx)``; NaN for a cell without a result.
    """

    title: str
    x: np.ndarray
    y: np.ndarray
    risk: np.ndarray


def plot_spectrum(
    time_s: np.ndarray, spectrum: Spectrum, palette: Palette, title: str, path: Path
) -> Path:
    """Draw each parameter's safety spectrum strip and the integrated one (paper Fig. 12).

    Parameters
    ----------
    time_s : numpy.ndarray
        Instants ``(T,)`` of the forecast interval (s).
    spectrum : Spectrum
        Result of :func:`icerisk.window.spectrum.assess`.
    palette : Palette
        Gives the parameter labels and units.
    title : str
        Figure title (the flight condition).
    path : pathlib.Path
        PNG to write.
    """
    rules = {p.name: p for p in palette.parameters}
    rows = [(f"{rules[n].label} ({rules[n].unit})", s) for n, s in spectrum.shades.items()]
    rows.append(("integrated spectrum xi(t)", spectrum.integrated))
    cmap = ListedColormap(SHADE_HEX)
    norm = BoundaryNorm(np.arange(len(SHADE_HEX) + 1) - 0.5, cmap.N)
    time_s = np.asarray(time_s, dtype=float)
    fig, axes = plt.subplots(len(rows), 1, figsize=(9, 0.55 * len(rows) + 2.1), sharex=True)
    for ax, (label, shades) in zip(axes, rows, strict=True):
        edges = _edges(time_s)
        ax.imshow(np.asarray(shades)[None, :], cmap=cmap, norm=norm, aspect="auto",
                  interpolation="nearest", extent=(edges[0], edges[-1], 0.0, 1.0))
        ax.set_yticks([])
        ax.set_ylabel(label, rotation=0, ha="right", va="center", fontsize=9)
    axes[-1].set_xlabel("time (s)")
    axes[-1].spines["top"].set_linewidth(2.5)
    f = spectrum.fractions
    fig.suptitle(
        f"{title}\nP_g {f['green']:.2f}  P_y {f['yellow']:.2f}  P_r {f['red']:.2f}  "
        f"P_b {f['black']:.2f}   R = {spectrum.risk:.3f}",
        fontsize=10,
    )
    handles = [
        Patch(facecolor=c, edgecolor="0.3", label=n)
        for c, n in zip(SHADE_HEX, SHADE_NAMES, strict=True)
    ]
    fig.legend(handles=handles, loc="lower center", ncol=7, fontsize=8, frameon=False)
    fig.subplots_adjust(left=0.3, right=0.97, top=0.83, bottom=0.17, hspace=0.25)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


#: Number format of the region borders, shared by the contour labels and the colour bar.
BORDER_FORMAT = "%.2f"


def risk_colormap(gains: dict[str, float]) -> LinearSegmentedColormap:
    """Continuous colour map of R in [V_g, V_b] passing through the class colours at each gain."""
    lo, hi = gains["green"], gains["black"]
    span = hi - lo if hi > lo else 1.0
    anchors = [((gains[k] - lo) / span, c) for k, c in zip(GAIN_KEYS, CLASS_HEX, strict=True)]
    return LinearSegmentedColormap.from_list("risk", anchors)


def class_thresholds(gains: dict[str, float]) -> list[float]:
    """R values halfway between consecutive gains: the borders of the map's colour regions."""
    values = [gains[k] for k in GAIN_KEYS]
    return [0.5 * (a + b) for a, b in zip(values, values[1:], strict=False)]


def plot_risk_maps(
    panels: Sequence[MapPanel],
    gains: dict[str, float],
    x_label: str,
    y_label: str,
    title: str,
    path: Path,
    n_columns: int | None = None,
) -> Path:
    """Draw R maps side by side with a shared colour bar and the colour-region borders.

    Parameters
    ----------
    panels : sequence of MapPanel
        Drawn left to right, top to bottom.
    gains : dict
        Risk gains (fix the colour scale and the region borders).
    x_label, y_label : str
        Axis labels with units.
    title : str
        Figure title.
    path : pathlib.Path
        PNG to write.
    n_columns : int, optional
        Panels per row (default: all in one row, at most 4).
    """
    n_columns = n_columns or min(len(panels), 4)
    n_rows = int(np.ceil(len(panels) / n_columns))
    fig, axes = plt.subplots(
        n_rows, n_columns, figsize=(3.8 * n_columns + 2.2, 3.4 * n_rows + 1.0), squeeze=False,
        layout="constrained",
    )
    cmap = risk_colormap(gains).with_extremes(bad="white")
    levels = class_thresholds(gains)
    mesh = contours = None
    for ax, panel in zip(axes.flat, panels, strict=False):
        mesh = ax.pcolormesh(
            cell_edges(panel.x),
            cell_edges(panel.y),
            np.ma.masked_invalid(panel.risk),
            cmap=cmap,
            vmin=gains["green"],
            vmax=gains["black"],
            shading="flat",
        )
        if min(panel.x.size, panel.y.size) >= 2 and np.isfinite(panel.risk).any():
            contours = ax.contour(
                panel.x, panel.y, panel.risk, levels=levels, colors="white", linewidths=1.2
            )
            contours.set(path_effects=[withStroke(linewidth=2.6, foreground="black")])
            labels = ax.clabel(contours, fmt=BORDER_FORMAT, fontsize=8)
            for label in labels:
                label.set_path_effects([withStroke(linewidth=2.0, foreground="black")])
        ax.set_title(panel.title, fontsize=9)
        ax.set_xlabel(x_label)
        ax.set_ylabel(y_label)
    for ax in list(axes.flat)[len(panels):]:
        ax.set_visible(False)
    bar = fig.colorbar(mesh, ax=axes, shrink=min(0.9, 0.45 + 0.15 * n_rows), pad=0.02)
    bar.set_label("risk value R (outlined lines on the maps: borders between colour regions)")
    ticks = [(gains[k], f"{gains[k]:.2f} {name} ({meaning})")
             for k, name, meaning in zip(GAIN_KEYS, CLASS_NAMES, CLASS_MEANINGS, strict=True)]
    ticks += [(level, f"{BORDER_FORMAT % level} border") for level in levels]
    ticks.sort()
    bar.set_ticks([value for value, _ in ticks])
    bar.set_ticklabels([text for _, text in ticks])
    for level in levels:
        bar.ax.axhline(level, color="white", lw=2.6)
        bar.ax.axhline(level, color="black", lw=1.0)
    fig.suptitle(title, fontsize=11)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _edges(centres: np.ndarray) -> np.ndarray:
    """Cell edges around equally or unequally spaced centres (a single centre gets width 1)."""
    centres = np.asarray(centres, dtype=float)
    if centres.size == 1:
        return np.array([centres[0] - 0.5, centres[0] + 0.5])
    mid = 0.5 * (centres[1:] + centres[:-1])
    return np.concatenate([[2 * centres[0] - mid[0]], mid, [2 * centres[-1] - mid[-1]]])


def cell_edges(centres: np.ndarray) -> np.ndarray:
    """Cell edges of an R map, kept inside the commanded range ``[centres[0], centres[-1]]``.

    The grid's first and last cells are centred on the ends of the axis range (e.g. throttle 0
    and 1), so they are drawn as half cells: a map never shows commands outside the range that
    was flown. A single centre keeps a cell of width 1.
    """
    edges = _edges(centres)
    centres = np.asarray(centres, dtype=float)
    if centres.size > 1:
        edges[0], edges[-1] = centres[0], centres[-1]
    return edges
