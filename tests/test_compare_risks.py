"""The comparison: the paper's risk event (either limit exceeded); records in draw order on any
executor, so the result does not depend on the worker count."""

from __future__ import annotations

import io
from dataclasses import dataclass

import pytest

from icerisk.study.compare import fly_all, risks, run_compare


@dataclass
class _Record:
    status: str
    v_min_mps: float
    alpha_max_deg: float

    def to_row(self) -> dict:
        return {"v_min_mps": self.v_min_mps, "v_c_mps": 100.0,
                "alpha_max_deg": self.alpha_max_deg, "alpha_c_deg": 14.0}


def test_joint_event_is_the_union_of_the_two_exceedances():
    records = [
        _Record("ok", 99.0, 10.0),   # speed only
        _Record("ok", 110.0, 15.0),  # stall only
        _Record("ok", 95.0, 16.0),   # both
        _Record("ok", 120.0, 8.0),   # neither
        _Record("error", 50.0, 30.0),  # not ok: left out
    ]
    result = risks(records)
    assert result["n_ok"] == 4
    assert (result["speed"]["k"], result["stall"]["k"], result["joint"]["k"]) == (2, 2, 3)
    assert result["joint"]["p"] == 0.75


@dataclass
class _Run:
    run_index: int


@dataclass
class _Flown:
    run_index: int
    status: str = "ok"


class _ReversingExecutor:
    """Yields the records in reverse order, as a pool may when later batches finish first."""

    def __init__(self):
        self.asked = []

    def run(self, scenarios):
        self.asked = [s.run_index for s in scenarios]
        return iter([_Flown(s.run_index) for s in reversed(scenarios)])


def test_records_come_back_in_draw_order_whatever_the_executor_order():
    executor = _ReversingExecutor()
    stream = io.StringIO()
    records, shown = fly_all("jsbsim", [_Run(i) for i in range(5)], 0, executor, stream)
    assert executor.asked == [0, 1, 2, 3, 4]
    assert [r.run_index for r in records] == [0, 1, 2, 3, 4] and shown == []


@pytest.mark.slow
def test_comparison_does_not_depend_on_the_worker_count(tmp_path):
    """Same draws, 1 and 2 workers: identical records, hence identical tests and risks."""
    tiny = ["scenario.duration_s=30", "icing.tmax_s=15", "faults.aoa.onset_s=15",
            "faults.elevator_left.onset_s=15"]
    one = run_compare("paper-case", tiny, 30, 3, tmp_path / "w1", overlay=1, workers=1,
                      stream=io.StringIO())
    two = run_compare("paper-case", tiny, 30, 3, tmp_path / "w2", overlay=1, workers=2,
                      stream=io.StringIO())
    for key in ("v_min_mps", "alpha_max_deg"):
        assert one[key]["ks_statistic"] == two[key]["ks_statistic"]
        assert one[key]["qq_jsbsim"] == two[key]["qq_jsbsim"]
    assert one["risk"] == two["risk"] and one["status"] == two["status"]
    assert two["executor"] == {"jsbsim": "2 workers", "native": "2 workers"}
