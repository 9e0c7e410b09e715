"""Turbofan thrust in its running phase, as JSBSim's ``FGTurbine`` documents it (JSBSim 1.3).

Read from a ``<turbine_engine>`` file: ``milthrust`` (lbf), ``bleed``, ``idlen2``, ``maxn2`` and
the functions ``IdleThrust``, ``MilThrust``, ``N2SpoolUp`` and ``N2SpoolDown``. Per frame of
``dt`` seconds, with throttle position ``T`` (0..1)::

    idle   = milthrust * IdleThrust(mach, density altitude)
    mil    = (milthrust - idle) * MilThrust(mach, density altitude)
    N2    <- N2 moved towards idlen2 + T (maxn2 - idlen2), at most N2SpoolUp dt up or
             N2SpoolDown dt down (FGTurbine::Seek)
    N2norm = (N2 - idlen2) / (maxn2 - idlen2)
    thrust = (idle + mil N2norm^2) (1 - bleed)

After a trim the engine starts at the steady N2 of its throttle (FGTurbine's trim phase), so
the steady thrust is ``(idle + mil T^2) (1 - bleed)``. Augmentation, water injection, starting
and engine failures are outside this model: a file that enables them is rejected. Fuel is not
consumed (the harness freezes it).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from icerisk import xmlfunc

#: FGTurbine defaults (JSBSim 1.3 FGTurbine constructor) for elements a file may omit.
_DEFAULTS = {"milthrust": 10000.0, "bleed": 0.0, "idlen2": 60.0, "maxn2": 100.0, "bypassratio": 0.0}
_UNSUPPORTED_FLAGS = ("augmented", "injected")
_ACCEPTED_ELEMENTS = {
    "milthrust", "maxthrust", "bypassratio", "bleed", "tsfc", "atsfc", "idlen1", "idlen2",
    "maxn1", "maxn2", "augmented", "augmethod", "injected", "function", "description",
    "ignitionn1", "ignitionn2", "n1spinup", "n2spinup", "n1startrate", "n2startrate",
    "n1spindown", "n2spindown", "disable-windmill",
}  # fmt: skip
LBS_PER_UNIT = {"LBS": 1.0, "N": 1.0 / 4.4482216152605}


class EngineFileError(ValueError):
    """An engine file outside what the native turbine model reproduces."""


@dataclass(frozen=True)
class Turbine:
    """Running-phase model of one ``FGTurbine`` (see the module docstring)."""

    source: str
    mil_thrust_lbf: float
    bleed: float
    idle_n2_pct: float
    max_n2_pct: float
    idle_thrust: xmlfunc.XmlFunction
    mil_thrust: xmlfunc.XmlFunction
    n2_spool_up: xmlfunc.XmlFunction
    n2_spool_down: xmlfunc.XmlFunction

    @property
    def inputs(self) -> frozenset[str]:
        """Properties the engine functions read (``velocities/mach``, density altitude...)."""
        return frozenset().union(
            self.idle_thrust.required_properties,
            self.mil_thrust.required_properties,
            self.n2_spool_up.required_properties,
            self.n2_spool_down.required_properties,
        )

    def n2_target_pct(self, throttle_norm) -> np.ndarray:
        """N2 (%) the engine settles at for a throttle position (0..1)."""
        return self.idle_n2_pct + np.asarray(throttle_norm) * (self.max_n2_pct - self.idle_n2_pct)

    def step_n2_pct(self, n2_pct, throttle_norm, props: Mapping, dt_s: float) -> np.ndarray:
        """N2 (%) after one frame: rate-limited move towards the target (FGTurbine::Seek)."""
        target = self.n2_target_pct(throttle_norm)
        up = np.minimum(n2_pct + dt_s * self.n2_spool_up(props), target)
        down = np.maximum(n2_pct - dt_s * self.n2_spool_down(props), target)
        return np.where(n2_pct < target, up, np.where(n2_pct > target, down, n2_pct))

    def thrust_lbf(self, n2_pct, props: Mapping) -> np.ndarray:
        """Thrust (lbf) at an N2 (%) and flight condition ``props`` (mach, density altitude)."""
        idle = self.mil_thrust_lbf * self.idle_thrust(props)
        mil = (self.mil_thrust_lbf - idle) * self.mil_thrust(props)
        n2_norm = (np.asarray(n2_pct) - self.idle_n2_pct) / (self.max_n2_pct - self.idle_n2_pct)
        return (idle + mil * n2_norm * n2_norm) * (1.0 - self.bleed)


def _number(element, tag: str, source: str) -> float:
    child = element.find(tag)
    if child is None:
        return _DEFAULTS[tag]
    try:
        value = float((child.text or "").strip())
    except ValueError:
        raise EngineFileError(f"{source}: <{tag}> is not a number: {child.text!r}") from None
    unit = child.get("unit")
    if unit is not None:
        if unit not in LBS_PER_UNIT:
            raise EngineFileError(f"{source}: <{tag} unit={unit!r}>: allowed units LBS, N")
        value *= LBS_PER_UNIT[unit]
    return value


def load_turbine(path: str | Path) -> Turbine:
    """Read a ``<turbine_engine>`` file.

    Raises
    ------
    EngineFileError
        If the file is not a turbine engine, enables augmentation or injection, lacks the
        ``IdleThrust``/``MilThrust`` functions, or has an element the model does not know.
    """
    root = xmlfunc.parse_xml_file(path)
    source = str(path)
    if root.tag != "turbine_engine":
        raise EngineFileError(f"{source}: root element <{root.tag}>, expected <turbine_engine>")
    for child in root:
        if child.tag not in _ACCEPTED_ELEMENTS:
            raise EngineFileError(
                f"{source}, line {child.line}: <{child.tag}> is outside the native turbine model"
            )
    for flag in _UNSUPPORTED_FLAGS:
        element = root.find(flag)
        if element is not None and float(element.text) != 0.0:
            raise EngineFileError(f"{source}: <{flag}> must be 0 for the native turbine model")
    functions = {f.get("name"): xmlfunc.parse_function(f) for f in root.findall("function")}
    for required in ("IdleThrust", "MilThrust"):
        if required not in functions:
            raise EngineFileError(f"{source}: missing <function name={required!r}>")
    idle_n2 = _number(root, "idlen2", source)
    max_n2 = _number(root, "maxn2", source)
    if not max_n2 > idle_n2:
        raise EngineFileError(f"{source}: maxn2 ({max_n2}) must exceed idlen2 ({idle_n2})")
    spool = {}
    for name in ("N2SpoolUp", "N2SpoolDown"):
        if name not in functions:
            raise EngineFileError(
                f"{source}: missing <function name={name!r}> (the density-dependent FGTurbine "
                "default spool rate is not reproduced)"
            )
        spool[name] = functions[name]
    return Turbine(
        source=source,
        mil_thrust_lbf=_number(root, "milthrust", source),
        bleed=_number(root, "bleed", source),
        idle_n2_pct=idle_n2,
        max_n2_pct=max_n2,
        idle_thrust=functions["IdleThrust"],
        mil_thrust=functions["MilThrust"],
        n2_spool_up=spool["N2SpoolUp"],
        n2_spool_down=spool["N2SpoolDown"],
    )
