"""transport747 engines: JT9D-3 thrust lapse and spool rates against their closed form."""

import pytest

from icerisk.fdm import session as fdm

STATIC_THRUST_LBF = 43_500.0  # JT9D-3 (transport-747.md [V])
IDLE_N2, MAX_N2 = 60.0, 100.0
N2_SPOOL_UP_PCT_S, N2_SPOOL_DOWN_PCT_S = 5.7, 8.0
SL_DENSITY_SLUG_FT3 = 0.0023768924


def full_thrust_fraction(mach: float, sigma: float) -> float:
    """Design lapse of Engines/JT9D-3.xml: sigma^0.75 (1 - 0.45 M + 0.25 M^2)."""
    return sigma**0.75 * (1.0 - 0.45 * mach + 0.25 * mach**2)


@pytest.fixture(scope="module")
def session():
    return fdm.session()


def set_throttles(session, value):
    session.set_properties({f"fcs/throttle-cmd-norm[{i}]": value for i in range(4)})


def test_spool_down_and_up_times(session):
    session.set_initial_conditions(altitude_ft=10_000.0, mach=0.4)
    session.reset()
    set_throttles(session, 0.0)
    session.run(int(6.0 / session.dt_s))  # 40 %N2 at 8 %/s: 5 s to idle
    assert session.get("propulsion/engine[0]/n2") == pytest.approx(IDLE_N2, abs=1e-9)
    set_throttles(session, 1.0)
    start, reached = session.sim_time_s, None
    while reached is None and session.sim_time_s - start < 10.0:
        session.step()
        if session.get("propulsion/engine[0]/n2") >= MAX_N2 - 1e-9:
            reached = session.sim_time_s - start
    # idle to full at 5.7 %/s: 40 / 5.7 = 7.02 s, to within one frame
    assert reached == pytest.approx((MAX_N2 - IDLE_N2) / N2_SPOOL_UP_PCT_S, abs=session.dt_s)


@pytest.mark.parametrize("altitude_ft, mach", [(10_000.0, 0.3), (10_000.0, 0.4),
                                               (3000 / 0.3048, 0.365), (20_000.0, 0.5),
                                               (35_000.0, 0.8), (100.0, 0.25)])
def test_full_throttle_thrust_lapse(session, altitude_ft, mach):
    session.set_initial_conditions(altitude_ft=altitude_ft, mach=mach)
    session.reset()
    set_throttles(session, 1.0)
    session.run(int(1.0 / session.dt_s))  # the reset leaves N2 at 100: 1 s settles the spool
    assert session.get("propulsion/engine[0]/n2") == pytest.approx(MAX_N2, abs=1e-9)
    sigma = session.get("atmosphere/rho-slugs_ft3") / SL_DENSITY_SLUG_FT3
    expected = full_thrust_fraction(session.get("velocities/mach"), sigma) * STATIC_THRUST_LBF
    # the engine tables sample the closed form every 0.2 Mach and 10,000 ft; bilinear
    # interpolation of sigma^0.75 between nodes is within 1.5 % of it
    for engine in range(4):
        thrust = session.get(f"propulsion/engine[{engine}]/thrust-lbs")
        assert thrust == pytest.approx(expected, rel=0.015), (
            f"engine {engine}: {thrust:.0f} lbf vs {expected:.0f} lbf "
            f"({100 * (thrust / expected - 1):+.2f} %)")


def test_seventy_percent_at_ten_thousand_feet(session):
    # reference: about 0.69-0.70 of static thrust available at 10,000 ft (about 30,000 lbf)
    session.set_initial_conditions(altitude_ft=10_000.0, mach=0.3)
    session.reset()
    set_throttles(session, 1.0)
    session.run(int(1.0 / session.dt_s))
    fraction = session.get("propulsion/engine[1]/thrust-lbs") / STATIC_THRUST_LBF
    assert 0.68 <= fraction <= 0.72, fraction
