"""Shared test configuration: environment, and the shared JSBSim session left as found."""

import os
import sys

import pytest

os.environ.setdefault("JSBSIM_DEBUG", "0")
os.environ.setdefault("MPLBACKEND", "Agg")


def _shared_session():
    """This process's JSBSim session if one exists (never creates one, never imports jsbsim)."""
    module = sys.modules.get("icerisk.fdm.session")
    if module is None or module._SESSION is None or module._SESSION_PID != os.getpid():
        return None
    return module._SESSION


@pytest.fixture(autouse=True)
def _session_left_as_found():
    """Put back, after each test, every session property and initial condition it wrote.

    One JSBSim session serves a whole process (``icerisk.fdm.session.session()``), so a test
    that leaves a pilot input or a fault channel set changes the next test's flight, and the
    suite would pass only in one order. The session remembers the load-time value of every
    property written through it (``_fresh_values``); the values those properties had before the
    test, and the stored initial conditions, are written back after it.
    """
    before = _shared_session()
    values = {name: before.get(name) for name in before._fresh_values} if before else {}
    initial = dict(before._ic) if before else None
    yield
    session = _shared_session()
    if session is None:
        return
    # Properties first written by this test (or all, if the test created the session) go back
    # to their load-time value, which is what they held before it.
    for name, fresh in session._fresh_values.items():
        session.handle(name).set(values.get(name, fresh) if session is before else fresh)
    if session is before:
        session._ic = initial
