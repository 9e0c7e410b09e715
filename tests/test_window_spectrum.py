"""Safety spectrum colouring, integration, colour fractions and R against hand-worked cases."""

import numpy as np
import pytest

from icerisk.window.palette import (
    BLACK_DEEP,
    BLACK_LIGHT,
    GREEN,
    RED_DARK,
    RED_LIGHT,
    YELLOW_DARK,
    YELLOW_LIGHT,
    Breaks,
    parse_palette,
)
from icerisk.window.spectrum import (
    assess,
    colour_fractions,
    colour_parameter,
    integrate_spectrum,
    risk_value,
)

G, YL, YD, RL, RD, BL, BD = (
    GREEN,
    YELLOW_LIGHT,
    YELLOW_DARK,
    RED_LIGHT,
    RED_DARK,
    BLACK_LIGHT,
    BLACK_DEEP,
)


def _const(points, n):
    return np.tile(np.asarray(points, dtype=float), (n, 1))


def test_alpha_high_side_walks_through_every_shade():
    # alpha_c = 14 deg, points alpha_c + [-4, -2, 0, 3] = 10, 12, 14, 17 deg. Hand-worked:
    # 5 -> green, 10 (on a) -> dark yellow, 11 -> dark yellow, 12.5 -> dark red,
    # 14 (at stall) -> light black, 16.9 -> light black, 17 -> deep black, 25 -> deep black.
    alpha = np.array([5.0, 10.0, 11.0, 12.5, 14.0, 16.9, 17.0, 25.0])
    breaks = Breaks(low=None, high=_const([10.0, 12.0, 14.0, 17.0], alpha.size))
    expected = [G, YD, YD, RD, BL, BL, BD, BD]
    assert colour_parameter(alpha, breaks).tolist() == expected


def test_both_sides_of_airspeed():
    # V_c = 60 m/s: low points 0.9, 1.0, 1.15, 1.3 V_c = 54, 60, 69, 78 m/s.
    # V_MO = 200 m/s: high points 0.95, 1.0, 1.08, 1.15 V_MO = 190, 200, 216, 230 m/s.
    v = np.array([120.0, 78.0, 70.0, 65.0, 59.0, 50.0, 189.9, 195.0, 205.0, 220.0, 231.0])
    n = v.size
    breaks = Breaks(
        low=_const([54.0, 60.0, 69.0, 78.0], n), high=_const([190.0, 200.0, 216.0, 230.0], n)
    )
    expected = [G, YL, YL, RL, BL, BD, G, YD, RD, BL, BD]
    assert colour_parameter(v, breaks).tolist() == expected


def test_time_varying_break_points_follow_the_reference():
    # Same alpha 12 deg at both instants; stall AOA drops from 18 to 13 deg with ice:
    # clean points 14, 16, 18, 21 -> green; iced 9, 11, 13, 16 -> dark red.
    alpha = np.array([12.0, 12.0])
    high = np.array([[14.0, 16.0, 18.0, 21.0], [9.0, 11.0, 13.0, 16.0]])
    assert colour_parameter(alpha, Breaks(low=None, high=high)).tolist() == [G, RD]


def test_nan_is_deep_black():
    breaks = Breaks(low=None, high=_const([1.0, 2.0, 3.0, 4.0], 2))
    assert colour_parameter(np.array([0.0, np.nan]), breaks).tolist() == [G, BD]


def test_integrated_spectrum_takes_the_worst_shade_at_each_instant():
    shades = {
        "alpha": np.array([G, YD, G, RD, BL, G], dtype=np.int8),
        "airspeed": np.array([G, G, RL, YL, BD, G], dtype=np.int8),
        "phi": np.array([G, YL, YD, G, RL, BL], dtype=np.int8),
    }
    # instant by instant: G; YD (tie with YL -> first parameter); RL; RD; BD; BL.
    assert integrate_spectrum(shades).tolist() == [G, YD, RL, RD, BD, BL]


def test_colour_fractions_and_risk_value_for_known_fractions():
    spectrum = np.array([G] * 5 + [YL, YD] + [RD] * 2 + [BD], dtype=np.int8)
    fractions = colour_fractions(spectrum)
    assert fractions == {"green": 0.5, "yellow": 0.2, "red": 0.2, "black": 0.1}
    gains = {"green": 0.0, "yellow": 0.25, "red": 0.5, "black": 1.0}
    # R = 0.5*0 + 0.2*0.25 + 0.2*0.5 + 0.1*1 = 0.25 exactly (binary-exact up to rounding).
    assert risk_value(fractions, gains) == pytest.approx(0.25, rel=1e-12)


def test_risk_value_rejects_fractions_that_do_not_sum_to_one():
    with pytest.raises(ValueError, match="sum to 1"):
        risk_value({"green": 0.5, "yellow": 0.2, "red": 0.2, "black": 0.0}, {})


def _palette():
    return parse_palette(
        {
            "gains": {"green": 0.0, "yellow": 0.25, "red": 0.5, "black": 1.0},
            "parameters": {
                "alpha": {
                    "high": {
                        "rule": "offset",
                        "reference": "alpha_stall_deg",
                        "points": [-4.0, -2.0, 0.0, 3.0],
                    }
                },
                "phi": {
                    "low": {"rule": "absolute", "points": [-67.0, -60.0, -45.0, -35.0]},
                    "high": {"rule": "absolute", "points": [35.0, 45.0, 60.0, 67.0]},
                },
            },
        },
        "test.toml",
    )


def test_assess_hand_worked_flight():
    # 8 instants, alpha_c 15 deg (points 11, 13, 15, 18). Per instant:
    # alpha   : 5 G | 11.5 YD | 13.5 RD | 16 BL | 5 G  | 5 G  | 5 G   | 5 G
    # phi     : 0 G | 0 G     | 0 G     | 0 G   | 40 YD| -50 RL| -70 BD| 30 G
    # xi      : G   | YD      | RD      | BL    | YD   | RL   | BD    | G
    # P_g 2/8, P_y 2/8, P_r 2/8, P_b 2/8 -> R = (0 + 0.25 + 0.5 + 1) / 4 = 0.4375.
    history = {
        "alpha_deg": np.array([5.0, 11.5, 13.5, 16.0, 5.0, 5.0, 5.0, 5.0]),
        "phi_deg": np.array([0.0, 0.0, 0.0, 0.0, 40.0, -50.0, -70.0, 30.0]),
    }
    result = assess(history, _palette(), {"alpha_stall_deg": np.full(8, 15.0)})
    assert result.integrated.tolist() == [G, YD, RD, BL, YD, RL, BD, G]
    assert result.fractions == {"green": 0.25, "yellow": 0.25, "red": 0.25, "black": 0.25}
    assert result.risk == pytest.approx(0.4375, rel=1e-12)


def test_assess_names_a_missing_channel():
    with pytest.raises(KeyError, match="phi_deg"):
        assess({"alpha_deg": np.zeros(3)}, _palette(), {"alpha_stall_deg": np.full(3, 15.0)})
