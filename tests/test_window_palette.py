"""Palette TOML: the shipped file loads, a bad file fails with an error naming file and key."""

import numpy as np
import pytest

from icerisk.window.palette import PARAMETERS, REFERENCES, PaletteError, load_palette

GOOD_SIDE = 'rule = "offset"\nreference = "alpha_stall_deg"\npoints = [-4.0, -2.0, 0.0, 3.0]\n'
GAINS = "[gains]\ngreen = 0.0\nyellow = 0.3\nred = 0.6\nblack = 1.0\n"


def _write(tmp_path, text):
    path = tmp_path / "my-palette.toml"
    path.write_text(text)
    return path


def test_shipped_palette_has_six_parameters_from_the_envelope():
    palette = load_palette("default")
    names = [p.name for p in palette.parameters]
    assert {"alpha", "airspeed", "theta", "phi", "nz"} <= set(names)
    assert len(names) >= 6
    # alpha and airspeed break points must come from the envelope, not typed-in values.
    by_name = {p.name: p for p in palette.parameters}
    assert by_name["alpha"].high.reference == "alpha_stall_deg"
    assert by_name["airspeed"].low.reference == "stall_speed_mps"
    assert by_name["airspeed"].high.reference == "max_operating_speed_mps"
    assert by_name["nz"].high.reference == "nz_limit_max_g"
    assert palette.references_needed <= set(REFERENCES)


def test_shipped_palette_resolves_against_the_reference_quantities():
    palette = load_palette("default")
    refs = {
        "alpha_stall_deg": np.array([16.0, 12.0]),
        "stall_speed_mps": np.array([70.0, 80.0]),
        "max_operating_speed_mps": np.array([200.0, 200.0]),
        "nz_limit_max_g": np.array([2.5, 2.5]),
        "nz_limit_min_g": np.array([-1.0, -1.0]),
    }
    breaks = palette.break_points(refs, 2)
    # alpha high = alpha_c + [-4, -2, 0, 3]
    np.testing.assert_allclose(breaks["alpha"].high, [[12, 14, 16, 19], [8, 10, 12, 15]])
    # airspeed low = V_c * [0.9, 1.0, 1.15, 1.3]
    np.testing.assert_allclose(breaks["airspeed"].low[1], [72.0, 80.0, 92.0, 104.0])
    # nz high = 2.5 * [0.6, 0.8, 1.0, 1.5] = 1.5, 2.0, 2.5, 3.75 (limit and ultimate load)
    np.testing.assert_allclose(breaks["nz"].high[0], [1.5, 2.0, 2.5, 3.75])
    np.testing.assert_allclose(breaks["nz"].low[0], [-1.5, -1.0, -0.5, -0.2])


@pytest.mark.parametrize(
    ("body", "pattern"),
    [
        (
            '[parameters.alpha.high]\nrule = "offset"\nreference = "alpha_stall_deg"\n'
            "points = [-2.0, -4.0, 0.0, 3.0]\n",
            r"\[parameters\.alpha\.high\]\.points: break points out of order",
        ),
        (
            f"[parameters.altitude.high]\n{GOOD_SIDE}",
            r"\[parameters\.altitude\]: unknown parameter 'altitude'; allowed: \['airspeed'",
        ),
        (
            '[parameters.alpha.high]\nrule = "offset"\nreference = "alpha_max_deg"\n'
            "points = [-4.0, -2.0, 0.0, 3.0]\n",
            r"\.reference: unknown reference quantity 'alpha_max_deg'; allowed: \['alpha_stall",
        ),
        (
            '[parameters.alpha.high]\nrule = "ratio"\nreference = "alpha_stall_deg"\n'
            "points = [-4.0, -2.0, 0.0, 3.0]\n",
            r"\[parameters\.alpha\.high\]\.rule: must be one of \['offset', 'scale', 'absolute'\]",
        ),
        (
            '[parameters.alpha.high]\nrule = "offset"\nreference = "alpha_stall_deg"\n'
            "points = [-4.0, 0.0, 3.0]\n",
            r"\.points: must be a list of 4 numbers",
        ),
        (
            '[parameters.alpha.top]\nrule = "absolute"\npoints = [1.0, 2.0, 3.0, 4.0]\n',
            r"\[parameters\.alpha\]: must hold a 'low' and/or a 'high' table",
        ),
        (
            '[parameters.phi.low]\nrule = "absolute"\npoints = [-60.0, -45.0, -35.0, 40.0]\n'
            '[parameters.phi.high]\nrule = "absolute"\npoints = [35.0, 45.0, 60.0, 67.0]\n',
            r"\[parameters\.phi\]: low-side d exceeds high-side a",
        ),
    ],
)
def test_bad_palette_file_names_file_key_and_allowed_values(tmp_path, body, pattern):
    path = _write(tmp_path, GAINS + body)
    with pytest.raises(PaletteError, match=pattern) as info:
        load_palette(path)
    assert "my-palette.toml" in str(info.value)


def test_gains_out_of_order_are_rejected(tmp_path):
    text = "[gains]\ngreen = 0.0\nyellow = 0.7\nred = 0.6\nblack = 1.0\n"
    path = _write(tmp_path, text + f"[parameters.alpha.high]\n{GOOD_SIDE}")
    with pytest.raises(PaletteError, match=r"\[gains\]: need 0 <= green <= yellow <= red <= black"):
        load_palette(path)


def test_scale_rule_on_a_negative_reference_fails_at_resolution(tmp_path):
    # nz_min = -1 g scaled by increasing factors gives decreasing points: must be an error.
    body = (
        '[parameters.nz.low]\nrule = "scale"\nreference = "nz_limit_min_g"\n'
        "points = [0.5, 1.0, 1.5, 2.0]\n"
    )
    palette = load_palette(_write(tmp_path, GAINS + body))
    with pytest.raises(PaletteError, match=r"\[parameters\.nz\.low\]: resolved break points"):
        palette.break_points({"nz_limit_min_g": np.array([-1.0])}, 1)


def test_unknown_shipped_name_lists_the_shipped_palettes():
    with pytest.raises(PaletteError, match=r"shipped palettes: \[.*'default'"):
        load_palette("no-such-palette")


def test_every_parameter_name_has_channel_label_and_unit():
    for name, (channel, label, unit) in PARAMETERS.items():
        assert channel.endswith(("_deg", "_mps", "_g")), name
        assert label and unit
