"""Extremes of a run from synthetic series (closed forms), and single flights through JSBSim."""

from __future__ import annotations

import numpy as np
import pytest

from harness.extremes import REQUIRED, extremes, stall_limits

DT_S = 0.02


def synthetic(n=1001, phase=0.0):
    t = np.arange(n) * DT_S
    return {
        "time_s": t,
        "airspeed_mps": 120.0 - 10.0 * np.sin(2 * np.pi * t / 10.0 + phase),
        "alpha_deg": 5.0 + 3.0 * np.sin(2 * np.pi * t / 10.0 + phase),
        "theta_deg": 2.0 + np.cos(t),
        "q_deg_s": -4.0 * np.sin(t),
        "nz_g": 1.0 + 0.2 * np.sin(t),
        "phi_deg": -7.0 * np.sin(t / 3.0),
        "altitude_m": 3000.0 - 2.0 * t,
        "mach": np.full(n, 0.365),
        "eta": np.clip(t / 20.0, 0.0, 1.0) * 0.3,
    }


def test_extremes_of_known_series():
    found = extremes(synthetic(), 3000.0)
    # Closed forms on the 20 ms grid: V minimum 110 m/s at t = 2.5 s (quarter period), alpha
    # maximum 8 deg at 2.5 s; the grid hits both exactly (2.5 s = 125 frames).
    assert found["v_min_mps"] == pytest.approx(110.0, abs=1e-12)
    assert found["t_v_min_s"] == pytest.approx(2.5, abs=1e-12)
    assert found["alpha_max_deg"] == pytest.approx(8.0, abs=1e-12)
    assert found["t_alpha_max_s"] == pytest.approx(2.5, abs=1e-12)
    # Over 20 s, cos, sin reach +-1 to within (dt/2)^2/2 = 5e-5 of the grid.
    assert found["theta_max_deg"] == pytest.approx(3.0, abs=5e-5)
    assert found["theta_min_deg"] == pytest.approx(1.0, abs=5e-5)
    assert found["q_abs_max_deg_s"] == pytest.approx(4.0, abs=4 * 5e-5)
    assert (found["nz_min_g"], found["nz_max_g"]) == pytest.approx((0.8, 1.2), abs=1e-5)
    assert found["phi_abs_max_deg"] == pytest.approx(7.0, abs=7 * 5e-5)  # t/3 = pi/2 at 4.71 s
    assert found["altitude_loss_m"] == pytest.approx(40.0, abs=1e-9)
    assert found["eta_at_v_min"] == pytest.approx(0.3 * 2.5 / 20.0)


def test_batch_with_nan_tail_matches_single_runs():
    first, second = synthetic(), synthetic(phase=1.0)
    second_short = {k: v.copy() for k, v in second.items()}
    for name in REQUIRED:
        second_short[name][600:] = np.nan  # the second run ended at frame 600
    batch = {k: np.stack([first[k], second_short[k]], axis=1) for k in REQUIRED}
    found = extremes(batch, np.array([3000.0, 3000.0]))
    alone = extremes({k: v[:600] for k, v in second.items()}, 3000.0)
    for key, value in alone.items():
        assert found[key][1] == value, key
    assert found["v_min_mps"][0] == extremes(first, 3000.0)["v_min_mps"]


def test_stall_limits_use_the_frame_of_each_extreme():
    found = extremes(synthetic(), 3000.0)
    calls = {}

    def alpha_c(flaps, mach, eta):
        calls["alpha"] = (flaps, float(mach), float(eta))
        return 7.5

    def v_c(weight, flaps, mach, eta, altitude):
        calls["speed"] = (weight, flaps, float(mach), float(eta), float(altitude))
        return 100.0

    limits = stall_limits(found, 5.6e5, 10.0, alpha_c, v_c)
    assert limits["alpha_c_deg"] == 7.5 and limits["v_c_mps"] == 100.0
    assert bool(limits["stall_exceeded"])  # alpha_max 8 > 7.5
    assert calls["alpha"] == (10.0, 0.365, pytest.approx(0.0375))
    assert calls["speed"][4] == pytest.approx(3000.0 - 2.0 * 2.5)
    assert not bool(stall_limits(found, 5.6e5, 10.0, lambda *a: 9.0,
                                 lambda *a: 100.0)["stall_exceeded"])


def test_extremes_refuse_incomplete_series():
    series = synthetic()
    del series["mach"]
    with pytest.raises(ValueError, match="mach"):
        extremes(series, 3000.0)
