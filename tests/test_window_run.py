"""Window specs, cells, envelope references, and small JSBSim windows (monotonicity, resume)."""

from __future__ import annotations

import csv
import dataclasses
import tomllib

import numpy as np
import pytest

from icerisk.campaign.runner import SerialExecutor
from icerisk.cli.main import main
from icerisk.native.atmosphere import standard_atmosphere
from icerisk.window.run import (
    WINDOW_BACKENDS,
    WindowSpecError,
    assess_cell,
    cells,
    held_controls_jsbsim,
    load_spec,
    parse_spec,
    region_of,
    run_window,
    spec_path,
)
from icerisk.window.spectrum import cas_to_tas_mps, max_operating_speed_mps

CASE1 = tomllib.loads(spec_path("window-case1").read_text())


def _spec_with(**changes):
    data = {k: dict(v) if isinstance(v, dict) else v for k, v in CASE1.items()}
    for dotted, value in changes.items():
        table, key = dotted.rsplit(".", 1)
        node = data
        for part in table.split("."):
            node[part] = dict(node.get(part, {}))
            node = node[part]
        node[key] = value
    return data


@pytest.mark.parametrize(
    ("changes", "pattern"),
    [
        ({"axes.x.field": "autopilot.pitch_cmd_deg"},
         r"\[axes\.x\]\.field: unknown field 'autopilot\.pitch_cmd_deg'; allowed: a scenario"),
        ({"axes.y.low": 70.0}, r"\[axes\.y\]: need low < high"),
        ({"window.grid": 1}, r"\[window\]\.grid: grid must be an integer in \[2, 101\]"),
        ({"window.palette": "no-such"}, r"\[window\]\.palette: palette 'no-such': no such file"),
        ({"window.forecast_s": 0.0}, r"forecast interval must be in \[1\.0, 600\.0\] s"),
        ({"controls.throttle_norm": 1.5},
         r"\[controls\]\.throttle_norm = 1\.5: outside \[0\.0, 1\.0\]"),
        ({"axes.y.high": 80.0},
         r"a grid corner is not a valid flight: .*autopilot\.phi_cmd_deg = 80\.0 is outside"),
    ],
)
def test_bad_window_spec_names_file_and_key(changes, pattern):
    with pytest.raises(WindowSpecError, match=pattern) as info:
        parse_spec(_spec_with(**changes), "my-window.toml")
    assert "my-window.toml" in str(info.value)


def test_shipped_windows_cells_carry_their_coordinates():
    case1 = load_spec("window-case1")
    grid = cells(case1, grid=3, forecast_s=5.0)
    assert len(grid) == 3 * 2 * 3 * 3  # three V_c x clean/iced panels of 3 x 3 cells
    last = grid[-1].scenario
    assert last.autopilot.engaged and last.autopilot.theta_cmd_deg == 20.0
    assert last.autopilot.phi_cmd_deg == 60.0 and last.icing.eta_final == 0.3
    assert last.duration_s == 5.0 and last.run_index == len(grid) - 1
    case2 = load_spec("window-case2")
    cell = cells(case2, grid=2)[-1]
    right = cell.scenario.fault("elevator_right")
    assert (right.mode, right.value_deg) == ("stuck", 15.0)
    assert cell.scenario.fault("elevator_left").value_deg == 10.0
    assert cell.scenario.draws["controls.throttle_norm"] == 1.0
    assert cell.scenario.draws["controls.direct_law"] == 1.0


def test_cas_to_tas_limits():
    # ISA sea level: CAS = TAS by definition (the tiny error is the rounded a0 = 340.294 m/s).
    assert cas_to_tas_mps(np.array([150.0]), np.array([0.0]))[0] == pytest.approx(150.0, rel=1e-6)
    # Low speed: compressibility is negligible (< 0.05 % at Mach 0.1), so TAS = CAS / sqrt(sigma).
    sigma = standard_atmosphere(3000.0).density_kgpm3 / standard_atmosphere(0.0).density_kgpm3
    tas = cas_to_tas_mps(np.array([30.0]), np.array([3000.0]))[0]
    expected = 30.0 / np.sqrt(sigma)
    assert abs(tas / expected - 1.0) < 2e-3, f"relative error {tas / expected - 1.0:.2e}"


def test_max_operating_speed_switches_from_vmo_to_mmo_with_altitude():
    speed = max_operating_speed_mps(0.0, np.array([3000.0, 11000.0]))
    sound = standard_atmosphere(np.array([3000.0, 11000.0])).speed_of_sound_mps
    assert speed[0] < 0.92 * sound[0]  # low altitude: VMO (365 KCAS) governs
    assert speed[1] == pytest.approx(0.92 * sound[1], rel=1e-12)  # FL360: MMO governs


def test_short_flight_counts_the_lost_remainder_as_deep_black():
    spec = load_spec("window-case1")
    cell = cells(spec, grid=2, forecast_s=10.0)[0]  # 501 samples at 50 Hz
    t = np.arange(100) * 0.02
    history = {  # a quiet, all-green flight that stops after 100 samples (e.g. ground impact)
        "time_s": t, "alpha_deg": np.full(100, 3.0), "airspeed_mps": np.full(100, 120.0),
        "theta_deg": np.full(100, 3.0), "phi_deg": np.zeros(100), "nz_g": np.ones(100),
        "altitude_m": np.full(100, 3000.0), "mach": np.full(100, 0.365), "eta": np.zeros(100),
    }
    result, spectrum = assess_cell(cell, "ground_impact", history, spec.palette)
    assert spectrum.integrated.size == 501
    assert result.fractions["green"] == pytest.approx(100 / 501, rel=1e-12)
    assert result.fractions["black"] == pytest.approx(401 / 501, rel=1e-12)
    assert result.risk == pytest.approx(401 / 501, rel=1e-12)  # V_g = 0, V_b = 1


def test_region_is_the_class_of_the_nearest_gain():
    gains = {"green": 0.0, "yellow": 1 / 3, "red": 2 / 3, "black": 1.0}
    assert [region_of(r, gains) for r in (0.0, 0.16, 0.17, 0.6, 0.84, 1.0)] == [
        "green", "green", "yellow", "red", "black", "black"]
    assert region_of(float("nan"), gains) == "none"


def _read(path):
    with open(path) as handle:
        return list(csv.DictReader(handle))


def _small_window(tmp_path):
    """3 x 3 window at V_c = 115 m/s, eta 0, 0.15, 0.3, inside the domain where more ice must
    mean more risk: climbs and level flight (theta_c 0..15 deg) at banks inside the normal range
    (phi_c 0..30 deg). Outside it the full case-1 window has honest exceptions: in a dive
    (theta_c = -10 deg) the iced aircraft's extra drag lowers the overspeed, and at 45-60 deg
    bank the iced aircraft's slower roll spends less time at high bank (docs/safety-window.md).
    """
    data = _spec_with(**{"axes.x.low": 0.0, "axes.x.high": 15.0, "axes.y.high": 30.0,
                         "window.forecast_s": 20.0})
    data["panels"] = {"columns": {"field": "icing.eta_final", "values": [0.0, 0.15, 0.3],
                                  "label": "eta"}}
    data["base"] = {**data["base"], "autopilot": {"engaged": True, "airspeed_cmd_mps": 115.0}}
    return parse_spec(data, str(tmp_path / "small.toml"))


@pytest.mark.slow
def test_iced_risk_is_never_below_clean_and_green_area_shrinks(tmp_path):
    spec = _small_window(tmp_path)
    out = tmp_path / "out"
    executor = SerialExecutor(WINDOW_BACKENDS["jsbsim"])
    first = run_window(spec, out, executor, "jsbsim", grid=3)
    assert first.flown == 27 and first.skipped == 0
    rows = _read(out / "window.csv")
    assert len(rows) == 27 and {r["status"] for r in rows} == {"ok"}
    for row in rows:  # the CSV's R is the gain-weighted sum of its own fractions
        fractions = [float(row[f"p_{k}"]) for k in ("green", "yellow", "red", "black")]
        assert sum(fractions) == pytest.approx(1.0, abs=1e-5)
        weighted = np.dot(fractions, [0.0, 1 / 3, 2 / 3, 1.0])
        assert float(row["risk"]) == pytest.approx(weighted, abs=1e-5)  # 6 printed digits
    by_eta = {}
    for row in rows:
        key = (row["autopilot.theta_cmd_deg"], row["autopilot.phi_cmd_deg"])
        by_eta.setdefault(float(row["icing.eta_final"]), {})[key] = float(row["risk"])
    etas = sorted(by_eta)
    for lighter, heavier in zip(etas, etas[1:], strict=False):
        for key, risk in by_eta[lighter].items():
            # exact inequality: more ice must not make a cell safer on this grid
            assert by_eta[heavier][key] >= risk - 1e-9, (key, lighter, heavier)
    green = [sum(region_of(r, spec.palette.gains) == "green" for r in by_eta[e].values())
             for e in etas]
    assert green[0] > green[-1] and all(b <= a for a, b in zip(green, green[1:], strict=False))
    # resume: nothing is flown again and the same table comes out
    second = run_window(spec, out, executor, "jsbsim", grid=3)
    assert second.flown == 0 and second.skipped == 27
    assert _read(out / "window.csv") == rows


@pytest.mark.slow
def test_window_command_end_to_end(tmp_path, capsys):
    out = tmp_path / "case2"
    status = main(["window", "window-case2", "--out", str(out), "--grid", "2",
                   "--forecast-s", "5", "--workers", "2"])
    assert status == 0, capsys.readouterr().err
    rows = _read(out / "window.csv")
    assert len(rows) == 9 * 4
    assert all(row["risk"] != "" for row in rows)
    assert (out / "window.png").stat().st_size > 10_000
    printed = capsys.readouterr().out
    assert "window-case2: 36 cells, 36 flown now" in printed


def test_window_command_rejects_a_bad_grid(tmp_path, capsys):
    status = main(["window", "window-case1", "--out", str(tmp_path / "x"), "--grid", "1"])
    assert status == 2
    assert "--grid: grid must be an integer in [2, 101], got 1" in capsys.readouterr().err


def test_held_controls_reach_the_aircraft():
    # Case 2 cell: left elevator jammed at -10 deg, right elevator held at +5 deg, throttle 0.2,
    # direct law. The recorded surfaces and throttle must show exactly the held values (the
    # stuck channel sits after the actuator), and the stabilizer must stay at its trim angle.
    spec = load_spec("window-case2")
    cell = next(c for c in cells(spec, grid=3, forecast_s=3.0)
                if c.x == 0.0 and c.y == 0.5 and c.panel == 0)
    draws = {**cell.scenario.draws, "controls.throttle_norm": 0.2,
             "faults.elevator_right.value_deg": 5.0}
    right = dataclasses.replace(cell.scenario.fault("elevator_right"), value_deg=5.0)
    faults = tuple(right if f.channel == "elevator_right" else f for f in cell.scenario.faults)
    flown = dataclasses.replace(cell.scenario, faults=faults, draws=draws)
    result = held_controls_jsbsim().fly([flown], timeseries=True)[0]
    assert result.record.status == "ok", result.record.reason
    series = result.timeseries
    after = series["time_s"] >= 0.5
    np.testing.assert_allclose(series["elevator_left_deg"][after], -10.0, atol=1e-9)
    np.testing.assert_allclose(series["elevator_right_deg"][after], 5.0, atol=1e-9)
    # the engine's throttle position follows the lever within its own lag; by 2 s it is there
    np.testing.assert_allclose(series["throttle"][series["time_s"] >= 2.0], 0.2, atol=1e-3)
    stabilizer = series["stabilizer_deg"]
    assert np.ptp(stabilizer) < 1e-9, "the direct law must leave the stabilizer at its trim"


class _StopAfter:
    """Executor that yields the first ``n`` records of the real one, then stops (a kill)."""

    def __init__(self, inner, n):
        self.inner, self.n = inner, n

    def run(self, scenarios):
        for k, record in enumerate(self.inner.run(scenarios)):
            if k == self.n:
                raise KeyboardInterrupt
            yield record


@pytest.mark.slow
def test_interrupted_window_resumes_without_losing_or_repeating_a_cell(tmp_path):
    spec = _small_window(tmp_path)
    out = tmp_path / "out"
    serial = SerialExecutor(WINDOW_BACKENDS["jsbsim"])
    with pytest.raises(KeyboardInterrupt):
        run_window(spec, out, _StopAfter(serial, 5), "jsbsim", grid=2, forecast_s=2.0)
    resumed = run_window(spec, out, serial, "jsbsim", grid=2, forecast_s=2.0)
    assert (resumed.flown, resumed.skipped) == (12 - 5, 5)
    assert sorted(resumed.results) == list(range(12))
    fresh = run_window(spec, tmp_path / "fresh", serial, "jsbsim", grid=2, forecast_s=2.0)
    assert {i: r.risk for i, r in resumed.results.items()} == {
        i: r.risk for i, r in fresh.results.items()}  # deterministic flights: same R


@pytest.mark.slow
@pytest.mark.dask
def test_window_on_dask_equals_the_process_pool(tmp_path):
    # The same window on a Dask LocalCluster and on the pool: every cell's R and fractions equal
    # to the last digit (deterministic flights; only the executor differs).
    distributed = pytest.importorskip("distributed")
    from icerisk.campaign.runner import DaskExecutor, PoolExecutor

    spec = _small_window(tmp_path)
    backend = WINDOW_BACKENDS["jsbsim"]
    pool = run_window(spec, tmp_path / "pool", PoolExecutor(backend, 2), "jsbsim", grid=2,
                      forecast_s=2.0)
    assert pool.flown == 12
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as cluster:
        dask = run_window(spec, tmp_path / "dask", DaskExecutor(backend, cluster.scheduler_address),
                          "jsbsim", grid=2, forecast_s=2.0)
    assert dask.flown == 12
    assert _read(tmp_path / "dask" / "window.csv") == _read(tmp_path / "pool" / "window.csv")
