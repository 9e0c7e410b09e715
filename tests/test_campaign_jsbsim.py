"""End to end through the CLI with the JSBSim backend: fly, campaign on the pool, export."""

from __future__ import annotations

import csv
import json
import math
import multiprocessing
from concurrent.futures import ProcessPoolExecutor

import pytest

from icerisk import scenario as sc
from icerisk.campaign import sampling
from icerisk.cli.main import main

SHORT = ["--set", "scenario.duration_s=12", "--set", "faults.aoa.onset_s=4",
         "--set", "faults.elevator_left.onset_s=4"]


def test_fly_command_writes_series_summary_and_figure(tmp_path, capsys):
    out = tmp_path / "fig6"
    status = main(["fly", "paper-case", "--set", "icing.eta_final=0.3",
                   "--set", "faults.elevator_left.value_deg=-10", "--set", "pilot.tau_s=0.2",
                   *SHORT, "--out", str(out)])
    assert status == 0
    with open(out / "timeseries.csv") as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == 12 / 0.02 + 1
    for column in ("time_s", "airspeed_mps", "alpha_deg", "alpha_sensed_deg", "theta_deg",
                   "q_deg_s", "nz_g", "altitude_m", "elevator_left_deg", "elevator_right_deg",
                   "stabilizer_deg", "throttle", "eta", "column"):
        assert column in rows[0]
    assert float(rows[-1]["elevator_left_deg"]) == pytest.approx(-10.0, abs=1e-4)
    summary = json.loads((out / "summary.json").read_text())
    record = summary["record"]
    assert record["status"] == "ok"
    speeds = [float(r["airspeed_mps"]) for r in rows]
    # summary.json's V_min is the CSV's minimum (CSV keeps 6 significant digits).
    assert record["v_min_mps"] == pytest.approx(min(speeds), rel=1e-5)
    assert summary["scenario"]["pilot"]["tau_s"] == 0.2
    assert (out / "flight.png").stat().st_size > 20_000
    assert "V_min" in capsys.readouterr().out


def test_fly_command_refuses_a_bad_scenario_before_flying(tmp_path, capsys):
    status = main(["fly", "paper-case", "--set", "faults.elevator_left.value_deg=40",
                   "--out", str(tmp_path / "x")])
    assert status == 2 and not (tmp_path / "x").exists()
    assert "faults.elevator_left.value_deg" in capsys.readouterr().err


def _fly_reversed(seed: int, n: int) -> dict:
    from icerisk.fdm.fly import JSBSimBackend

    scenario = sc.load("paper-case", SHORT[1::2])
    runs = sampling.resolved_runs(scenario, seed, n)[::-1]
    return {r.record.run_index: r.record.to_row() for r in JSBSimBackend().fly(runs)}


def test_pool_campaign_equals_in_process_flights_and_exports(tmp_path, capsys):
    out = tmp_path / "c"
    assert main(["campaign", "paper-case", "--runs", "5", "--seed", "3", "--workers", "2",
                 *SHORT, "--out", str(out)]) == 0
    assert "5 ok" in capsys.readouterr().out
    assert main(["export", str(out), "--csv", str(tmp_path / "runs.csv")]) == 0
    with open(tmp_path / "runs.csv") as handle:
        rows = list(csv.DictReader(handle))
    assert [int(r["run_index"]) for r in rows] == list(range(5))
    # The same draws flown in reverse order on one new process's session: every worker's
    # reused, reset session must give the same numbers to the last digit. (A new process: this
    # one's session has trimmed at other flight conditions in other tests, which changes a
    # trim in its last bit; see docs/harness.md.)
    spawn = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=1, mp_context=spawn) as pool:
        records = pool.submit(_fly_reversed, 3, 5).result()
    for row in rows:
        mine = records[int(row["run_index"])]
        for key in ("v_min_mps", "alpha_max_deg", "altitude_loss_m", "nz_max_g", "seed",
                    "draw.pilot.tau_s"):
            assert float(row[key]) == mine[key] or (math.isnan(mine[key]) and row[key] == "")


def test_campaign_json_prints_one_summary_on_stdout(tmp_path, capsys):
    args = ["campaign", "paper-case", "--runs", "3", "--seed", "2", "--workers", "1", *SHORT,
            "--out", str(tmp_path / "c"), "--json"]
    assert main(args) == 0
    captured = capsys.readouterr()
    summary = json.loads(captured.out)
    assert summary["counts"] == {"ok": 3} and (summary["flown"], summary["skipped"]) == (3, 0)
    assert "3 runs flown now" in captured.err
    assert main(args) == 0  # resumed: nothing to fly
    again = json.loads(capsys.readouterr().out)
    assert (again["flown"], again["skipped"], again["counts"]) == (0, 3, {"ok": 3})
