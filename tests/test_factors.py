"""The check of the paper's finding (risk grows with the number of factors) on known tables."""

from __future__ import annotations

from icerisk.study.factors import COMBINATIONS, monotonicity


def _records(p_by_name, width=0.001):
    return [{"name": c.name, "factors": list(c.factors),
             "risk": {key: {"p": p_by_name[c.name], "ci_low": p_by_name[c.name] - width,
                            "ci_high": p_by_name[c.name] + width}
                      for key in ("v_min", "alpha_max", "joint", "empirical")}}
            for c in COMBINATIONS]


def test_strictly_growing_risk_with_separated_intervals():
    p = {"baseline": 0.001, "icing": 0.01, "icing-aoa": 0.02, "icing-jam": 0.03,
         "icing-aoa-jam": 0.05}
    verdict = monotonicity(_records(p))["joint"]
    assert verdict == {"holds": True, "strict": True, "separated": True, "violations": []}


def test_equal_risks_hold_but_not_strictly():
    p = {"baseline": 0.0, "icing": 0.01, "icing-aoa": 0.01, "icing-jam": 0.02,
         "icing-aoa-jam": 0.02}
    verdict = monotonicity(_records(p))["joint"]
    assert verdict["holds"] and not verdict["strict"] and not verdict["separated"]


def test_a_smaller_risk_with_more_factors_is_a_violation():
    p = {"baseline": 0.0, "icing": 0.03, "icing-aoa": 0.01, "icing-jam": 0.04,
         "icing-aoa-jam": 0.05}
    verdict = monotonicity(_records(p))["joint"]
    assert not verdict["holds"]
    assert verdict["violations"] == ["icing-aoa 0.01 < icing 0.03"]


def test_overlapping_intervals_are_not_separated():
    p = {"baseline": 0.001, "icing": 0.002, "icing-aoa": 0.003, "icing-jam": 0.004,
         "icing-aoa-jam": 0.005}
    verdict = monotonicity(_records(p, width=0.01))["joint"]
    assert verdict["strict"] and not verdict["separated"]
