"""The JSBSim spot-check of a native campaign: same draws, per-draw differences stated."""

from __future__ import annotations

import shutil
import sqlite3

import pytest

from icerisk import scenario as sc
from icerisk.campaign import spotcheck
from icerisk.campaign.runner import SerialExecutor, run_campaign

SETS = ["scenario.duration_s=12", "icing.tmax_s=8", "faults.aoa.onset_s=8",
        "faults.elevator_left.onset_s=8"]


@pytest.fixture(scope="module")
def native_campaign(tmp_path_factory):
    folder = tmp_path_factory.mktemp("native") / "campaign"
    scenario = sc.load("paper-case", SETS)
    run_campaign(scenario, 12, 3, folder, SerialExecutor("native"), "native",
                 stream=open("/dev/null", "w"))
    return folder, scenario


def test_the_sample_is_seeded_and_inside_the_campaign():
    a = spotcheck.sample_indices(3000, 10, 7)
    assert a == spotcheck.sample_indices(3000, 10, 7) and len(set(a)) == 10
    assert all(0 <= i < 3000 for i in a) and a != spotcheck.sample_indices(3000, 10, 8)
    assert spotcheck.sample_indices(4, 10, 0) == [0, 1, 2, 3]


@pytest.mark.slow
def test_native_runs_agree_with_jsbsim_on_the_same_draws(native_campaign):
    folder, scenario = native_campaign
    result = spotcheck.spot_check(folder, scenario, 12, 3, SerialExecutor("jsbsim"), k=4)
    assert result["n_checked"] == 4 and result["status_agree"]
    # the largest paired differences measured over 3000 paper-case runs (docs/native-model.md):
    # 0.16 m/s in V_min and 0.029 deg in alpha_max (the pilot and the jam amplify round-off)
    assert result["max_abs_diff"]["v_min_mps"] < 0.16
    assert result["max_abs_diff"]["alpha_max_deg"] < 0.03
    assert result["within_tolerance"]
    assert (folder / spotcheck.SPOTCHECK).is_file()
    assert "agrees" in spotcheck.summary_line(result)


@pytest.mark.slow
def test_a_native_record_off_by_a_metre_per_second_is_reported(native_campaign, tmp_path):
    shared, scenario = native_campaign
    folder = tmp_path / "campaign"  # a copy: the other tests read the shared campaign
    shutil.copytree(shared, folder)
    index = spotcheck.sample_indices(12, 4, 3)[0]
    db = sqlite3.connect(folder / "results.sqlite")
    db.execute("UPDATE runs SET v_min_mps = v_min_mps + 1.0 WHERE run_index = ?", (index,))
    db.commit()
    db.close()
    result = spotcheck.spot_check(folder, scenario, 12, 3, SerialExecutor("jsbsim"), k=4)
    assert result["max_abs_diff"]["v_min_mps"] == pytest.approx(1.0, abs=0.05)
    assert not result["within_tolerance"] and "DISAGREES" in spotcheck.summary_line(result)


@pytest.mark.slow
def test_a_native_campaign_command_reports_its_spot_check(tmp_path, capsys):
    from icerisk.cli.main import main

    args = ["campaign", "paper-case", *[f"--set={s}" for s in SETS], "--runs", "6",
            "--backend", "native", "--workers", "1", "--spot-check", "2", "--out",
            str(tmp_path / "c")]
    assert main(args) == 0
    assert "JSBSim spot-check of 2 runs" in capsys.readouterr().out
    assert (tmp_path / "c" / spotcheck.SPOTCHECK).is_file()
