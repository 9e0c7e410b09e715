"""The native aircraft: batched RK4 flight of B aircraft at once, and a batched trim.

One frame of ``dt`` seconds (0.02 s by default, the seed paper's integrator), for a batch of B
aircraft whose surface positions, icing state and throttles are given for the frame:

1. engines (once per frame, as JSBSim's propulsion model): N2 moves towards the throttle's
   target at the spool rates, thrust from the frame's Mach and density altitude;
2. classical RK4 of the 13-state rigid body with the aerodynamic loads evaluated at every
   stage; controls and thrust are held over the frame (zero-order hold);
3. the angle-of-attack rate used by the aerodynamics is the one of the previous frame's state
   derivative, as in JSBSim (its auxiliary model runs before the accelerations are known).

Gravity is flat-earth ``g`` along NED down (:func:`icerisk.native.dynamics.gravity_fps2`: WGS84
normal gravity at the equator, the JSBSim backend's initial latitude, reduced with altitude; or a
given value); the Earth does not rotate.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from icerisk.native import dynamics, eom
from icerisk.native.airframe import Airframe
from icerisk.native.integrate import rk4_step

DEFAULT_DT_S = 0.02


@dataclass
class FrameState:
    """Everything that evolves from frame to frame, for a batch of B aircraft.

    Attributes
    ----------
    rigid : numpy.ndarray
        Rigid-body state (13, B), :mod:`icerisk.native.eom` layout.
    n2_pct : numpy.ndarray
        N2 of every engine (E, B), percent.
    alphadot_rad_s : numpy.ndarray
        Angle-of-attack rate held for the next frame (B,).
    time_s : float
        Simulation time.
    """

    rigid: np.ndarray
    n2_pct: np.ndarray
    alphadot_rad_s: np.ndarray
    time_s: float = 0.0


class NativeAircraft:
    """Batched flight dynamics of one airframe (see the module docstring).

    Parameters
    ----------
    airframe : Airframe
        The aircraft read from its JSBSim file.
    dt_s : float
        Frame time (s), in (0, 0.1].
    gravity_fps2 : float or None
        Constant gravity (ft/s^2); None: normal gravity at the equator, inverse-square in the
        altitude (:func:`icerisk.native.dynamics.gravity_fps2`).
    """

    def __init__(self, airframe: Airframe, dt_s: float = DEFAULT_DT_S, gravity_fps2=None):
        if not 0.0 < dt_s <= 0.1:
            raise ValueError(f"NativeAircraft: dt_s = {dt_s!r} is outside (0, 0.1] s")
        self.airframe = airframe
        self.dt_s = float(dt_s)
        self.gravity_fps2 = gravity_fps2
        self.mass_slug = airframe.mass_slug
        self.inertia = airframe.inertia_slugft2
        self.inertia_inverse = np.linalg.inv(self.inertia)
        # sub-expressions of the controls, icing and configuration only are computed once a
        # frame (the RK4 stages hold them); the flight condition varies at every stage
        airframe.aero.freeze(set(dynamics.STATE_PROPERTIES))

    # ---------------------------------------------------------------- one evaluation
    def _gravity(self, rigid: np.ndarray):
        if self.gravity_fps2 is not None:
            return self.gravity_fps2
        return dynamics.gravity_fps2(-rigid[2])

    def derivative(
        self,
        rigid: np.ndarray,
        controls: Mapping[str, np.ndarray],
        thrust_force: np.ndarray,
        thrust_moment: np.ndarray,
        alphadot_rad_s,
        same_frame: bool = False,
    ) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """State derivative (13, B) and the flight-condition/aero values at ``rigid``.

        ``same_frame``: ``controls`` are those of the previous call (a later RK4 stage).
        """
        props = dynamics.flight_condition(self.airframe, rigid, alphadot_rad_s)
        props.update(controls)
        aero = dynamics.aerodynamic_loads(self.airframe, props, same_frame)
        xdot = eom.rigid_body_derivative(
            rigid,
            aero.force_body_lbf + thrust_force,
            aero.moment_body_lbft + thrust_moment,
            self.mass_slug,
            self.inertia,
            self.inertia_inverse,
            self._gravity(rigid),
        )
        return xdot, aero.values

    def thrust(self, rigid: np.ndarray, n2_pct: np.ndarray, throttle: np.ndarray, step: bool):
        """Per-engine thrust (E, B) and the new N2; ``step`` advances N2 by one frame."""
        condition = dynamics.flight_condition(self.airframe, rigid, 0.0)
        thrusts, n2_new = [], []
        for i, engine in enumerate(self.airframe.engines):
            n2 = n2_pct[i]
            if step:
                n2 = engine.turbine.step_n2_pct(n2, throttle[i], condition, self.dt_s)
            n2_new.append(n2)
            thrusts.append(engine.turbine.thrust_lbf(n2, condition))
        return np.array(thrusts), np.array(n2_new)

    # ------------------------------------------------------------------ one frame
    def step(
        self, frame: FrameState, controls: Mapping[str, np.ndarray], throttle: np.ndarray
    ) -> tuple[FrameState, dict[str, np.ndarray]]:
        """Advance the batch by one frame.

        Parameters
        ----------
        frame : FrameState
            State at the start of the frame.
        controls : mapping
            Aerodynamic inputs that are not flight condition (surface positions, flap, gear,
            icing), arrays (B,), held over the frame.
        throttle : numpy.ndarray
            Throttle position of every engine (E, B), 0..1.

        Returns
        -------
        new_frame : FrameState
        values : dict
            Flight condition and aerodynamic values at the start of the frame, plus the state
            derivative there (``"xdot"``), for recording.
        """
        thrust, n2 = self.thrust(frame.rigid, frame.n2_pct, throttle, step=True)
        force, moment = dynamics.thrust_loads(self.airframe, thrust)
        first: dict[str, np.ndarray] = {}

        def f(x: np.ndarray) -> np.ndarray:
            xdot, values = self.derivative(
                x, controls, force, moment, frame.alphadot_rad_s, same_frame=bool(first)
            )
            if not first:
                first.update(values)
                first["xdot"] = xdot
            return xdot

        rigid, _ = rk4_step(f, frame.rigid, self.dt_s)
        eom.normalize_quaternion(rigid)
        xdot = first["xdot"]
        u, w = frame.rigid[3], frame.rigid[5]
        alphadot = (u * xdot[5] - w * xdot[3]) / (u * u + w * w)
        first["thrust_lbf"] = thrust
        return FrameState(rigid, n2, alphadot, frame.time_s + self.dt_s), first

    # ------------------------------------------------------------------------ trim
    def trim(
        self,
        altitude_ft,
        airspeed_fps,
        controls: Mapping[str, np.ndarray],
        trim_property: str = "fcs/stabilizer-pos-rad",
        guess=(0.1, 0.6, -0.05),
        tolerance: float = 1e-9,
        max_iterations: int = 40,
    ) -> tuple[FrameState, dict[str, np.ndarray]]:
        """Trim a batch in steady, straight, wings-level flight (gamma = 0, beta = 0).

        Solves udot = wdot = qdot = 0 for alpha, the common throttle of all engines (steady
        N2) and the surface named ``trim_property`` by Newton's method with a
        finite-difference Jacobian, each aircraft of the batch on its own.

        Returns
        -------
        frame : FrameState
            The trimmed state (alphadot 0, N2 steady).
        trim : dict
            ``alpha_rad``, ``throttle``, ``trim_rad`` (the trim surface), ``residual``
            (max |udot|, |wdot| in ft/s^2, |qdot| in rad/s^2) and ``converged``, arrays (B,).
        """
        altitude_ft = np.atleast_1d(np.asarray(altitude_ft, dtype=float))
        airspeed_fps = np.broadcast_to(np.asarray(airspeed_fps, dtype=float), altitude_ft.shape)
        unknowns = np.array([np.full(altitude_ft.shape, g, dtype=float) for g in guess])

        def residual(x: np.ndarray) -> np.ndarray:
            frame, inputs = self._trim_frame(altitude_ft, airspeed_fps, controls, trim_property, x)
            thrust, _ = self.thrust(frame.rigid, frame.n2_pct, x[1][None, :], step=False)
            force, moment = dynamics.thrust_loads(self.airframe, thrust)
            xdot, _ = self.derivative(frame.rigid, inputs, force, moment, 0.0)
            return np.array([xdot[3], xdot[5], xdot[11] * 100.0])

        steps = np.array([1e-6, 1e-6, 1e-6])
        for _ in range(max_iterations):
            r = residual(unknowns)
            if np.max(np.abs(r)) < tolerance:
                break
            jacobian = np.empty((3, 3, altitude_ft.size))
            for j in range(3):
                shifted = unknowns.copy()
                shifted[j] += steps[j]
                jacobian[:, j] = (residual(shifted) - r) / steps[j]
            delta = np.linalg.solve(np.moveaxis(jacobian, -1, 0), np.moveaxis(-r, -1, 0)[..., None])
            unknowns = unknowns + np.clip(delta[..., 0].T, -0.05, 0.05)
            unknowns[1] = np.clip(unknowns[1], 0.0, 1.0)
        r = residual(unknowns)
        frame, _ = self._trim_frame(altitude_ft, airspeed_fps, controls, trim_property, unknowns)
        worst = np.max(np.abs(r * np.array([[1.0], [1.0], [0.01]])), axis=0)
        return frame, {
            "alpha_rad": unknowns[0],
            "throttle": unknowns[1],
            "trim_rad": unknowns[2],
            "residual": worst,
            "converged": worst < 1e-6,
        }

    def _trim_frame(self, altitude_ft, airspeed_fps, controls, trim_property, x):
        alpha, throttle, surface = x
        n = altitude_ft.size
        rigid = np.zeros((eom.STATE_SIZE, n))
        rigid[2] = -altitude_ft
        rigid[3] = airspeed_fps * np.cos(alpha)
        rigid[5] = airspeed_fps * np.sin(alpha)
        rigid[eom.QUATERNION] = eom.quaternion_from_euler(0.0 * alpha, alpha, 0.0 * alpha)
        n2 = np.array([e.turbine.n2_target_pct(throttle) for e in self.airframe.engines]).reshape(
            len(self.airframe.engines), n
        )
        inputs = {key: np.broadcast_to(value, (n,)) for key, value in controls.items()}
        inputs[trim_property] = surface
        return FrameState(rigid, n2, np.zeros(n)), inputs
