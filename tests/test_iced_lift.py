"""The iced lift curve of transport747.xml: zero-lift angle kept by the ice, slope factor, stall
AOA and CLmax from the one curve, and the published iced-wing ranges."""

import numpy as np
import pytest
from scipy.optimize import brentq

from icerisk import envelope

MACH = 0.365
QBAR_PSF = 136.7  # the study point, 3000 m / 120 m/s
K_CL_ALPHA_ALL_ICED = -1.481  # Twin Otter, Bragg et al. AIAA 2000-0360
ETA_TESTED = 0.0675  # the Twin Otter's tested severity


def zero_lift_alpha_deg(flaps_deg: float, eta: float) -> float:
    return brentq(lambda a: envelope.lift_coefficient(flaps_deg, MACH, eta, a, QBAR_PSF),
                  -15.0, 5.0, xtol=1e-10)


# Flaps 25 and 30 are left out: their clean negative stall (24 deg below alpha_c) begins above
# their zero-lift angle, so alpha_0 lies on the plateau (docs/aircraft.md, limitations).
@pytest.mark.parametrize("flaps_deg", [0, 1, 5, 10, 20])
@pytest.mark.parametrize("eta", [0.0675, 0.2, 0.3])
def test_ice_keeps_the_zero_lift_angle(flaps_deg, eta):
    # the lift loss scales the curve about its zero-lift line (Lynch & Khodadoust 2001; Bragg,
    # Broeren & Blumenthal 2005): alpha_0 of the iced curve equals the clean one to the root
    # finder's tolerance
    clean = zero_lift_alpha_deg(flaps_deg, 0.0)
    assert zero_lift_alpha_deg(flaps_deg, eta) == pytest.approx(clean, abs=1e-6)
    # closed form of the clean curve: alpha_0 = -(CL_0 + CL_flap) / CL_alpha; at flaps 10 the
    # XML's CL_0 0.1408 (Mach 0.365), CL_flap 0.30 and slope 5.5128 x 0.93370 /rad (aeroelastic
    # factor at 136.7 psf) give -4.907 deg; 0.005 deg covers the rounding of those inputs
    if flaps_deg == 10:
        assert clean == pytest.approx(-4.907, abs=0.005)


@pytest.mark.parametrize("eta, factor", [(0.03, 1 + 0.03 * K_CL_ALPHA_ALL_ICED),
                                         (ETA_TESTED, 1 + ETA_TESTED * K_CL_ALPHA_ALL_ICED),
                                         (0.3, 1 + ETA_TESTED * K_CL_ALPHA_ALL_ICED)])
def test_attached_flow_slope_is_the_twin_otter_factor_up_to_the_tested_eta(eta, factor):
    # CL_alpha,iced = (1 + eta K) CL_alpha up to eta 0.0675 (-10 %), held beyond it
    alphas = np.array([0.0, 4.0])  # below the stall shape's onset (alpha_c - 4 deg) at eta 0.3
    clean = np.diff(envelope.lift_coefficient(10, MACH, 0.0, alphas, QBAR_PSF))[0]
    iced = np.diff(envelope.lift_coefficient(10, MACH, eta, alphas, QBAR_PSF))[0]
    assert iced / clean == pytest.approx(factor, rel=1e-9)


@pytest.mark.parametrize("flaps_deg", [0, 10, 20])
@pytest.mark.parametrize("eta", [0.0, 0.1, 0.3])
def test_stall_aoa_and_clmax_are_the_peak_of_a_dense_sweep(flaps_deg, eta):
    # an independent dense sweep (0.01 deg) of the same curve: its argmax and max are the
    # envelope's alpha_c and CLmax within the sweep step (CL slope < 0.1 per deg)
    alphas = np.arange(0.0, 25.0, 0.01)
    cl = envelope.lift_coefficient(flaps_deg, MACH, eta, alphas, QBAR_PSF)
    assert envelope.stall_alpha_deg(flaps_deg, MACH, eta) == pytest.approx(
        alphas[np.argmax(cl)], abs=0.01)
    assert envelope.cl_max(flaps_deg, MACH, eta, QBAR_PSF) == pytest.approx(cl.max(),
                                                                            abs=1e-3)


@pytest.mark.parametrize("flaps_deg", [0, 10, 20])
def test_iced_stall_within_the_published_iced_wing_ranges(flaps_deg):
    # Lynch & Khodadoust 2001, Bragg, Broeren & Blumenthal 2005 (ranges as summarised in the
    # project's reference notes): horn and ridge ice cost 40-60 % of Clmax with the stall angle
    # falling from 15-18 deg to about 6-10 deg; leading-edge ice on wings costs 30-50 % of
    # CLmax. eta 0.3 is the seed paper's worst severity.
    clean_alpha = envelope.stall_alpha_deg(flaps_deg, MACH, 0.0)
    iced_alpha = envelope.stall_alpha_deg(flaps_deg, MACH, 0.3)
    loss = 1.0 - (envelope.cl_max(flaps_deg, MACH, 0.3, QBAR_PSF)
                  / envelope.cl_max(flaps_deg, MACH, 0.0, QBAR_PSF))
    assert 6.0 <= iced_alpha <= 10.0
    assert 5.0 <= clean_alpha - iced_alpha <= 12.0  # from 15-18 deg to 6-10 deg
    assert 0.30 <= loss <= 0.60
    # at the tested eta the loss is that of light ice: a few degrees and 10-25 % of CLmax
    tested_loss = 1.0 - (envelope.cl_max(flaps_deg, MACH, ETA_TESTED, QBAR_PSF)
                         / envelope.cl_max(flaps_deg, MACH, 0.0, QBAR_PSF))
    assert 1.0 <= clean_alpha - envelope.stall_alpha_deg(flaps_deg, MACH, ETA_TESTED) <= 3.0
    assert 0.10 <= tested_loss <= 0.25


def test_stall_aoa_follows_the_stall_break_input():
    # alpha_c is read from the curve, not from a formula: moving the break (the curve's input
    # icing/k-alpha-stall-deg) moves the peak by exactly that much
    base = envelope.stall_alpha_deg(10, MACH, 0.2)
    moved = envelope.stall_alpha_deg(10, MACH, 0.2, k_alpha_stall_deg=
                                     envelope.default_k_alpha_stall_deg() + 10.0)
    assert base - moved == pytest.approx(2.0, abs=2 * envelope.ALPHA_TOLERANCE_DEG)
