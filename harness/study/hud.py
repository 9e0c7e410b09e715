"""Icing indication and warning display (seed paper section 5.3, Fig. 15), replayed from a flight.

A flight written by ``icerisk fly`` (``timeseries.csv`` + ``summary.json``) is shown as a
primary-flight-display-style head-up picture:

- attitude (horizon, pitch ladder, bank scale), airspeed and angle of attack, each with its
  over-limit indication in the colour of the safety palette (``harness/window/palettes``);
- icing severity ``eta`` and position (wing, tail, all) with a caution / warning message;
- a planform of the aircraft whose control surfaces take the icing colour: green no icing,
  yellow medium icing (caution), red severe icing (warning); a jammed surface is marked;
- the spectrum of the six safety parameters and the integrated safety spectrum (paper Eq. 28)
  over the whole flight, with a cursor at the displayed instant.

:func:`hud_state` computes what the display shows at one instant (a pure function, tested);
:func:`render_frame` draws it; :func:`write_hud` writes a still PNG and a self-contained HTML
page with a time slider.
"""

from __future__ import annotations

import base64
import csv
import io
import json
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Patch, Polygon, Rectangle  # noqa: E402

from icerisk.window.palette import (  # noqa: E402
    CLASS_NAMES,
    PARAMETERS,
    SHADE_CLASS,
    SHADE_HEX,
    SHADE_NAMES,
    load_palette,
)
from icerisk.window.spectrum import assess, climb_rate_mps, envelope_references  # noqa: E402

#: Icing severity factor from which the display shows a caution (yellow): Bragg's factors were
#: set so that eta = 0.0675 already gives round 10-20 % derivative changes.
ICING_CAUTION_ETA = 0.05
#: Icing severity factor from which the display shows a warning (red): at eta = 0.2 the lift
#: slope of the "all iced" set is down 30 % and the stall AOA several degrees.
ICING_WARNING_ETA = 0.2
#: Icing colours of the control-surface indicators.
ICING_HEX = {"green": "#1a9850", "yellow": "#fee08b", "red": "#d7301f"}
#: Control surfaces drawn on the planform, grouped by the part of the aircraft they sit on.
SURFACE_GROUPS = {
    "wing": ("aileron-left", "aileron-right", "flap-left", "flap-right"),
    "tail": ("elevator-left", "elevator-right", "stabilizer", "rudder"),
}
#: Iced parts for each icing shape of ``systems/icing.xml``.
SHAPE_PARTS = {"all": ("wing", "tail"), "wing": ("wing",), "tail": ("tail",)}

#: Legend entries of the spectrum strips (shade name and its meaning).
CLASS_LEGEND = tuple(
    f"{name} ({('normal', 'attention', 'danger', 'catastrophe')[SHADE_CLASS[i]]})"
    for i, name in enumerate(SHADE_NAMES)
)
_SKY, _GROUND, _SYMBOL = "#3b7dd8", "#8c5a2b", "#ffffff"
_PITCH_SPAN_DEG = 40.0  # pitch angle across the full height of the attitude display


class HudError(ValueError):
    """A run folder that cannot be replayed (missing file or column, time outside the run)."""


@dataclass(frozen=True)
class Run:
    """A flight to replay: its time series and the configuration it was flown in.

    Attributes
    ----------
    history : dict of str to numpy.ndarray
        Channels of ``timeseries.csv`` (units in the names), plus ``climb_rate_mps``.
    weight_lbf, flaps_deg : float
        Configuration (for the envelope behind the break points).
    icing_shape : str
        ``all``, ``wing`` or ``tail``.
    jammed : tuple of str
        Surfaces with a stuck fault and their onset time (s): ``(("elevator-left", 300.0),)``.
    title : str
        Scenario name.
    """

    history: dict[str, np.ndarray]
    weight_lbf: float
    flaps_deg: float
    icing_shape: str
    jammed: tuple[tuple[str, float], ...]
    title: str


def load_run(run_dir: Path) -> Run:
    """Read a flight folder written by ``icerisk fly``.

    Raises
    ------
    HudError
        If ``timeseries.csv`` or ``summary.json`` is missing, or a needed column is absent.
    """
    run_dir = Path(run_dir)
    series_path, summary_path = run_dir / "timeseries.csv", run_dir / "summary.json"
    for path in (series_path, summary_path):
        if not path.is_file():
            raise HudError(f"{path}: missing (expected a folder written by `icerisk fly`)")
    with series_path.open(newline="") as handle:
        reader = csv.reader(handle)
        header = next(reader)
        data = np.array([[float(x) for x in row] for row in reader], dtype=float)
    history = {name: data[:, i] for i, name in enumerate(header)}
    needed = {"time_s", "altitude_m", "eta", *(channel for channel, _, _ in PARAMETERS.values()
                                              if channel not in ("climb_rate_mps", "beta_deg"))}
    missing = sorted(needed - history.keys())
    if missing:
        raise HudError(f"{series_path}: missing columns {missing}")
    history["climb_rate_mps"] = climb_rate_mps(history["time_s"], history["altitude_m"])
    scenario = json.loads(summary_path.read_text())["scenario"]
    jammed = tuple(
        (fault["channel"].replace("_", "-"), float(fault["onset_s"]))
        for fault in scenario.get("faults", [])
        if fault["mode"] == "stuck" and fault["channel"] in _PLANFORM_SURFACES
    )
    return Run(
        history=history,
        weight_lbf=float(scenario["initial"]["weight_lbf"]),
        flaps_deg=float(scenario["initial"]["flaps_deg"]),
        icing_shape=str(scenario["icing"].get("shape", "all")),
        jammed=jammed,
        title=str(scenario.get("name", run_dir.name)),
    )


def icing_level(eta: float) -> str:
    """Return the icing indication for a severity factor: ``green``, ``yellow`` or ``red``."""
    if eta >= ICING_WARNING_ETA:
        return "red"
    if eta >= ICING_CAUTION_ETA:
        return "yellow"
    return "green"


@dataclass(frozen=True)
class HudState:
    """What the display shows at one instant.

    Attributes
    ----------
    index : int
        Frame of the time series.
    values : dict of str to float
        ``time_s``, ``airspeed_mps``, ``alpha_deg``, ``theta_deg``, ``phi_deg``, ``eta``, ...
    classes : dict of str to str
        Colour class (``green``/``yellow``/``red``/``black``) of each palette parameter now.
    shades : dict of str to int
        Shade code of each palette parameter now (see :mod:`icerisk.window.palette`).
    integrated_class : str
        Colour class of the integrated safety spectrum now.
    surfaces : dict of str to str
        Icing colour of each control surface (``green``/``yellow``/``red``).
    jammed : tuple of str
        Surfaces jammed at this instant.
    limits : dict of str to float
        Stall AOA ``alpha_stall_deg`` and stall speed ``stall_speed_mps`` now.
    """

    index: int
    values: dict[str, float]
    classes: dict[str, str]
    shades: dict[str, int]
    integrated_class: str
    surfaces: dict[str, str]
    jammed: tuple[str, ...]
    limits: dict[str, float]


@dataclass(frozen=True)
class Replay:
    """A run with its safety spectra, ready to draw at any instant."""

    run: Run
    spectrum_shades: dict[str, np.ndarray]
    integrated: np.ndarray
    references: dict[str, np.ndarray]
    labels: dict[str, str]


def prepare(run: Run, palette_name: str = "default") -> Replay:
    """Colour the whole flight with the safety palette (envelope at the run's eta, per frame)."""
    palette = load_palette(palette_name)
    references = envelope_references(run.history, run.weight_lbf, run.flaps_deg, run.icing_shape)
    spectrum = assess(run.history, palette, references)
    labels = {p.name: PARAMETERS[p.name][1] for p in palette.parameters}
    return Replay(run, spectrum.shades, spectrum.integrated, dict(references), labels)


def frame_index(run: Run, time_s: float) -> int:
    """Return the frame nearest to ``time_s``; raise :class:`HudError` outside the run."""
    t = run.history["time_s"]
    if not t[0] - 1e-9 <= time_s <= t[-1] + 1e-9:
        raise HudError(f"--time-s {time_s} outside the run: allowed {t[0]:g} .. {t[-1]:g} s")
    return int(np.argmin(np.abs(t - time_s)))


def hud_state(replay: Replay, index: int) -> HudState:
    """Return what the display shows at frame ``index``."""
    run = replay.run
    values = {name: float(series[index]) for name, series in run.history.items()}
    shades = {name: int(s[index]) for name, s in replay.spectrum_shades.items()}
    classes = {name: CLASS_NAMES[SHADE_CLASS[s]] for name, s in shades.items()}
    level = icing_level(values["eta"])
    iced = {part for part in SHAPE_PARTS[run.icing_shape]}
    surfaces = {
        surface: (level if part in iced else "green")
        for part, group in SURFACE_GROUPS.items()
        for surface in group
    }
    jammed = tuple(name for name, onset in run.jammed if values["time_s"] >= onset)
    limits = {key: float(np.asarray(replay.references[key])[index])
              for key in ("alpha_stall_deg", "stall_speed_mps")}
    return HudState(
        index=index,
        values=values,
        classes=classes,
        shades=shades,
        integrated_class=CLASS_NAMES[SHADE_CLASS[int(replay.integrated[index])]],
        surfaces=surfaces,
        jammed=jammed,
        limits=limits,
    )


def _class_hex(name: str) -> str:
    return {"green": SHADE_HEX[0], "yellow": SHADE_HEX[1], "red": SHADE_HEX[4],
            "black": SHADE_HEX[6]}[name]


def _draw_attitude(ax, state: HudState) -> None:
    """Horizon, pitch ladder and bank scale, airspeed and AOA boxes (axes units -1..1)."""
    v = state.values
    theta, phi = v["theta_deg"], v["phi_deg"]
    scale = 2.0 / _PITCH_SPAN_DEG
    rot = np.deg2rad(-phi)
    c, s = np.cos(rot), np.sin(rot)

    def to_screen(x, y):
        y = y - theta * scale
        return c * x - s * y, s * x + c * y

    ax.add_patch(Rectangle((-3, -3), 6, 6, color=_SKY, zorder=0))
    ground = [to_screen(x, y) for x, y in ((-4, 0), (4, 0), (4, -8), (-4, -8))]
    ax.add_patch(Polygon(ground, closed=True, color=_GROUND, zorder=1))
    for pitch in range(-30, 35, 5):
        if pitch == 0:
            xs = (-3.0, 3.0)
        else:
            xs = (-0.25, 0.25) if pitch % 10 else (-0.4, 0.4)
        (x0, y0), (x1, y1) = to_screen(xs[0], pitch * scale), to_screen(xs[1], pitch * scale)
        ax.plot([x0, x1], [y0, y1], color=_SYMBOL, lw=1.6 if pitch == 0 else 1.0, zorder=2)
        if pitch and pitch % 10 == 0:
            tx, ty = to_screen(xs[1] + 0.08, pitch * scale)
            ax.text(tx, ty, f"{pitch:d}", color=_SYMBOL, fontsize=8, va="center", zorder=2)
    ax.plot([-0.45, -0.12, -0.06], [0, 0, -0.06], color="#ffd700", lw=3, zorder=5)
    ax.plot([0.45, 0.12, 0.06], [0, 0, -0.06], color="#ffd700", lw=3, zorder=5)
    # Bank scale at the top: ticks every 10 deg to 60, pointer in the bank angle's colour.
    for bank in (-60, -45, -30, -20, -10, 0, 10, 20, 30, 45, 60):
        a = np.deg2rad(90 + bank)
        ax.plot([0.78 * np.cos(a), 0.85 * np.cos(a)], [0.78 * np.sin(a), 0.85 * np.sin(a)],
                color=_SYMBOL, lw=1.2, zorder=4)
    a = np.deg2rad(90 - phi)
    bank_colour = _class_hex(state.classes.get("phi", "green"))
    ax.add_patch(Polygon([(0.76 * np.cos(a), 0.76 * np.sin(a)),
                          (0.68 * np.cos(a + 0.05), 0.68 * np.sin(a + 0.05)),
                          (0.68 * np.cos(a - 0.05), 0.68 * np.sin(a - 0.05))],
                         color=bank_colour, ec="k", zorder=5, gid="bank-pointer"))
    _value_box(ax, (-0.98, -0.08), f"{v['airspeed_mps']:.1f}\nm/s",
               _class_hex(state.classes["airspeed"]), "airspeed-box")
    ax.text(-0.83, 0.12, f"V_c {state.limits['stall_speed_mps']:.1f}", color=_SYMBOL,
            ha="center", fontsize=8, zorder=6)
    _value_box(ax, (0.68, -0.08), f"{v['alpha_deg']:.1f}\ndeg AOA",
               _class_hex(state.classes["alpha"]), "alpha-box")
    ax.text(0.83, 0.12, f"alpha_c {state.limits['alpha_stall_deg']:.1f}", color=_SYMBOL,
            ha="center", fontsize=8, zorder=6)
    warnings = [label for key, label in (("airspeed", "SPEED"), ("alpha", "AOA"),
                                         ("phi", "BANK"), ("theta", "PITCH"), ("nz", "G"))
                if state.classes.get(key, "green") in ("red", "black")]
    if warnings:
        ax.text(0, -0.62, " ".join(warnings), color="#ff2020", ha="center", fontsize=14,
                weight="bold", zorder=6,
                bbox={"facecolor": "black", "edgecolor": "#ff2020", "alpha": 0.8})
    ax.set_xlim(-1.05, 1.05)
    ax.set_ylim(-1.0, 1.0)
    ax.set_aspect("equal")
    ax.axis("off")
    ax.set_title(f"t = {v['time_s']:.1f} s   theta {theta:.1f} deg   phi {phi:.1f} deg   "
                 f"nz {v['nz_g']:.2f} g", color="k", fontsize=10)


def _value_box(ax, corner, text, colour, gid) -> None:
    ax.add_patch(Rectangle(corner, 0.30, 0.16, facecolor=colour, edgecolor="k", lw=1.5,
                           zorder=6, gid=gid))
    brightness = sum(int(colour[i:i + 2], 16) for i in (1, 3, 5)) / 3
    ax.text(corner[0] + 0.15, corner[1] + 0.08, text, ha="center", va="center", fontsize=9,
            color="k" if brightness > 110 else "w", zorder=7, weight="bold")


#: Planform outlines (x to the right, y forward, arbitrary units), by surface.
_PLANFORM = {
    "aileron-left": [(-4.6, -0.9), (-3.4, -0.7), (-3.4, -1.0), (-4.6, -1.15)],
    "aileron-right": [(4.6, -0.9), (3.4, -0.7), (3.4, -1.0), (4.6, -1.15)],
    "flap-left": [(-3.2, -0.65), (-0.6, -0.2), (-0.6, -0.6), (-3.2, -1.0)],
    "flap-right": [(3.2, -0.65), (0.6, -0.2), (0.6, -0.6), (3.2, -1.0)],
    "stabilizer": [(-1.6, -3.3), (1.6, -3.3), (0.3, -2.7), (-0.3, -2.7)],
    "elevator-left": [(-1.6, -3.35), (-0.25, -3.35), (-0.25, -3.65), (-1.5, -3.6)],
    "elevator-right": [(1.6, -3.35), (0.25, -3.35), (0.25, -3.65), (1.5, -3.6)],
    "rudder": [(-0.08, -3.0), (0.08, -3.0), (0.08, -3.9), (-0.08, -3.9)],
}
_PLANFORM_SURFACES = {name.replace("-", "_") for name in _PLANFORM}
_WING = [(-4.8, -0.85), (-0.6, 0.9), (0.6, 0.9), (4.8, -0.85), (4.6, -1.15), (0.6, -0.2),
         (-0.6, -0.2), (-4.6, -1.15)]
_FUSELAGE = [(-0.35, 3.6), (0.35, 3.6), (0.35, -3.4), (0.0, -3.9), (-0.35, -3.4)]


def _draw_icing(ax, state: HudState, shape: str) -> None:
    ax.add_patch(Polygon(_FUSELAGE, color="#bdbdbd", zorder=1))
    ax.add_patch(Polygon(_WING, color="#d9d9d9", zorder=1))
    for surface, outline in _PLANFORM.items():
        colour = ICING_HEX[state.surfaces[surface]]
        ax.add_patch(Polygon(outline, facecolor=colour, edgecolor="k", lw=0.8, zorder=2,
                             gid=f"surface-{surface}"))
        if surface in state.jammed:
            cx, cy = np.mean(outline, axis=0)
            ax.annotate("JAM", (cx, cy), xytext=(cx + np.sign(cx) * 1.6, cy - 0.2),
                        color="#d7301f", ha="center", fontsize=9, weight="bold", zorder=3,
                        arrowprops={"arrowstyle": "->", "color": "#d7301f"})
    handles = [Patch(facecolor=ICING_HEX[k], edgecolor="k", label=label) for k, label in
               (("green", "no icing"), ("yellow", "medium icing (caution)"),
                ("red", "severe icing (warning)"))]
    ax.legend(handles=handles, loc="lower center", ncol=3, fontsize=8, frameon=False,
              bbox_to_anchor=(0.5, -0.08))
    level = icing_level(state.values["eta"])
    message = {"green": "NO ICING", "yellow": "ICING CAUTION", "red": "SEVERE ICING WARNING"}
    parts = " + ".join(SHAPE_PARTS[shape])
    ax.set_title(f"{message[level]}   eta = {state.values['eta']:.3f}   position: {parts}",
                 fontsize=10, color={"green": "#1a7837", "yellow": "#b35806",
                                     "red": "#d7301f"}[level], weight="bold")
    ax.set_xlim(-5.2, 5.2)
    ax.set_ylim(-4.3, 3.9)
    ax.set_aspect("equal")
    ax.axis("off")


def _draw_spectrum(ax, replay: Replay, index: int) -> None:
    from matplotlib.colors import ListedColormap

    cmap = ListedColormap(SHADE_HEX)
    rows = [*replay.spectrum_shades.values(), replay.integrated]
    names = [*replay.labels.values(), "integrated spectrum"]
    t = replay.run.history["time_s"]
    ax.imshow(np.vstack(rows), aspect="auto", cmap=cmap, vmin=-0.5, vmax=len(SHADE_HEX) - 0.5,
              interpolation="nearest", extent=(t[0], t[-1], len(rows) - 0.5, -0.5))
    ax.axvline(t[index], color="#2166ac", lw=2)
    ax.axhline(len(rows) - 1.5, color="white", lw=2)
    ax.set_yticks(range(len(rows)), names, fontsize=8)
    ax.set_xlabel("time (s)")
    ax.set_title("safety spectra of the six parameters (cursor: now)", fontsize=10)
    handles = [Patch(facecolor=SHADE_HEX[i], edgecolor="k", label=name)
               for i, name in enumerate(CLASS_LEGEND)]
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.3, -0.3), ncol=4,
              fontsize=7, frameon=False)


def render_frame(replay: Replay, index: int, path: Path | None = None, dpi: int = 80):
    """Draw the display at frame ``index``; save it as PNG when ``path`` is given.

    Returns
    -------
    (matplotlib.figure.Figure, HudState)
        The figure (closed by the caller) and the state it shows.
    """
    state = hud_state(replay, index)
    fig = plt.figure(figsize=(13, 6.4), dpi=dpi)
    _draw_attitude(fig.add_axes((0.01, 0.03, 0.44, 0.86)), state)
    _draw_icing(fig.add_axes((0.50, 0.50, 0.48, 0.40)), state, replay.run.icing_shape)
    _draw_spectrum(fig.add_axes((0.63, 0.17, 0.35, 0.25)), replay, index)
    fig.suptitle(f"{replay.run.title}: icing indication and warning display", fontsize=12)
    if path is not None:
        fig.savefig(path, dpi=dpi)
    return fig, state


def _png_bytes(replay: Replay, index: int, dpi: int) -> bytes:
    fig, _ = render_frame(replay, index, dpi=dpi)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi)
    plt.close(fig)
    return buffer.getvalue()


def _html_page(title: str, times: list[float], frames: list[bytes]) -> str:
    images = json.dumps([base64.b64encode(f).decode("ascii") for f in frames])
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title>
<style>body{{font-family:system-ui,sans-serif;margin:1rem}} img{{max-width:100%}}</style>
</head><body><h1>{title}</h1>
<label for="t">time <span id="label"></span> s</label>
<input id="t" type="range" min="0" max="{len(frames) - 1}" value="0" style="width:80%">
<div><img id="frame" alt="display frame"></div>
<script>
const frames = {images};
const times = {json.dumps(times)};
const slider = document.getElementById('t');
function show() {{
  document.getElementById('frame').src = 'data:image/png;base64,' + frames[slider.value];
  document.getElementById('label').textContent = times[slider.value].toFixed(1);
}}
slider.addEventListener('input', show);
show();
</script></body></html>"""


def write_hud(run_dir: Path, out_dir: Path, time_s: float | None = None, every_s: float = 5.0,
              palette_name: str = "default") -> Mapping[str, Path]:
    """Write the still frame ``hud-<t>s.png`` and the slider page ``hud.html``.

    Parameters
    ----------
    run_dir : pathlib.Path
        Folder written by ``icerisk fly``.
    out_dir : pathlib.Path
        Output folder (created).
    time_s : float, optional
        Instant of the still frame (s); default the time of the run's maximum angle of attack.
    every_s : float
        Spacing of the frames in the HTML page (s), > 0.

    Returns
    -------
    dict
        ``{"png": path, "html": path}``.
    """
    if not every_s > 0:
        raise HudError(f"--every-s must be > 0 s, got {every_s}")
    run = load_run(run_dir)
    replay = prepare(run, palette_name)
    t = run.history["time_s"]
    index = (int(np.argmax(run.history["alpha_deg"])) if time_s is None
             else frame_index(run, time_s))
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    png = out_dir / f"hud-{t[index]:.1f}s.png"
    fig, _ = render_frame(replay, index, png, dpi=100)
    plt.close(fig)
    step = max(int(round(every_s / float(t[1] - t[0]))), 1) if t.size > 1 else 1
    indices = list(range(0, t.size, step))
    page = _html_page(f"{run.title}: icing display replay", [float(t[i]) for i in indices],
                      [_png_bytes(replay, i, dpi=60) for i in indices])
    html_path = out_dir / "hud.html"
    html_path.write_text(page, encoding="utf-8")
    return {"png": png, "html": html_path}
