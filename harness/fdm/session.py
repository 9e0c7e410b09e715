"""JSBSim session: load the aircraft once, initial conditions, reset, trim, step, linearisation.

This is the only module of the project that imports :mod:`jsbsim`. One :class:`FDMSession`
(one ``FGFDMExec``) lives in a process; it is reused across runs through :meth:`FDMSession.reset`.

Integrator choice (frame ``dt = 0.02 s``; written at load and after every reset)
-----------------------------------------------------------------------------
All four JSBSim integrators (rotational and translational rates, attitude quaternion and
position) are set to third-order Adams-Bashforth (``simulation/integrator/* = 4``):

* accuracy: a 60 s free response of the transport747 trimmed at 3000 m / 120 m/s and
  disturbed (alpha and theta 3 deg off trim, p, q, r of 0.05, 0.03, 0.02 rad/s), flown at
  20 ms and compared with the same flight at 0.5 ms, has a maximum alpha error of 0.0012 deg
  and roll-angle error of 0.0002 deg with AB3, against 0.0015 / 0.0007 deg with AB2,
  0.017 / 0.049 deg with JSBSim's default set (Euler for the rotational rate and attitude),
  0.021 / 0.056 deg with Euler throughout and 0.042 / 0.117 deg with JSBSim's trapezoidal
  scheme; AB4 gives the same errors as AB3 (the rest is the frame time of the FCS filters);
* stability: AB3 is stable for ``|lambda| dt < 0.545`` on the negative real axis and for
  ``|omega| dt < 0.72`` on the imaginary axis, i.e. for real modes faster than the
  aircraft's (|lambda| < 27 rad/s) and lightly damped oscillations up to 36 rad/s. AB2 is
  marginally unstable on the imaginary axis and AB4 only covers |lambda| < 15 rad/s;
* JSBSim has no Runge-Kutta scheme (Euler, trapezoidal and Adams-Bashforth 2-5 only).

Quiet operation
---------------
``JSBSIM_DEBUG`` is forced to ``0`` before the executive is built and the JSBSim logger is
set to ``FATAL``, so worker processes print nothing.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import jsbsim
import numpy as np

from icerisk.paths import AIRCRAFT_NAME, jsbsim_root

#: Default frame time (s): 50 Hz, as in the seed paper.
DEFAULT_DT_S = 0.02

#: JSBSim integrator code of third-order Adams-Bashforth (see the module docstring).
ADAMS_BASHFORTH_3 = 4
INTEGRATOR_PROPERTIES = (
    "simulation/integrator/rate/rotational",
    "simulation/integrator/rate/translational",
    "simulation/integrator/position/rotational",
    "simulation/integrator/position/translational",
)

FT_PER_M = 1.0 / 0.3048
PA_PER_PSF = 47.88025898
#: Largest absolute body-axis acceleration residual accepted as a converged trim
#: (ft/s^2, rad/s^2). JSBSim's own longitudinal trim tolerances are 1e-3 ft/s^2 and
#: 1e-4 rad/s^2; the check below is a factor 10 looser so it catches a non-trim, not noise.
TRIM_RESIDUAL_LIMITS = {
    "accelerations/udot-ft_sec2": 1e-2,
    "accelerations/wdot-ft_sec2": 1e-2,
    "accelerations/qdot-rad_sec2": 1e-3,
}

#: Valid ranges of the initial-condition arguments (name: (low, high), units in the name).
IC_LIMITS = {
    "altitude_m": (-300.0, 15_000.0),
    "altitude_ft": (-1_000.0, 49_000.0),
    "speed_mps": (10.0, 350.0),
    "mach": (0.03, 0.95),
    "latitude_deg": (-89.0, 89.0),
    "longitude_deg": (-180.0, 180.0),
    "heading_deg": (0.0, 360.0),
    "gamma_deg": (-30.0, 30.0),
}

_TRIM_MODES = {
    "longitudinal": jsbsim.TrimMode.LONGITUDINAL,
    "full": jsbsim.TrimMode.FULL,
}


class FDMError(RuntimeError):
    """Base class of the errors raised by the JSBSim session."""


class ModelLoadError(FDMError):
    """The aircraft could not be loaded (JSBSim's ``load_model`` returned False)."""


class TrimError(FDMError):
    """JSBSim could not trim the aircraft at the requested condition."""


@dataclass(frozen=True)
class PropertyHandle:
    """Cached JSBSim property node with fast ``get``/``set`` for per-frame access.

    Attributes
    ----------
    name : str
        Property path, e.g. ``"aero/alpha-deg"``.
    """

    name: str
    _node: object = field(repr=False)

    def get(self) -> float:
        """Return the current value (units as in the property name)."""
        return self._node.get_double_value()

    def set(self, value: float) -> None:
        """Write ``value`` (units as in the property name)."""
        self._node.set_double_value(float(value))


@dataclass(frozen=True)
class TrimResult:
    """Trimmed state of the aircraft (wings-level, steady flight).

    Angles in degrees, throttle 0..1 (mean lever of all engines), ``cl``/``cd`` wind-axis
    aerodynamic coefficients (lift and drag over ``qbar * S``), ``qbar_pa`` dynamic pressure
    in pascal. ``residuals`` holds the body-axis accelerations left by the trim
    (``udot``/``wdot`` in ft/s^2, ``qdot`` in rad/s^2).
    """

    converged: bool
    reason: str
    alpha_deg: float
    theta_deg: float
    gamma_deg: float
    elevator_deg: float
    elevator_left_deg: float
    elevator_right_deg: float
    stabilizer_deg: float
    throttle: float
    cl: float
    cd: float
    mach: float
    qbar_pa: float
    true_airspeed_mps: float
    altitude_m: float
    weight_lbf: float
    residuals: dict[str, float]

    def as_dict(self) -> dict:
        """Return the result as a JSON-ready ``dict`` (keys as the attribute names)."""
        return {name: getattr(self, name) for name in self.__dataclass_fields__}


@dataclass(frozen=True)
class LinearModel:
    """State-space model ``xdot = A x + B u``, ``y = C x + D u`` about the current point.

    State, input and output names and units are JSBSim's (``Vt`` ft/s, angles rad, rates
    rad/s, ``Alt`` ft); ``x0``/``u0`` are the operating point.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    state_names: tuple[str, ...]
    state_units: tuple[str, ...]
    input_names: tuple[str, ...]
    output_names: tuple[str, ...]
    x0: np.ndarray
    u0: np.ndarray

    def state_index(self, names: tuple[str, ...] | list[str]) -> list[int]:
        """Return the indices of the named states; raise ``KeyError`` naming a missing one."""
        missing = [name for name in names if name not in self.state_names]
        if missing:
            raise KeyError(f"linear model has no state {missing}; states are {self.state_names}")
        return [self.state_names.index(name) for name in names]


_SESSION: FDMSession | None = None
_SESSION_PID: int | None = None


def stock_jsbsim_root() -> Path:
    """Return the JSBSim data root shipped inside the jsbsim wheel (benchmark reference only)."""
    return Path(jsbsim.get_default_root_dir())


def check_range(name: str, value: float, where: str = "initial conditions") -> float:
    """Return ``value`` as float if it lies in ``IC_LIMITS[name]``, else raise ``ValueError``.

    The message names the field, the offending value and the allowed range.
    """
    low, high = IC_LIMITS[name]
    value = float(value)
    if not low <= value <= high:  # also rejects NaN
        raise ValueError(f"{where}: {name} = {value!r} is outside the allowed range "
                         f"[{low}, {high}]")
    return value


class FDMSession:
    """One JSBSim executive with the aircraft loaded once, reused across runs.

    Parameters
    ----------
    root : pathlib.Path, optional
        JSBSim root directory (holding ``aircraft/``); default
        :func:`icerisk.paths.jsbsim_root`.
    aircraft : str
        Aircraft folder/model name under ``root/aircraft``.
    dt_s : float
        Frame time in seconds (default 0.02 s).

    Raises
    ------
    FDMError
        If a session already exists in this process (one ``FGFDMExec`` per process).
    ModelLoadError
        If JSBSim cannot load the aircraft.
    """

    def __init__(self, root: Path | None = None, aircraft: str = AIRCRAFT_NAME,
                 dt_s: float = DEFAULT_DT_S) -> None:
        global _SESSION, _SESSION_PID
        if _SESSION is not None and _SESSION_PID == os.getpid():
            raise FDMError("an FDMSession already exists in this process; reuse it through "
                           "icerisk.fdm.session.session() and FDMSession.reset()")
        if not 0.0 < dt_s <= 0.1:
            raise ValueError(f"FDMSession: dt_s = {dt_s!r} is outside the allowed range (0, 0.1] s")
        root = Path(root) if root is not None else jsbsim_root()
        model_file = root / "aircraft" / aircraft / f"{aircraft}.xml"
        if not model_file.is_file():
            raise ModelLoadError(f"aircraft file {model_file} does not exist")
        self.root = root
        self.aircraft = aircraft
        self.dt_s = float(dt_s)
        self._model_file = model_file
        self._ic: dict[str, float] = {}
        self._build()
        _SESSION, _SESSION_PID = self, os.getpid()
        self.engine_count = self._fdm.get_propulsion().get_num_engines()

    def _build(self) -> None:
        """Build a new executive and load the aircraft (at :meth:`__init__` and every reset).

        A run must be a function of its inputs only. JSBSim's own reset keeps state that a
        previous run leaves behind (the trim starts from the initial-condition object's last
        orientation and speed, so the trim of a run after another flight condition differs in its
        last bits), and those bits grow to 1e-13 relative in the extremes. A new executive costs
        7 ms CPU (20 ms wall) against 500 ms for a paper-case run, so every reset builds one.
        """
        os.environ["JSBSIM_DEBUG"] = "0"
        jsbsim.set_logger(jsbsim.DefaultLogger(jsbsim.LogLevel.FATAL))
        fdm = jsbsim.FGFDMExec(str(self.root))
        fdm.set_debug_level(0)
        # The frame time must be set before loading: JSBSim's FCS components (actuator lags,
        # filters, rate limits) compute their discrete coefficients when they are built.
        fdm.set_dt(self.dt_s)
        model_file = self._model_file
        try:
            loaded = fdm.load_model(self.aircraft)
        except jsbsim.BaseError as error:
            raise ModelLoadError(f"JSBSim could not load {model_file}: {error}") from error
        if not loaded:
            raise ModelLoadError(f"JSBSim could not load {model_file} (load_model returned "
                                 "False); the session silences JSBSim's log, so load the file "
                                 "with a plain jsbsim.FGFDMExec to see the parser messages")
        if fdm.get_delta_t() != self.dt_s:
            raise ModelLoadError(f"JSBSim changed the frame time to {fdm.get_delta_t()} s "
                                 f"while loading {model_file}")
        self._fdm = fdm
        self._manager = fdm.get_property_manager()
        self._handles: dict[str, PropertyHandle] = {}
        #: Value of each property (initial conditions aside) when this executive first handed
        #: out its handle: the load-time value unless it was written around the session. Tests
        #: use it to leave the process's session as they found it (tests/conftest.py).
        self._fresh_values: dict[str, float] = {}
        self._set_integrators()

    def _set_integrators(self) -> None:
        for name in INTEGRATOR_PROPERTIES:
            self.handle(name).set(ADAMS_BASHFORTH_3)

    # ------------------------------------------------------------------ properties
    @property
    def exec(self):
        """The underlying ``jsbsim.FGFDMExec`` (for benchmarks; prefer the session methods)."""
        return self._fdm

    def has_property(self, name: str) -> bool:
        """Return True if the property ``name`` exists (never creates it)."""
        return bool(self._manager.hasNode(name))

    def handle(self, name: str) -> PropertyHandle:
        """Return the cached handle of an existing property.

        Raises
        ------
        KeyError
            If the property does not exist (it is never silently created).
        """
        handle = self._handles.get(name)
        if handle is None:
            if not self._manager.hasNode(name):
                raise KeyError(f"JSBSim property {name!r} does not exist in aircraft "
                               f"{self.aircraft!r}")
            handle = PropertyHandle(name, self._manager.get_node(name))
            self._handles[name] = handle
            if not name.startswith("ic/"):
                self._fresh_values[name] = handle.get()
        return handle

    def get(self, name: str) -> float:
        """Return the value of an existing property (``KeyError`` if it does not exist)."""
        return self.handle(name).get()

    def set(self, name: str, value: float) -> None:
        """Write an existing property (``KeyError`` if it does not exist); :meth:`reset`
        starts from a new executive, so nothing written here outlives the run."""
        self.handle(name).set(value)

    def set_properties(self, values: Mapping[str, float]) -> None:
        """Write several existing properties; all names are checked before any is written."""
        handles = [(name, self.handle(name), value) for name, value in values.items()]
        for _, handle, value in handles:
            handle.set(value)

    @property
    def sim_time_s(self) -> float:
        """Simulation time since the last reset (s)."""
        return self._fdm.get_sim_time()

    # ------------------------------------------------------------ initial conditions
    def set_initial_conditions(self, altitude_m: float | None = None,
                               speed_mps: float | None = None, *,
                               altitude_ft: float | None = None, mach: float | None = None,
                               latitude_deg: float = 0.0, longitude_deg: float = 0.0,
                               heading_deg: float = 0.0, gamma_deg: float = 0.0) -> None:
        """Store and write the initial conditions (applied by the next :meth:`reset`).

        Give the altitude above sea level as ``altitude_m`` or ``altitude_ft`` and the speed as
        true airspeed ``speed_mps`` or ``mach`` (exactly one of each). The aircraft starts
        wings level with no sideslip and no angular rate. The order JSBSim needs is kept:
        latitude/longitude first, then altitude, then speed.

        Raises
        ------
        ValueError
            If both or neither of a pair is given, or a value is outside ``IC_LIMITS``.
        """
        if (altitude_m is None) == (altitude_ft is None):
            raise ValueError("initial conditions: give exactly one of altitude_m and altitude_ft")
        if (speed_mps is None) == (mach is None):
            raise ValueError("initial conditions: give exactly one of speed_mps and mach")
        if altitude_m is not None:
            altitude_ft = check_range("altitude_m", altitude_m) * FT_PER_M
        else:
            altitude_ft = check_range("altitude_ft", altitude_ft)
        ic = {
            "ic/lat-geod-deg": check_range("latitude_deg", latitude_deg),
            "ic/long-gc-deg": check_range("longitude_deg", longitude_deg),
            "ic/h-sl-ft": altitude_ft,
        }
        if speed_mps is not None:
            ic["ic/vt-fps"] = check_range("speed_mps", speed_mps) * FT_PER_M
        else:
            ic["ic/mach"] = check_range("mach", mach)
        ic.update({
            # FGTrim leaves its trimmed alpha in the initial conditions: start every run's
            # trim from alpha 0, as a fresh session does
            "ic/alpha-deg": 0.0,
            "ic/gamma-deg": check_range("gamma_deg", gamma_deg),
            "ic/psi-true-deg": check_range("heading_deg", heading_deg),
            "ic/beta-deg": 0.0, "ic/phi-deg": 0.0,
            "ic/p-rad_sec": 0.0, "ic/q-rad_sec": 0.0, "ic/r-rad_sec": 0.0,
        })
        self._ic = ic
        self._write_ic()

    def _write_ic(self) -> None:
        # Insertion order of self._ic is the order JSBSim needs (lat/lon, altitude, speed).
        for name, value in self._ic.items():
            self.set(name, value)

    def reset(self, properties: Mapping[str, float] | None = None) -> None:
        """Re-initialise the executive for a new run from the stored initial conditions.

        A new executive is built and the aircraft loaded again (7 ms CPU; see :meth:`_build`),
        so a run depends on its inputs only; handles taken before the reset belong to the old
        executive and must be taken again. The initial conditions and then ``properties`` (the
        run parameters: configuration, icing, faults, pilot, engage flags) are written, the
        state is initialised and the engines are set running.

        Raises
        ------
        FDMError
            If no initial conditions were set.
        KeyError
            If a property in ``properties`` does not exist (checked before the reset).
        """
        if not self._ic:
            raise FDMError("reset: call set_initial_conditions first")
        properties = dict(properties or {})
        for name in properties:
            self.handle(name)
        self._build()  # a new executive: nothing of the previous run survives (see _build)
        self._write_ic()
        self.set_properties(properties)
        if not self._fdm.run_ic():
            raise FDMError("reset: JSBSim run_ic failed")
        self.set("propulsion/set-running", -1)

    # ------------------------------------------------------------------------ trim
    def trim(self, mode: str = "longitudinal", *, strict: bool = True) -> TrimResult:
        """Trim the aircraft in steady wings-level flight with ``jsbsim.FGTrim``.

        ``"longitudinal"`` trims wdot with alpha, udot with the throttles and qdot with the
        pitch trim (``fcs/pitch-trim-cmd-norm``, the stabilizer); ``"full"`` adds the
        lateral axes. Call after :meth:`reset`.

        Parameters
        ----------
        mode : {"longitudinal", "full"}
            JSBSim trim mode.
        strict : bool
            If True (default) a failed trim raises :class:`TrimError`; if False it returns a
            result with ``converged=False`` and the reason.

        Raises
        ------
        TrimError
            If JSBSim fails to trim, or the residual accelerations exceed
            ``TRIM_RESIDUAL_LIMITS`` (only when ``strict``).
        """
        if mode not in _TRIM_MODES:
            raise ValueError(f"trim: mode = {mode!r} is not one of {sorted(_TRIM_MODES)}")
        reason = ""
        try:
            ok = jsbsim.FGTrim(self._fdm, _TRIM_MODES[mode]).do_trim()
            if not ok:
                reason = "JSBSim FGTrim did not converge"
        except jsbsim.TrimFailureError as error:
            ok, reason = False, f"JSBSim FGTrim failed: {error}"
        residuals = {name: self.get(name) for name in TRIM_RESIDUAL_LIMITS}
        if ok:
            excess = {name: value for name, value in residuals.items()
                      if abs(value) > TRIM_RESIDUAL_LIMITS[name]}
            if excess:
                ok, reason = False, f"trim residuals above limits: {excess}"
        result = self._trim_result(ok, reason, residuals)
        if not ok and strict:
            raise TrimError(f"cannot trim {self.aircraft} at altitude {result.altitude_m:.0f} m, "
                            f"true airspeed {result.true_airspeed_mps:.1f} m/s, weight "
                            f"{result.weight_lbf:.0f} lbf: {reason} (below the stall speed, "
                            "beyond the thrust or the trim authority?)")
        return result

    def _trim_result(self, converged: bool, reason: str, residuals: dict[str, float]) -> TrimResult:
        qbar_area = self.get("aero/qbar-area")
        elevator_left = self.get("fcs/elevator-left-pos-deg")
        elevator_right = self.get("fcs/elevator-right-pos-deg")
        throttles = [self.get(f"fcs/throttle-cmd-norm[{i}]") for i in range(self.engine_count)]
        return TrimResult(
            converged=bool(converged),
            reason=reason,
            alpha_deg=self.get("aero/alpha-deg"),
            theta_deg=self.get("attitude/theta-deg"),
            gamma_deg=self.get("flight-path/gamma-deg"),
            elevator_deg=0.5 * (elevator_left + elevator_right),
            elevator_left_deg=elevator_left,
            elevator_right_deg=elevator_right,
            stabilizer_deg=self.get("fcs/stabilizer-pos-deg"),
            throttle=float(np.mean(throttles)) if throttles else math.nan,
            cl=self.get("forces/fwz-aero-lbs") / qbar_area if qbar_area > 0 else math.nan,
            cd=self.get("forces/fwx-aero-lbs") / qbar_area if qbar_area > 0 else math.nan,
            mach=self.get("velocities/mach"),
            qbar_pa=self.get("aero/qbar-psf") * PA_PER_PSF,
            true_airspeed_mps=self.get("velocities/vt-fps") / FT_PER_M,
            altitude_m=self.get("position/h-sl-ft") / FT_PER_M,
            weight_lbf=self.get("inertia/weight-lbs"),
            residuals=residuals,
        )

    # ---------------------------------------------------------------------- stepping
    def step(self) -> bool:
        """Advance one frame (``dt_s``); return JSBSim's status (False: the run stopped)."""
        return self._fdm.run()

    def run(self, n_steps: int) -> bool:
        """Advance ``n_steps`` frames; stop early and return False if JSBSim stops."""
        run = self._fdm.run
        for _ in range(int(n_steps)):
            if not run():
                return False
        return True

    # ------------------------------------------------------------------ linearisation
    def linearize(self) -> LinearModel:
        """Linearise the aircraft about its current state with ``jsbsim.FGLinearization``.

        Call right after :meth:`trim`. JSBSim's states are ``Vt, Alpha, Theta, Q, Beta, Phi,
        P, Psi, R, Latitude, Longitude, Alt`` (plus engine states for some engine types);
        its inputs are the JSBSim standard commands ``ThtlCmd, DaCmd, DeCmd, DrCmd``. The
        transport747 surfaces follow the ``pilot/*`` inceptors through actuators whose lag is
        not a JSBSim state, so only the throttle column of ``B`` is non-zero; use ``A`` for
        the modes. The state is left as found up to round-off (relative 1e-12); JSBSim's
        linearisation leaves the frame time at 0, so it is set back to ``dt_s``.
        """
        lin = jsbsim.FGLinearization(self._fdm)
        self._fdm.set_dt(self.dt_s)
        A, B, C, D = (np.array(m, dtype=float) for m in lin.state_space)
        return LinearModel(A=A, B=B, C=C, D=D,
                           state_names=tuple(lin.x_names), state_units=tuple(lin.x_units),
                           input_names=tuple(lin.u_names), output_names=tuple(lin.y_names),
                           x0=np.array(lin.x0, dtype=float), u0=np.array(lin.u0, dtype=float))


def session() -> FDMSession:
    """Return this process's :class:`FDMSession` of the project aircraft, creating it once."""
    if _SESSION is not None and _SESSION_PID == os.getpid():
        return _SESSION
    return FDMSession()
