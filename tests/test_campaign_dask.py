"""The same campaign on a Dask LocalCluster (loopback) and on the process pool gives equal rows."""

from __future__ import annotations

import pytest

distributed = pytest.importorskip("distributed")

from test_campaign import TOY, rows_without_wall_time, toy_scenario  # noqa: E402

from harness.campaign import DaskExecutor, PoolExecutor, run_campaign  # noqa: E402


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
