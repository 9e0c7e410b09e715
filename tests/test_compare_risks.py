"""The comparison's empirical risks use the paper's risk event: either limit exceeded."""

from __future__ import annotations

from dataclasses import dataclass

from icerisk.study.compare import risks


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
