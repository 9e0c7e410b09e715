"""Icing warning display: what it shows at known states, and that the pixels carry it."""

from __future__ import annotations

import csv
import json

import matplotlib.pyplot as plt
import numpy as np
import pytest

from icerisk import envelope
from icerisk.study.hud import (
    ICING_CAUTION_ETA,
    ICING_HEX,
    ICING_WARNING_ETA,
    HudError,
    frame_index,
    hud_state,
    icing_level,
    load_run,
    prepare,
    render_frame,
    write_hud,
)
from icerisk.window.palette import SHADE_HEX

WEIGHT_LBF, FLAPS_DEG, MACH = 450_000.0, 10.0, 0.3


def _write_run(folder, shape="all"):
    """A 20 s synthetic flight: eta ramps 0 -> 0.3, alpha climbs through the iced stall AOA.

    Alpha is placed relative to the stall AOA of the aircraft model at each instant, so the
    expected colours follow from the palette's break points (alpha_c - 4, -2, 0, +3 deg).
    """
    t = np.arange(0.0, 20.0 + 1e-9, 0.5)
    eta = np.minimum(t / 10.0, 1.0) * 0.3
    alpha_c = envelope.stall_alpha_deg(FLAPS_DEG, MACH, eta, shape=shape)
    offset = np.where(t < 5, -8.0, np.where(t < 10, -3.0, np.where(t < 15, -1.0, 1.0)))
    columns = {
        "time_s": t, "airspeed_mps": np.full_like(t, 125.0), "alpha_deg": alpha_c + offset,
        "theta_deg": np.full_like(t, 5.0), "phi_deg": np.where(t < 15, 0.0, 50.0),
        "nz_g": np.ones_like(t), "altitude_m": np.full_like(t, 3000.0), "eta": eta,
        "mach": np.full_like(t, MACH),
    }
    with (folder / "timeseries.csv").open("w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(columns)
        writer.writerows(zip(*columns.values(), strict=True))
    scenario = {
        "name": "synthetic",
        "initial": {"weight_lbf": WEIGHT_LBF, "flaps_deg": FLAPS_DEG},
        "icing": {"shape": shape},
        "faults": [{"channel": "elevator_left", "mode": "stuck", "value_deg": -10.0,
                    "onset_s": 12.0},
                   {"channel": "aoa", "mode": "bias", "value_deg": -5.0, "onset_s": 12.0}],
    }
    (folder / "summary.json").write_text(json.dumps({"scenario": scenario}))
    return folder


def test_icing_levels_follow_the_documented_thresholds():
    assert icing_level(0.0) == "green"
    assert icing_level(ICING_CAUTION_ETA) == "yellow"
    assert icing_level(ICING_WARNING_ETA - 1e-9) == "yellow"
    assert icing_level(ICING_WARNING_ETA) == "red"


def test_state_at_known_instants(tmp_path):
    replay = prepare(load_run(_write_run(tmp_path)))
    early = hud_state(replay, frame_index(replay.run, 2.0))  # eta 0.06, alpha 8 deg below stall
    assert early.classes["alpha"] == "green"
    assert set(early.surfaces.values()) == {"yellow"}
    assert early.jammed == ()
    mid = hud_state(replay, frame_index(replay.run, 7.0))  # 3 deg below stall: attention
    assert mid.classes["alpha"] == "yellow"
    late = hud_state(replay, frame_index(replay.run, 12.0))  # 1 deg below: danger; jam active
    assert late.classes["alpha"] == "red"
    assert late.surfaces["elevator-left"] == "red"
    assert late.jammed == ("elevator-left",)
    stalled = hud_state(replay, frame_index(replay.run, 18.0))  # past the stall, 50 deg bank
    assert stalled.classes["alpha"] == "black"
    assert stalled.classes["phi"] == "red"  # palette: 45..60 deg bank is danger
    assert stalled.integrated_class == "black"
    np.testing.assert_allclose(
        stalled.limits["alpha_stall_deg"], envelope.stall_alpha_deg(FLAPS_DEG, MACH, 0.3),
        rtol=1e-12)


def test_tail_ice_leaves_the_wing_surfaces_green(tmp_path):
    replay = prepare(load_run(_write_run(tmp_path, shape="tail")))
    state = hud_state(replay, frame_index(replay.run, 20.0))
    assert state.surfaces["aileron-left"] == "green"
    assert state.surfaces["elevator-right"] == "red"


def _pixel(fig, patch, fx=0.5, fy=0.5):
    """RGB (0..255) at the fraction (fx, fy) of a drawn patch's bounding box."""
    fig.canvas.draw()
    buffer = np.asarray(fig.canvas.buffer_rgba())
    bbox = patch.get_window_extent()
    x, y = bbox.x0 + fx * bbox.width, bbox.y0 + fy * bbox.height
    return buffer[int(buffer.shape[0] - y), int(x), :3].astype(int)


def _hex_rgb(colour):
    return np.array([int(colour[i:i + 2], 16) for i in (1, 3, 5)])


def _patch(fig, gid):
    return next(p for ax in fig.axes for p in ax.patches if p.get_gid() == gid)


def test_frame_pixels_show_the_state_colours(tmp_path):
    replay = prepare(load_run(_write_run(tmp_path)))
    fig, state = render_frame(replay, frame_index(replay.run, 18.0), dpi=60)
    try:
        # Sample the value box near a corner, away from its text; tolerance 3/255 allows for
        # antialiasing only (the fill is flat).
        rgb = _pixel(fig, _patch(fig, "alpha-box"), 0.08, 0.15)
        assert np.abs(rgb - _hex_rgb(SHADE_HEX[6])).max() <= 3  # deep black: past the stall
        rgb = _pixel(fig, _patch(fig, "airspeed-box"), 0.08, 0.15)
        # 125 m/s is 1.40 V_c iced and 0.93 of the flap placard speed: green on both sides.
        assert np.abs(rgb - _hex_rgb(SHADE_HEX[0])).max() <= 3
        surface = _patch(fig, "surface-elevator-right")
        assert np.abs(_pixel(fig, surface) - _hex_rgb(ICING_HEX["red"])).max() <= 3
    finally:
        plt.close(fig)


def test_write_hud_outputs_and_errors(tmp_path):
    (tmp_path / "run").mkdir()
    run_dir = _write_run(tmp_path / "run")
    paths = write_hud(run_dir, tmp_path / "out", time_s=18.0, every_s=5.0)
    assert paths["png"].name == "hud-18.0s.png" and paths["png"].stat().st_size > 10_000
    page = paths["html"].read_text()
    assert page.count("iVBORw0KGgo") == 5  # frames at 0, 5, 10, 15, 20 s (PNG signature)
    with pytest.raises(HudError, match="outside the run"):
        write_hud(run_dir, tmp_path / "out", time_s=99.0)
    with pytest.raises(HudError, match="timeseries.csv: missing"):
        load_run(tmp_path)
