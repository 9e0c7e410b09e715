"""transport747 ground contacts: the gear carries the aircraft when down, the structure when up."""

import pytest

from icerisk import aircraft
from icerisk.fdm import session as fdm

BOGIES = 5  # nose + two wing + two body main bogies


@pytest.fixture(scope="module")
def session():
    return fdm.session()


def settle(session, gear_down, seconds=3.0):
    session.set_initial_conditions(altitude_ft=20.0, speed_mps=10.0)
    session.reset(aircraft.configuration_properties(564_032, 0.25, 10.0, gear_down))
    session.set_properties({f"fcs/throttle-cmd-norm[{i}]": 0.0 for i in range(4)})
    session.run(int(seconds / session.dt_s))


def test_gear_down_rests_on_the_bogies(session):
    settle(session, gear_down=True)
    assert [session.get(f"gear/unit[{i}]/WOW") for i in range(BOGIES)] == [1.0] * BOGIES
    # level on its gear (nose and main contacts at the same height): within 0.5 deg
    assert abs(session.get("attitude/theta-deg")) < 0.5
    # every bogie is compressed, by less than a foot, and the height has settled (1 cm/s)
    for i in range(BOGIES):
        assert 0.0 < session.get(f"gear/unit[{i}]/compression-ft") < 1.0, i
    height = session.get("position/h-agl-ft")
    session.run(int(1.0 / session.dt_s))
    assert session.get("position/h-agl-ft") == pytest.approx(height, abs=0.033)


def test_gear_up_lands_on_the_structure(session):
    settle(session, gear_down=False, seconds=6.0)
    assert [session.get(f"gear/unit[{i}]/WOW") for i in range(BOGIES)] == [0.0] * BOGIES
    # resting on the outboard pods (110 in below the reference plane) and the tail contact:
    # the CG sits 8-10 ft above the ground instead of 17.6 ft on the gear, and stays there
    # (the stiff structural contacts still rock by a few hundredths of a foot)
    height = session.get("position/h-agl-ft")
    assert 8.0 < height < 10.0, height
    session.run(int(1.0 / session.dt_s))
    assert session.get("position/h-agl-ft") == pytest.approx(height, abs=0.1)
