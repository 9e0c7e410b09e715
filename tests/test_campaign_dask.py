"""The same campaign on a Dask LocalCluster (loopback) and on the process pool gives equal rows."""

from __future__ import annotations

import pytest

distributed = pytest.importorskip("distributed")

from test_campaign import TOY, rows_without_wall_time, toy_scenario  # noqa: E402

from icerisk.campaign.runner import DaskExecutor, PoolExecutor, run_campaign  # noqa: E402


@pytest.mark.slow
@pytest.mark.dask
def test_dask_local_cluster_equals_process_pool(tmp_path):
    scenario = toy_scenario()
    run_campaign(scenario, 24, 11, tmp_path / "pool", PoolExecutor(TOY, 2), TOY)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as cluster:
        summary = run_campaign(scenario, 24, 11, tmp_path / "dask",
                               DaskExecutor(TOY, cluster.scheduler_address), TOY)
    assert summary.counts == {"ok": 24}
    assert rows_without_wall_time(tmp_path / "dask") == rows_without_wall_time(tmp_path / "pool")


@pytest.mark.slow
@pytest.mark.dask
def test_dask_jsbsim_campaign_equals_process_pool(tmp_path):
    # Each Dask worker process loads its own FDMSession on first use; the rows (except the
    # wall times) must equal those of the process pool to the last digit.
    from icerisk import scenario as sc

    scenario = sc.load("paper-case", ["scenario.duration_s=8", "faults.aoa.onset_s=3",
                                      "faults.elevator_left.onset_s=3"])
    run_campaign(scenario, 4, 21, tmp_path / "pool", PoolExecutor("jsbsim", 2), "jsbsim")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as cluster:
        summary = run_campaign(scenario, 4, 21, tmp_path / "dask",
                               DaskExecutor("jsbsim", cluster.scheduler_address), "jsbsim")
    assert summary.counts == {"ok": 4}
    keys = scenario.random_keys()
    assert rows_without_wall_time(tmp_path / "dask", keys) == \
        rows_without_wall_time(tmp_path / "pool", keys)


@pytest.mark.slow
@pytest.mark.dask
def test_dask_run_that_kills_its_worker_is_recorded_and_the_rest_fly(tmp_path, monkeypatch):
    # allowed-failures 0: Dask gives up on a task at the first worker it kills. The batch that
    # held the culprit is split and flown run by run, so only the culprit is worker_died.
    import dask
    from test_campaign import TOY_BATCHED

    monkeypatch.setenv("TOY_DIE_RUNS", "5")
    scenario = toy_scenario()
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}), \
            distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                     host="127.0.0.1", dashboard_address=None) as cluster:
        summary = run_campaign(scenario, 10, 4, tmp_path / "dask",
                               DaskExecutor(TOY_BATCHED, cluster.scheduler_address), TOY_BATCHED)
    assert summary.counts == {"ok": 9, "worker_died": 1}
    rows = {r["run_index"]: r for r in rows_without_wall_time(tmp_path / "dask")}
    assert rows[5]["status"] == "worker_died" and "KilledWorker" in rows[5]["reason"]
