"""Safety window figures: the R colour scale is anchored at the gains; figures are written."""

import numpy as np
import pytest
from matplotlib.colors import to_rgba

from icerisk.window.palette import CLASS_HEX, GREEN, RED_DARK, YELLOW_LIGHT, load_palette
from icerisk.window.plots import (
    MapPanel,
    class_thresholds,
    plot_risk_maps,
    plot_spectrum,
    risk_colormap,
)
from icerisk.window.spectrum import Spectrum

GAINS = {"green": 0.0, "yellow": 0.2, "red": 0.6, "black": 1.0}


def test_risk_colour_scale_passes_through_each_class_colour_at_its_gain():
    cmap = risk_colormap(GAINS)
    for gain, colour in zip(GAINS.values(), CLASS_HEX, strict=True):
        # a 256-entry table: a colour is hit within one step (1/255) of its anchor
        np.testing.assert_allclose(cmap(gain), to_rgba(colour), atol=1.5 / 255)


def test_region_borders_lie_halfway_between_gains():
    assert class_thresholds(GAINS) == pytest.approx([0.1, 0.4, 0.8], rel=1e-12)


def test_figures_are_written(tmp_path):
    palette = load_palette("default")
    shades = {p.name: np.array([GREEN, YELLOW_LIGHT, RED_DARK], dtype=np.int8)
              for p in palette.parameters}
    spectrum = Spectrum(shades=shades, integrated=np.array([GREEN, YELLOW_LIGHT, RED_DARK]),
                        fractions={"green": 1 / 3, "yellow": 1 / 3, "red": 1 / 3, "black": 0.0},
                        risk=1 / 3)
    strip = plot_spectrum(np.array([0.0, 1.0, 2.0]), spectrum, palette, "test", tmp_path / "s.png")
    x = np.array([0.0, 1.0, 2.0])
    risk = np.array([[0.0, 0.5, 1.0], [0.2, 0.4, np.nan], [0.1, 0.3, 0.9]])
    maps = plot_risk_maps([MapPanel("a", x, x, risk), MapPanel("b", x, x, risk[::-1])], GAINS,
                          "x (deg)", "y (deg)", "test", tmp_path / "m.png")
    for path in (strip, maps):
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def _drawn_maps(tmp_path, monkeypatch, x, y, risk):
    """Draw one R map panel and return its (drawn, closed) figure."""
    import matplotlib.pyplot as plt

    from icerisk.window import plots

    seen = {}
    monkeypatch.setattr(plots.plt, "close", lambda fig: seen.setdefault("fig", fig))
    plot_risk_maps([MapPanel("a", x, y, risk)], GAINS, "throttle (0..1)", "bank (deg)", "t",
                   tmp_path / "m.png")
    fig = seen["fig"]
    fig.canvas.draw()
    plt.close(fig)
    return fig


def test_map_cells_stay_inside_the_commanded_range(tmp_path, monkeypatch):
    # cell centres on the ends of the range, as the window grids are: throttle 0..1, bank 0..60
    x, y = np.linspace(0.0, 1.0, 5), np.linspace(0.0, 60.0, 5)
    risk = np.outer(np.linspace(0, 1, 5), np.ones(5))
    fig = _drawn_maps(tmp_path, monkeypatch, x, y, risk)
    ax = fig.axes[0]
    mesh = ax.collections[0]
    corners = mesh.get_coordinates()
    assert corners[..., 0].min() == 0.0 and corners[..., 0].max() == 1.0
    assert corners[..., 1].min() == 0.0 and corners[..., 1].max() == 60.0
    # the end cells are half cells (width 0.125 of the 0.25 spacing)
    np.testing.assert_allclose(np.unique(corners[..., 0]), [0, 0.125, 0.375, 0.625, 0.875, 1])


def test_contour_labels_are_ticks_of_the_colour_bar(tmp_path, monkeypatch):
    x = np.linspace(0.0, 1.0, 7)
    risk = np.add.outer(x, x) / 2  # 0..1, crosses every border 0.1, 0.4, 0.8
    fig = _drawn_maps(tmp_path, monkeypatch, x, x, risk)
    ax, bar_ax = fig.axes[0], fig.axes[1]
    contour_labels = {t.get_text() for t in ax.texts}
    bar_labels = [t.get_text() for t in bar_ax.get_yticklabels()]
    assert contour_labels == {"0.10", "0.40", "0.80"}
    for label in contour_labels:
        assert f"{label} border" in bar_labels
    assert "0.20 yellow (attention)" in bar_labels
