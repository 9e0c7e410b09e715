"""Flight safety windows over command grids: spec files, cells, flights, store, maps.

A window spec (``harness/window/specs/<name>.toml``, found by name like scenarios) holds

* ``[window]``: ``name``, ``title``, ``palette`` (shipped name or path), ``forecast_s`` (the
  forecast interval flown by every cell, s), ``grid`` (default N of the N x N grid);
* ``[base]``: a scenario table (the keys of :data:`icerisk.scenario.FIELDS`, nested as in a
  scenario file) common to every cell: the trimmed start, configuration, faults, autopilot;
* ``[axes.x]`` and ``[axes.y]``: ``field`` (a scenario field), ``low``, ``high``, ``label``
  (with unit): the two commands of the map, each sampled at N equally spaced values;
* ``[panels]``: optional ``rows`` and ``columns``, each ``{field, values, label}``: the
  further dimensions of the domain, drawn as a rows x columns array of 2-D slices;
* ``[controls]``: optional held controls (:data:`CONTROL_FIELDS`), applied by the backend
  right after the trim. An axis or a panel may also vary a control field.

Each cell is one flight of the resolved scenario from the same trimmed start; its time history
over the forecast interval is coloured with the palette and gives the cell's colour fractions
and risk value R (:mod:`icerisk.window.spectrum`).
"""

from __future__ import annotations

import csv
import dataclasses
import itertools
import sqlite3
import sys
import time
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from icerisk import scenario as scenario_mod
from icerisk.campaign import manifest
from icerisk.campaign.lock import FolderLock
from icerisk.campaign.progress import Progress
from icerisk.campaign.runner import DATABASE, batch_size_of
from icerisk.campaign.store import ResultStore
from icerisk.flight.backend import make_backend
from icerisk.native.atmosphere import standard_atmosphere
from icerisk.paths import xml_hashes
from icerisk.window.palette import CLASS_NAMES, PARAMETERS, Palette, PaletteError, load_palette
from icerisk.window.plots import MapPanel, class_thresholds, plot_risk_maps, plot_spectrum
from icerisk.window.spectrum import Spectrum, assess, climb_rate_mps, envelope_references

#: Controls a window may hold from the end of the trim (field: (low, high, meaning)). They are
#: not scenario fields: the JSBSim window backend writes them after the trim.
CONTROL_FIELDS: dict[str, tuple[float, float, str]] = {
    "controls.throttle_norm": (0.0, 1.0, "throttle lever of all four engines (0..1)"),
    "controls.direct_law": (0.0, 1.0, "1: fly in the direct law (fcs/fbw/engaged = 0)"),
}
#: Allowed range of the grid size N (cells per axis).
GRID_RANGE = (2, 101)
#: Allowed range of the forecast interval (s).
FORECAST_RANGE_S = (1.0, 600.0)


class WindowSpecError(ValueError):
    """A window spec that cannot be run; the message names the file, the key and what is allowed."""


@dataclass(frozen=True)
class Axis:
    """One command axis of the map: scenario field, range and label (with unit)."""

    field: str
    low: float
    high: float
    label: str

    def values(self, n: int) -> np.ndarray:
        """Return the ``n`` equally spaced cell-centre values from low to high."""
        return np.linspace(self.low, self.high, n)


@dataclass(frozen=True)
class PanelAxis:
    """A further dimension of the domain: a scenario field and its values (one per panel)."""

    field: str
    values: tuple[float, ...]
    label: str


@dataclass(frozen=True)
class WindowSpec:
    """A validated window spec (see the module docstring)."""

    source: str
    raw: Mapping[str, Any]
    name: str
    title: str
    palette: Palette
    forecast_s: float
    grid: int
    base: scenario_mod.Scenario
    x: Axis
    y: Axis
    rows: PanelAxis | None
    columns: PanelAxis | None
    controls: Mapping[str, float]

    def panel_values(self) -> list[tuple[int, int, dict[str, float]]]:
        """Return ``(row, column, {field: value})`` of every panel, row-major."""
        rows = self.rows.values if self.rows else (None,)
        cols = self.columns.values if self.columns else (None,)
        out = []
        for (i, rv), (j, cv) in itertools.product(enumerate(rows), enumerate(cols)):
            fields = {}
            if self.rows:
                fields[self.rows.field] = rv
            if self.columns:
                fields[self.columns.field] = cv
            out.append((i, j, fields))
        return out

    def panel_title(self, fields: Mapping[str, float]) -> str:
        """Return a panel's title from its panel-axis values."""
        parts = [f"{axis.label} = {fields[axis.field]:g}"
                 for axis in (self.rows, self.columns) if axis is not None]
        return ", ".join(parts) or self.name


@dataclass(frozen=True)
class Cell:
    """One grid cell: its flight index, panel, command coordinates and the scenario to fly."""

    index: int
    panel: int
    panel_row: int
    panel_column: int
    x: float
    y: float
    scenario: scenario_mod.ResolvedScenario


def _number(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not np.isfinite(value):
        raise WindowSpecError(f"{where}: must be a finite number, got {value!r}")
    return float(value)


def _field(value: Any, where: str) -> str:
    if value in CONTROL_FIELDS:
        return value
    if value not in scenario_mod.FIELDS:
        raise WindowSpecError(
            f"{where}: unknown field {value!r}; allowed: a scenario field "
            f"({', '.join(scenario_mod.FIELDS)}) or a control ({', '.join(CONTROL_FIELDS)})"
        )
    if not scenario_mod.FIELDS[value].numeric() and scenario_mod.FIELDS[value].choices is None:
        raise WindowSpecError(f"{where}: field {value!r} is not numeric")
    return value


def _axis(table: Any, where: str) -> Axis:
    if not isinstance(table, dict) or set(table) != {"field", "low", "high", "label"}:
        raise WindowSpecError(f"{where}: must have exactly the keys field, low, high, label")
    low = _number(table["low"], f"{where}.low")
    high = _number(table["high"], f"{where}.high")
    if not low < high:
        raise WindowSpecError(f"{where}: need low < high, got low = {low}, high = {high}")
    return Axis(_field(table["field"], f"{where}.field"), low, high, str(table["label"]))


def _panel_axis(table: Any, where: str) -> PanelAxis:
    if not isinstance(table, dict) or set(table) != {"field", "values", "label"}:
        raise WindowSpecError(f"{where}: must have exactly the keys field, values, label")
    values = table["values"]
    if not isinstance(values, list) or not values:
        raise WindowSpecError(f"{where}.values: must be a non-empty list of numbers")
    numbers = tuple(_number(v, f"{where}.values[{i}]") for i, v in enumerate(values))
    return PanelAxis(_field(table["field"], f"{where}.field"), numbers, str(table["label"]))


def parse_spec(data: Mapping[str, Any], source: str) -> WindowSpec:
    """Validate a window spec read from TOML.

    Raises
    ------
    WindowSpecError
        Naming the file, the key and the allowed values; scenario values are checked by
        :func:`icerisk.scenario.build` for every panel and both ends of both axes, so a value
        out of its allowed range fails here, before any flight.
    """
    unknown = sorted(set(data) - {"window", "base", "axes", "panels", "controls"})
    if unknown:
        raise WindowSpecError(
            f"{source}: unknown top-level keys {unknown}; allowed: axes, base, controls, panels, "
            "window"
        )
    head = data.get("window")
    keys = {"name", "title", "palette", "forecast_s", "grid"}
    if not isinstance(head, dict) or set(head) != keys:
        raise WindowSpecError(f"{source}: [window] must have exactly the keys {sorted(keys)}")
    forecast_s = _number(head["forecast_s"], f"{source}: [window].forecast_s")
    check_forecast(forecast_s, f"{source}: [window].forecast_s")
    grid = head["grid"]
    check_grid(grid, f"{source}: [window].grid")
    try:
        palette = load_palette(head["palette"])
    except PaletteError as exc:
        raise WindowSpecError(f"{source}: [window].palette: {exc}") from exc
    axes = data.get("axes")
    if not isinstance(axes, dict) or set(axes) != {"x", "y"}:
        raise WindowSpecError(f"{source}: [axes] must hold exactly the tables x and y")
    x = _axis(axes["x"], f"{source}: [axes.x]")
    y = _axis(axes["y"], f"{source}: [axes.y]")
    panels = data.get("panels", {})
    if not isinstance(panels, dict) or set(panels) - {"rows", "columns"}:
        raise WindowSpecError(f"{source}: [panels] may hold only the tables rows and columns")
    rows = _panel_axis(panels["rows"], f"{source}: [panels.rows]") if "rows" in panels else None
    columns = (
        _panel_axis(panels["columns"], f"{source}: [panels.columns]")
        if "columns" in panels
        else None
    )
    used = [a.field for a in (x, y, rows, columns) if a is not None]
    if len(set(used)) != len(used):
        raise WindowSpecError(f"{source}: axes and panels must vary different fields, got {used}")
    controls = data.get("controls", {})
    if not isinstance(controls, dict):
        raise WindowSpecError(f"{source}: [controls] must be a table")
    for key, value in controls.items():
        _control(f"controls.{key}", value, f"{source}: [controls].{key}")
    controls = {f"controls.{k}": float(v) for k, v in controls.items()}
    for axis in (x, y, rows, columns):
        if axis is not None and axis.field in controls:
            raise WindowSpecError(f"{source}: {axis.field} is both held in [controls] and varied")
        if axis is not None and axis.field in CONTROL_FIELDS:
            ends = (axis.low, axis.high) if isinstance(axis, Axis) else axis.values
            for v in ends:
                _control(axis.field, v, f"{source}: axis or panel of {axis.field}")
    base_table = data.get("base", {})
    if not isinstance(base_table, dict):
        raise WindowSpecError(f"{source}: [base] must be a scenario table")
    try:
        base = scenario_mod.build(base_table, f"{source} [base]")
    except scenario_mod.ScenarioError as exc:
        raise WindowSpecError(str(exc)) from exc
    spec = WindowSpec(
        source=source,
        raw=dict(data),
        name=str(head["name"]),
        title=str(head["title"]),
        palette=palette,
        forecast_s=forecast_s,
        grid=int(grid),
        base=base,
        x=x,
        y=y,
        rows=rows,
        columns=columns,
        controls=controls,
    )
    for _, _, fields in spec.panel_values():
        for xv, yv in itertools.product((x.low, x.high), (y.low, y.high)):
            try:
                base.resolve(_scenario_part({**fields, x.field: xv, y.field: yv}))
            except scenario_mod.ScenarioError as exc:
                raise WindowSpecError(
                    f"{source}: a grid corner is not a valid flight: {exc}"
                ) from exc
    return spec


def _control(key: str, value: Any, where: str) -> float:
    if key not in CONTROL_FIELDS:
        raise WindowSpecError(f"{where}: unknown control; allowed: {', '.join(CONTROL_FIELDS)}")
    low, high, meaning = CONTROL_FIELDS[key]
    number = _number(value, where)
    if not low <= number <= high:
        raise WindowSpecError(f"{where} = {number}: outside [{low}, {high}] ({meaning})")
    return number


def _scenario_part(draws: Mapping[str, float]) -> dict[str, float]:
    return {k: v for k, v in draws.items() if k not in CONTROL_FIELDS}


def check_grid(grid: Any, where: str) -> None:
    """Raise :class:`WindowSpecError` unless ``grid`` is an int in :data:`GRID_RANGE`."""
    low, high = GRID_RANGE
    if isinstance(grid, bool) or not isinstance(grid, int) or not low <= grid <= high:
        raise WindowSpecError(f"{where}: grid must be an integer in [{low}, {high}], got {grid!r}")


def check_forecast(forecast_s: Any, where: str) -> None:
    """Raise :class:`WindowSpecError` unless the forecast interval lies in its allowed range."""
    low, high = FORECAST_RANGE_S
    if isinstance(forecast_s, bool) or not isinstance(forecast_s, int | float) or not (
        low <= forecast_s <= high
    ):
        raise WindowSpecError(
            f"{where}: forecast interval must be in [{low}, {high}] s, got {forecast_s!r}"
        )


def shipped_windows() -> list[str]:
    """Return the names of the window specs shipped in ``harness/window/specs/``."""
    folder = resources.files("icerisk.window") / "specs"
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))


def spec_path(name_or_path: str | Path) -> Path:
    """Return the file of a shipped window name (``window-case1``) or of a path."""
    path = Path(name_or_path)
    if path.suffix == ".toml" or path.exists():
        if not path.is_file():
            raise WindowSpecError(f"{name_or_path}: window spec file not found")
        return path
    shipped = resources.files("icerisk.window") / "specs" / f"{path.name}.toml"
    if not shipped.is_file():
        raise WindowSpecError(
            f"{name_or_path}: no such window spec file, and not a shipped name; shipped: "
            f"{', '.join(shipped_windows())}"
        )
    return Path(str(shipped))


def load_spec(name_or_path: str | Path) -> WindowSpec:
    """Load and validate a window spec by shipped name or path."""
    path = spec_path(name_or_path)
    try:
        data = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise WindowSpecError(f"{path}: not valid TOML: {exc}") from exc
    return parse_spec(data, str(path))


def cells(spec: WindowSpec, grid: int | None = None, forecast_s: float | None = None) -> list[Cell]:
    """Return every cell of the window, panel by panel, row-major over (y, x) inside a panel.

    Parameters
    ----------
    spec : WindowSpec
    grid : int, optional
        N of the N x N grid (default: the spec's).
    forecast_s : float, optional
        Forecast interval flown by each cell, s (default: the spec's).

    Returns
    -------
    list of Cell
        ``index`` runs 0 .. n_panels * N * N - 1 and is the flight's run index in the store;
        a cell's draws (the store's ``draw.<field>`` columns) are its held controls, its panel
        and axis values and the forecast interval.
    """
    n = spec.grid if grid is None else grid
    check_grid(n, "--grid")
    duration = spec.forecast_s if forecast_s is None else float(forecast_s)
    check_forecast(duration, "--forecast-s")
    xs, ys = spec.x.values(n), spec.y.values(n)
    out = []
    for panel, (i, j, fields) in enumerate(spec.panel_values()):
        for yv, xv in itertools.product(ys, xs):
            index = len(out)
            draws = {
                **spec.controls,
                **fields,
                spec.x.field: float(xv),
                spec.y.field: float(yv),
                "scenario.duration_s": duration,
            }
            resolved = spec.base.resolve(_scenario_part(draws), run_index=index, seed=0)
            resolved = dataclasses.replace(resolved, draws=dict(sorted(draws.items())))
            out.append(Cell(index, panel, i, j, float(xv), float(yv), resolved))
    return out


# --------------------------------------------------------------------------------------------
# Flying the cells: a backend wrapper that keeps the time series the window needs.

#: Key of the record's extremes mapping that carries a cell's window channels from the worker
#: to the parent process (the store does not keep it; see :func:`run_window`).
HISTORY_KEY = "window_history"
#: Time-series columns sent back for each cell, besides the palette's own channels.
CONDITION_CHANNELS = ("time_s", "mach", "eta", "altitude_m")


class WindowBackend:
    """A backend that flies with time series and keeps the channels a safety window needs.

    The campaign executors return only the run record of each flight; this wrapper (built in
    each worker from its spec string) attaches the cell's window channels to the record under
    :data:`HISTORY_KEY`, so the parent process can colour them.

    Parameters
    ----------
    inner : str
        Spec of the backend that flies (``jsbsim``, ``native`` or ``module:factory``).
    """

    def __init__(self, inner: str):
        self.inner = make_backend(inner)
        self.name = f"window[{self.inner.name}]"
        self._channels = tuple(dict.fromkeys((*CONDITION_CHANNELS,
                                              *(c for c, _, _ in PARAMETERS.values()))))

    def fly(self, scenarios, *, timeseries: bool = False):
        """Fly ``scenarios`` with time series; attach the window channels to each record."""
        results = self.inner.fly(scenarios, timeseries=True)
        for result in results:
            if result.timeseries is not None:
                history = {k: np.asarray(result.timeseries[k], dtype=float)
                           for k in self._channels if k in result.timeseries}
                result.record.extremes = {**result.record.extremes, HISTORY_KEY: history}
            if not timeseries:
                result.timeseries = None
        return results


def held_controls_jsbsim():
    """JSBSim backend that applies a cell's held controls (:data:`CONTROL_FIELDS`) after trim."""
    from icerisk.fdm.fly import JSBSimBackend

    class HeldControlsJSBSim(JSBSimBackend):
        """Writes ``controls.*`` of the cell's draws once trimmed, before the first frame."""

        def _fly_frames(self, scenario, theta_trim_deg, channels):
            draws = scenario.draws
            if draws.get("controls.direct_law", 0.0) >= 0.5:
                self.fdm.set("fcs/fbw/engaged", 0.0)
            if "controls.throttle_norm" in draws:
                for engine in range(4):
                    self.fdm.set(f"fcs/throttle-cmd-norm[{engine}]",
                                 draws["controls.throttle_norm"])
            return super()._fly_frames(scenario, theta_trim_deg, channels)

    return HeldControlsJSBSim()


def jsbsim_window_backend() -> WindowBackend:
    """Factory of the window backend over JSBSim (with held controls)."""
    return WindowBackend("icerisk.window.run:held_controls_jsbsim")


class _InnerBatchSize:
    """Class attribute giving the wrapped backend's ``preferred_batch_size`` when it is read."""

    def __init__(self, inner: str):
        self.inner = inner

    def __get__(self, obj, owner) -> int:
        return batch_size_of(self.inner)


class NativeWindowBackend(WindowBackend):
    """Window backend over the native model; the executors pass it batches of its size."""

    preferred_batch_size = _InnerBatchSize("native")

    def __init__(self):
        super().__init__("native")


WINDOW_BACKENDS = {
    "jsbsim": "icerisk.window.run:jsbsim_window_backend",
    "native": "icerisk.window.run:NativeWindowBackend",
}


# --------------------------------------------------------------------------------------------
# Cell results: the colouring of each flight, its table in the campaign database, window.csv.

CELL_TABLE = "window_cells"
CELL_COLUMNS = ("risk", "p_green", "p_yellow", "p_red", "p_black")


@dataclass(frozen=True)
class CellResult:
    """Outcome of one cell: flight status, risk value R and colour fractions (NaN if not flown)."""

    index: int
    status: str
    risk: float
    fractions: dict[str, float]


def assess_cell(
    cell: Cell, record_status: str, history: Mapping[str, np.ndarray] | None, palette: Palette
) -> tuple[CellResult, Spectrum | None]:
    """Colour one cell's flight over the whole forecast interval.

    A flight that ended early (ground impact, non-finite state) is counted deep black for the
    rest of the forecast interval: the cell is lost from then on. A flight without a time
    series (trim failure, error, dead worker) has no R (NaN).
    """
    if history is None or "time_s" not in history or np.asarray(history["time_s"]).size == 0:
        nan = float("nan")
        return CellResult(cell.index, record_status, nan,
                          dict.fromkeys(CLASS_NAMES, nan)), None
    scenario = cell.scenario
    n_full = int(round(scenario.duration_s / scenario.dt_s)) + 1
    channels = dict(history)
    channels["climb_rate_mps"] = climb_rate_mps(channels["time_s"], channels["altitude_m"])
    padded = {k: _pad(np.asarray(v, dtype=float), n_full) for k, v in channels.items()}
    padded["time_s"] = np.arange(n_full) * scenario.dt_s
    references = envelope_references(
        padded, scenario.initial.weight_lbf, scenario.initial.flaps_deg, scenario.icing.shape
    )
    spectrum = assess(padded, palette, references)
    return CellResult(cell.index, record_status, spectrum.risk, spectrum.fractions), spectrum


def _pad(values: np.ndarray, n: int) -> np.ndarray:
    """Extend a channel to ``n`` samples with NaN (coloured deep black), or cut it to ``n``."""
    if values.size >= n:
        return values[:n]
    return np.concatenate([values, np.full(n - values.size, np.nan)])


class CellTable:
    """The ``window_cells`` table (R and colour fractions per run index) of a campaign database.

    It sits next to the store's ``runs`` table in the same SQLite file; a cell counts as done
    when both tables hold it.
    """

    def __init__(self, path: Path):
        self._db = sqlite3.connect(path)
        self._db.execute("PRAGMA journal_mode=WAL")  # as the store: one commit per cell
        self._db.execute("PRAGMA synchronous=NORMAL")
        columns = ", ".join(f"{c} REAL" for c in CELL_COLUMNS)
        self._db.execute(
            f"CREATE TABLE IF NOT EXISTS {CELL_TABLE} (run_index INTEGER PRIMARY KEY, {columns})"
        )
        self._db.commit()

    def put(self, result: CellResult) -> None:
        """Insert or replace one cell's result and commit."""
        values = [result.risk, *(result.fractions[k] for k in CLASS_NAMES)]
        values = [None if not np.isfinite(v) else float(v) for v in values]
        with self._db:
            self._db.execute(
                f"INSERT OR REPLACE INTO {CELL_TABLE} VALUES (?, {', '.join('?' * len(values))})",
                [result.index, *values],
            )

    def get_all(self) -> dict[int, tuple[float, ...]]:
        """Return ``{run_index: (risk, p_green, p_yellow, p_red, p_black)}`` (NaN for NULL)."""
        rows = self._db.execute(f"SELECT * FROM {CELL_TABLE}")
        return {
            int(r[0]): tuple(float("nan") if v is None else float(v) for v in r[1:]) for r in rows
        }

    def close(self) -> None:
        """Close the connection."""
        self._db.close()


# --------------------------------------------------------------------------------------------
# The whole window: manifest, store, flights on the executor, window.csv and the maps.


@dataclass
class WindowOutcome:
    """What :func:`run_window` did: the cells and their results, files written, counts."""

    cells: list[Cell]
    results: dict[int, CellResult]
    files: list[Path]
    flown: int
    skipped: int
    wall_time_s: float


def window_manifest(spec: WindowSpec, palette_data: Mapping[str, Any], n_cells: int, grid: int,
                    forecast_s: float, backend: str) -> dict[str, Any]:
    """Return the folder manifest of a window run (fields of :mod:`icerisk.campaign.manifest`)."""
    return {
        "scenario": {"window": spec.raw, "palette": palette_data, "grid": grid,
                     "forecast_s": forecast_s},
        "root_seed": 0,
        "n_runs": n_cells,
        "sampling_method": "grid",
        "backend": backend,
        "code_version": manifest.code_version(),
        "xml_sha256": xml_hashes(),
        "packages": manifest.package_versions(),
    }


def check_palette_at_start(spec: WindowSpec, cell_list: Sequence[Cell]) -> None:
    """Resolve the palette at the trimmed start of every panel, before any flight.

    Raises
    ------
    icerisk.window.palette.PaletteError
        If a break-point rule gives points out of order at a panel's start condition.
    """
    seen = set()
    for cell in cell_list:
        if cell.panel in seen:
            continue
        seen.add(cell.panel)
        init = cell.scenario.initial
        sound = float(standard_atmosphere(init.altitude_m).speed_of_sound_mps)
        start = {
            "mach": np.array([init.airspeed_mps / sound]),
            "eta": np.array([cell.scenario.icing.eta_final]),
            "altitude_m": np.array([init.altitude_m]),
        }
        refs = envelope_references(
            start, init.weight_lbf, init.flaps_deg, cell.scenario.icing.shape
        )
        spec.palette.break_points(refs, 1)


def run_window(
    spec: WindowSpec,
    out_dir: Path,
    executor,
    backend: str,
    *,
    grid: int | None = None,
    forecast_s: float | None = None,
    stream: TextIO | None = None,
) -> WindowOutcome:
    """Fly every cell of a window into ``out_dir`` (resuming), then write window.csv and maps.

    Parameters
    ----------
    spec : WindowSpec
        The validated window.
    out_dir : pathlib.Path
        Output folder: ``results.sqlite`` (the store's ``runs`` table plus ``window_cells``),
        ``manifest.json``, ``window.csv``, ``window.png`` and one ``spectrum-*.png`` per
        example cell flown in this call.
    executor
        A campaign executor (:mod:`icerisk.campaign.runner`) built for the window backend spec
        :data:`WINDOW_BACKENDS` ``[backend]``.
    backend : str
        ``jsbsim``, ``native`` or a ``module:factory`` spec of a :class:`WindowBackend`.
    grid, forecast_s
        Overrides of the spec's N and forecast interval (s).
    stream : file, optional
        Progress and messages (default ``sys.stderr``).
    """
    start = time.perf_counter()
    stream = sys.stderr if stream is None else stream
    n = spec.grid if grid is None else grid
    duration = spec.forecast_s if forecast_s is None else float(forecast_s)
    cell_list = cells(spec, n, duration)
    check_palette_at_start(spec, cell_list)
    out_dir = Path(out_dir)
    palette_data = tomllib.loads(Path(spec.palette.source).read_text())
    backend_spec = WINDOW_BACKENDS.get(backend, backend)
    with FolderLock(out_dir):  # one writer per folder (a second window is refused)
        for text in manifest.prepare(out_dir, window_manifest(
                spec, palette_data, len(cell_list), n, duration, backend_spec)):
            print(f"warning: {text}", file=stream)
        by_index = {c.index: c for c in cell_list}
        examples = example_cells(spec, cell_list, n)
        spectra: dict[int, Spectrum] = {}
        database = out_dir / DATABASE
        with ResultStore(database, sorted(cell_list[0].scenario.draws)) as store:
            table = CellTable(database)
            try:
                stored = store.done_indices()
                done = stored & set(table.get_all())
                todo = [c.scenario for c in cell_list if c.index not in done]
                progress = Progress(total=len(cell_list), done=len(done), stream=stream)
                for record in executor.run(todo):
                    history = record.extremes.pop(HISTORY_KEY, None)
                    cell = by_index[record.run_index]
                    try:
                        result, spectrum = assess_cell(cell, record.status, history, spec.palette)
                    except (PaletteError, KeyError, ValueError) as exc:
                        raise WindowSpecError(
                            f"{spec.source}: cell {cell.index} ({dict(cell.scenario.draws)}) "
                            f"cannot be coloured: {exc}"
                        ) from exc
                    table.put(result)
                    if record.run_index not in stored:
                        store.add(record)
                    if spectrum is not None and cell.index in examples:
                        spectra[cell.index] = spectrum
                    progress.update(record.status)
                progress.close()
                rows = {r["run_index"]: r["status"] for r in store.rows()}
                results = {
                    i: CellResult(i, rows.get(i, "missing"), v[0], dict(zip(CLASS_NAMES, v[1:],
                                                                            strict=True)))
                    for i, v in table.get_all().items() if i in by_index
                }
            finally:
                table.close()
    files = [write_csv(spec, cell_list, results, out_dir / "window.csv")]
    files.append(plot_window(spec, cell_list, results, n, duration, out_dir / "window.png"))
    for index, spectrum in sorted(spectra.items()):
        cell = by_index[index]
        title = (f"{spec.name}, cell {index}: {spec.panel_title(_panel_fields(spec, cell))}\n"
                 f"{spec.x.label} = {cell.x:g}, {spec.y.label} = {cell.y:g}")
        time_s = np.arange(spectrum.integrated.size) * cell.scenario.dt_s
        files.append(plot_spectrum(time_s, spectrum, spec.palette, title,
                                   out_dir / f"spectrum-cell{index}.png"))
    return WindowOutcome(cell_list, results, files, flown=len(todo),
                         skipped=len(cell_list) - len(todo),
                         wall_time_s=time.perf_counter() - start)


def example_cells(spec: WindowSpec, cell_list: Sequence[Cell], n: int) -> set[int]:
    """Indices of the cells whose spectra are drawn: the centre cell of each panel."""
    per_panel = n * n
    centre = (n // 2) * n + n // 2
    return {p * per_panel + centre for p in range(len(cell_list) // per_panel)}


def _panel_fields(spec: WindowSpec, cell: Cell) -> dict[str, float]:
    return spec.panel_values()[cell.panel][2]


def region_of(risk: float, gains: Mapping[str, float]) -> str:
    """Colour region of a cell: the class whose gain is nearest R ("none" for NaN)."""
    if not np.isfinite(risk):
        return "none"
    return CLASS_NAMES[int(np.searchsorted(class_thresholds(dict(gains)), risk, side="right"))]


def write_csv(spec: WindowSpec, cell_list: Sequence[Cell], results: Mapping[int, CellResult],
              path: Path) -> Path:
    """Write ``window.csv``: one row per cell (coordinates, panel, status, R, fractions, region)."""
    panel_fields = [a.field for a in (spec.rows, spec.columns) if a is not None]
    header = ["cell", "panel", "panel_row", "panel_column", *panel_fields, spec.x.field,
              spec.y.field, "status", "risk", *(f"p_{k}" for k in CLASS_NAMES), "region"]
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(header)
        for cell in cell_list:
            result = results.get(cell.index)
            fields = _panel_fields(spec, cell)
            risk = result.risk if result else float("nan")
            fractions = [result.fractions[k] if result else float("nan") for k in CLASS_NAMES]
            writer.writerow([
                cell.index, cell.panel, cell.panel_row, cell.panel_column,
                *(fields[f] for f in panel_fields), cell.x, cell.y,
                result.status if result else "missing", _fmt(risk), *map(_fmt, fractions),
                region_of(risk, spec.palette.gains),
            ])
    return path


def _fmt(value: float) -> str:
    return "" if not np.isfinite(value) else f"{value:.6g}"


def risk_grids(spec: WindowSpec, cell_list: Sequence[Cell], results: Mapping[int, CellResult],
               n: int) -> list[np.ndarray]:
    """Return each panel's R grid ``(N, N)`` indexed ``[y, x]`` (NaN where no result)."""
    grids = [np.full((n, n), np.nan) for _ in spec.panel_values()]
    for cell in cell_list:
        result = results.get(cell.index)
        if result is not None:
            local = cell.index - cell.panel * n * n
            grids[cell.panel][local // n, local % n] = result.risk
    return grids


def plot_window(spec: WindowSpec, cell_list: Sequence[Cell], results: Mapping[int, CellResult],
                n: int, forecast_s: float, path: Path) -> Path:
    """Draw the R maps of every panel (rows x columns as in the spec)."""
    grids = risk_grids(spec, cell_list, results, n)
    panels = [MapPanel(spec.panel_title(fields), spec.x.values(n), spec.y.values(n), grid)
              for (_, _, fields), grid in zip(spec.panel_values(), grids, strict=True)]
    n_columns = len(spec.columns.values) if spec.columns else len(panels)
    title = f"{spec.title}\n{n} x {n} cells per panel, forecast interval {forecast_s:g} s"
    return plot_risk_maps(panels, spec.palette.gains, spec.x.label, spec.y.label, title, path,
                          n_columns=n_columns)
