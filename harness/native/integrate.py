"""Classical fourth-order Runge-Kutta step (the seed paper's integrator, dt = 0.02 s)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np


def rk4_step(
    derivative: Callable[[np.ndarray], np.ndarray], state: np.ndarray, dt_s: float
) -> tuple[np.ndarray, list[np.ndarray]]:
    """Advance ``state`` by one classical RK4 step of ``dt_s`` seconds.

    Parameters
    ----------
    derivative : callable
        ``f(state) -> d(state)/dt`` (autonomous: time-varying inputs are held over the step,
        as a zero-order hold of the commands written once per frame).
    state : numpy.ndarray
        State at the start of the step, any shape.
    dt_s : float
        Step (s).

    Returns
    -------
    new_state : numpy.ndarray
        ``x + dt/6 (k1 + 2 k2 + 2 k3 + k4)``.
    stages : list of numpy.ndarray
        The four stage derivatives ``[k1, k2, k3, k4]``.
    """
    k1 = derivative(state)
    k2 = derivative(state + (0.5 * dt_s) * k1)
    k3 = derivative(state + (0.5 * dt_s) * k2)
    k4 = derivative(state + dt_s * k3)
    return state + (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4), [k1, k2, k3, k4]
