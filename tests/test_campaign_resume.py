"""A campaign killed with SIGKILL midway resumes to the database of an uninterrupted run."""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest
from test_campaign import TOY, rows_without_wall_time, toy_scenario

from icerisk.campaign.runner import DATABASE, PoolExecutor, run_campaign

RUNS = 60
SEED = 2
CHILD = f"""
import sys
from pathlib import Path
from test_campaign import TOY, toy_scenario
from icerisk.campaign.runner import PoolExecutor, run_campaign
run_campaign(toy_scenario(), {RUNS}, {SEED}, Path(sys.argv[1]), PoolExecutor(TOY, 2), TOY)
"""


def count_rows(database: Path) -> int:
    if not database.is_file():
        return 0
    try:
        db = sqlite3.connect(f"file:{database}?mode=ro", uri=True, timeout=1.0)
        try:
            return db.execute("SELECT COUNT(*) FROM runs").fetchone()[0]
        finally:
            db.close()
    except sqlite3.OperationalError:  # table not created yet
        return 0


@pytest.mark.slow
def test_sigkill_midway_then_resume_equals_uninterrupted_run(tmp_path, monkeypatch):
    monkeypatch.setenv("TOY_SLEEP_S", "0.05")
    tests_dir = str(Path(__file__).resolve().parent)
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [tests_dir, *filter(None, [os.environ.get("PYTHONPATH")])])}
    folder = tmp_path / "killed"
    child = subprocess.Popen([sys.executable, "-c", CHILD, str(folder)], env=env,
                             start_new_session=True)
    deadline = time.monotonic() + 60.0
    while count_rows(folder / DATABASE) < RUNS // 4:
        assert child.poll() is None, "the campaign ended before it could be killed"
        assert time.monotonic() < deadline, "the campaign made no progress"
        time.sleep(0.02)
    os.killpg(child.pid, signal.SIGKILL)  # the parent and its pool workers, no clean-up
    child.wait()
    killed_at = count_rows(folder / DATABASE)
    assert 0 < killed_at < RUNS

    summary = run_campaign(toy_scenario(), RUNS, SEED, folder, PoolExecutor(TOY, 2), TOY)
    assert summary.skipped == killed_at and summary.flown == RUNS - killed_at
    run_campaign(toy_scenario(), RUNS, SEED, tmp_path / "whole", PoolExecutor(TOY, 2), TOY)
    assert rows_without_wall_time(folder) == rows_without_wall_time(tmp_path / "whole")


@pytest.mark.slow
def test_cli_jsbsim_campaign_killed_and_rerun_equals_uninterrupted(tmp_path):
    from icerisk import scenario as sc

    sets = ["scenario.duration_s=100", "faults.aoa.onset_s=60", "faults.elevator_left.onset_s=60"]
    command = [sys.executable, "-m", "icerisk", "campaign", "paper-case", "--runs", "8",
               "--seed", "8", "--workers", "2", *(f"--set={s}" for s in sets)]
    killed, whole = tmp_path / "killed", tmp_path / "whole"
    child = subprocess.Popen([*command, "--out", str(killed)], start_new_session=True,
                             stdout=subprocess.DEVNULL)
    deadline = time.monotonic() + 120.0
    while count_rows(killed / DATABASE) < 3:
        assert child.poll() is None, "the campaign ended before it could be killed"
        assert time.monotonic() < deadline, "the campaign made no progress"
        time.sleep(0.02)
    os.killpg(child.pid, signal.SIGKILL)
    child.wait()
    assert count_rows(killed / DATABASE) < 8
    for folder in (killed, whole):
        subprocess.run([*command, "--out", str(folder)], check=True, stdout=subprocess.DEVNULL)
    keys = sc.load("paper-case", sets).random_keys()
    assert rows_without_wall_time(killed, keys) == rows_without_wall_time(whole, keys)
    assert len(rows_without_wall_time(whole, keys)) == 8
