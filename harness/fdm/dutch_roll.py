"""Closed-loop Dutch roll of the aircraft with its normal law, from a simulated rudder doublet.

JSBSim's linearisation (``icerisk modes``, :func:`icerisk.fdm.trim.modes`) takes the rigid-body
states only: the control-system states (the yaw damper's washout, the actuators) are not in
its state vector, so it gives the open-loop (bare-airframe) modes. The closed-loop Dutch roll is
measured here instead: the aircraft is trimmed at a point, the normal law (and with it the yaw
damper, ``systems/yaw-damper.xml``) is engaged, a rudder-pedal doublet is flown, and the
sideslip response after the doublet is fitted by least squares with a damped sinusoid plus a
linear drift (the slow roll and spiral motion)::

    beta(t) = A exp(-sigma t) cos(omega_d t + phi) + c0 + c1 t

giving sigma = zeta wn, omega_d = wn sqrt(1 - zeta^2) (a log-decrement fit of every peak at
once). With the damper failed (``fault/yaw-damper/mode`` = 1) the fit reproduces the
linearised Dutch roll (tests/test_yaw_damper.py).
"""

from __future__ import annotations

import warnings

import numpy as np
from scipy.optimize import OptimizeWarning, curve_fit

from icerisk.fdm.trim import _trim_session

#: Pedal doublet: amplitude (pedal fraction; 1 = 25 deg of rudder) and duration of each half (s).
DOUBLET_PEDAL = 0.08
DOUBLET_HALF_S = 2.0
#: Sideslip record fitted: from the end of the doublet, this long (s).
FIT_WINDOW_S = 30.0

#: Starting frequencies of the fit (rad/s) and the lowest frequency accepted as an oscillation.
START_OMEGAS_RAD_S = (0.3, 0.6, 1.0, 1.5, 2.0)
MIN_OMEGA_RAD_S = 0.05

#: MIL-F-8785C level-1 Dutch-roll minima, class III, flight-phase categories B and C.
LEVEL1_CLASS3 = {"zeta": 0.08, "zeta_wn_rad_s": 0.15, "wn_rad_s": 0.4}


def _damped(t, amplitude, sigma, omega, phase, c0, c1):
    return amplitude * np.exp(-sigma * t) * np.cos(omega * t + phase) + c0 + c1 * t


def fit_damped_oscillation(time_s: np.ndarray, signal: np.ndarray) -> dict:
    """Fit ``A exp(-sigma t) cos(omega_d t + phi) + c0 + c1 t`` to a record.

    Parameters
    ----------
    time_s : numpy.ndarray
        Sample times (s), increasing.
    signal : numpy.ndarray
        The record (any unit).

    Returns
    -------
    dict
        ``wn_rad_s`` (undamped natural frequency), ``zeta`` (damping ratio), ``sigma_1_s``
        (zeta wn), ``omega_d_rad_s`` and ``rms_residual`` (unit of the signal).

    Raises
    ------
    ValueError
        If the record is too short, or no damped oscillation fits it (residual over 20 % of
        the amplitude, or frequency below ``MIN_OMEGA_RAD_S``).
    """
    t = np.asarray(time_s, dtype=float) - float(time_s[0])
    y = np.asarray(signal, dtype=float)
    if t.size < 20 or t.size != y.size:
        raise ValueError("icerisk.fdm.dutch_roll: need at least 20 samples of equal-length "
                         "time and signal")
    trend = np.polyval(np.polyfit(t, y, 1), t)
    amplitude0 = float(np.max(np.abs(y - trend)))
    best = None
    # Starting values over a grid (a well-damped record may cross its trend only once or twice)
    for omega0 in START_OMEGAS_RAD_S:
        for sigma0 in (0.02, 0.2, 0.6):
            for phase0 in (0.0, np.pi / 2, np.pi, -np.pi / 2):
                try:
                    with warnings.catch_warnings():  # the covariance is not used
                        warnings.simplefilter("ignore", OptimizeWarning)
                        params, _ = curve_fit(_damped, t, y, maxfev=20_000, p0=(
                            amplitude0, sigma0, omega0, phase0, float(trend[0]), 0.0))
                except RuntimeError:
                    continue
                rms = float(np.sqrt(np.mean((_damped(t, *params) - y) ** 2)))
                if best is None or rms < best[1]:
                    best = (params, rms)
    if best is None:
        raise ValueError("icerisk.fdm.dutch_roll: the damped-sinusoid fit did not converge")
    (_, sigma, omega, _, _, _), rms = best
    omega = abs(float(omega))
    if omega < MIN_OMEGA_RAD_S or rms > 0.2 * amplitude0:
        raise ValueError(f"icerisk.fdm.dutch_roll: no damped oscillation fits the record "
                         f"(omega_d {omega:.3g} rad/s, rms residual {rms:.3g} of {amplitude0:.3g})")
    wn = float(np.hypot(sigma, omega))
    return {"wn_rad_s": wn, "zeta": float(sigma) / wn, "sigma_1_s": float(sigma),
            "omega_d_rad_s": omega, "rms_residual": rms}


def closed_loop_dutch_roll(*, eta: float = 0.0, icing_shape: str = "all",
                           yaw_damper: bool = True, properties: dict | None = None,
                           altitude_m: float | None = None, speed_mps: float | None = None,
                           flaps_deg: float | None = None,
                           weight_lbf: float | None = None) -> dict:
    """Measure the Dutch roll with the normal law engaged, from a rudder-pedal doublet.

    Parameters
    ----------
    eta : float
        Constant icing severity factor, 0..0.4.
    icing_shape : {"all", "tail", "wing"}
        Published set of icing factors K.
    yaw_damper : bool
        False fails the yaw damper from t = 0 (``fault/yaw-damper/mode`` = 1).
    properties : dict, optional
        Further JSBSim properties written after the trim (e.g. yaw-damper gains
        ``fcs/yd/param/...``).
    altitude_m, speed_mps, flaps_deg, weight_lbf : float, optional
        Trim point; each defaults to the study point of :mod:`icerisk.aircraft`.

    Returns
    -------
    dict
        The :func:`fit_damped_oscillation` result of the sideslip after the doublet, with
        ``meets_level1`` (all three MIL-F-8785C level-1 class III minima met), ``time_s`` and
        ``beta_deg`` (the fitted record) and ``max_rudder_yd_deg`` (largest yaw-damper demand).
    """
    fdm, _ = _trim_session(altitude_m, speed_mps, None, None, flaps_deg, weight_lbf, None,
                                None, eta, icing_shape, strict=True)
    fdm.set_properties({"fcs/fbw/engaged": 1.0, "fault/yaw-damper/mode":
                        0.0 if yaw_damper else 1.0, "fault/yaw-damper/onset-s": 0.0,
                        **(properties or {})})
    dt = fdm.get("simulation/dt")
    start = fdm.sim_time_s
    frames = int(round((2 * DOUBLET_HALF_S + FIT_WINDOW_S) / dt))
    times, betas, rudder_yd = [], [], []
    for _ in range(frames):
        elapsed = fdm.sim_time_s - start
        pedal = (DOUBLET_PEDAL if elapsed < DOUBLET_HALF_S else
                 -DOUBLET_PEDAL if elapsed < 2 * DOUBLET_HALF_S else 0.0)
        fdm.set("pilot/pedal-norm", pedal)
        fdm.step()
        times.append(fdm.sim_time_s - start)
        betas.append(fdm.get("aero/beta-deg"))
        rudder_yd.append(fdm.get("fcs/yd/rudder-cmd-deg"))
    times, betas = np.asarray(times), np.asarray(betas)
    after = times >= 2 * DOUBLET_HALF_S
    result = fit_damped_oscillation(times[after], betas[after])
    result["meets_level1"] = bool(result["zeta"] >= LEVEL1_CLASS3["zeta"]
                                  and result["sigma_1_s"] >= LEVEL1_CLASS3["zeta_wn_rad_s"]
                                  and result["wn_rad_s"] >= LEVEL1_CLASS3["wn_rad_s"])
    result["time_s"] = times[after]
    result["beta_deg"] = betas[after]
    result["max_rudder_yd_deg"] = float(np.max(np.abs(rudder_yd)))
    return result


def main() -> None:
    """Print the closed-loop Dutch roll at the study point, clean and iced, damper on and off."""
    print("eta   damper  wn_rad_s  zeta   zeta*wn  level1  max_yd_rudder_deg")
    for eta in (0.0, 0.1, 0.2, 0.3):
        for damper in (False, True):
            r = closed_loop_dutch_roll(eta=eta, yaw_damper=damper)
            print(f"{eta:4.2f}  {'on ' if damper else 'off'}     {r['wn_rad_s']:.3f}    "
                  f"{r['zeta']:.3f}  {r['sigma_1_s']:.3f}    {str(r['meets_level1']):5s}   "
                  f"{r['max_rudder_yd_deg']:.2f}")


if __name__ == "__main__":
    main()
