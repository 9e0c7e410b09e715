"""Geometry, mass properties, engines and aerodynamic functions read from a JSBSim aircraft file.

What is read (JSBSim 1.3 semantics):

* ``<metrics>``: wing area, span, mean chord and the aerodynamic reference point ``AERORP``;
* ``<mass_balance>``: empty weight, its CG, the base inertia (about the empty CG, in the
  ``negated_crossproduct_inertia`` convention, default true: the tensor's xz element is the
  ``ixz`` given), ``<pointmass>`` weights and locations;
* the roll and yaw axes may be given in the STABILITY frame (``<axis frame="STABILITY">``,
  rotated to body axes by alpha, as FGAerodynamics does; pitch is the same in both);
* ``<propulsion>``: each ``<engine file=...>`` (a turbine, :mod:`icerisk.native.engine`) with
  its ``<thruster>`` ``<location>`` and ``<orient>`` (JSBSim's FGThruster reads ``orient``;
  an ``<orientation>`` there is silently ignored by JSBSim, so it is rejected here), and
  each ``<tank>``'s contents (a point mass; fuel is frozen by the harness);
* ``<aerodynamics>``: every named ``<function>`` and the six axis sums (LIFT, DRAG, SIDE in
  wind axes; ROLL, PITCH, YAW in body axes) through :mod:`icerisk.xmlfunc`.

Structural coordinates (in) have x aft, y right, z up; body axes (ft) have x forward, y right,
z down, with the origin at the CG. Total mass, CG and inertia are assembled as FGMassBalance
does: parallel-axis terms of the empty mass, point masses and tank contents about the total CG.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from icerisk import xmlfunc
from icerisk.native.engine import Turbine, load_turbine

SLUG_PER_LBM = 1.0 / 32.174049
FT_PER_UNIT = {"IN": 1.0 / 12.0, "FT": 1.0, "M": 1.0 / 0.3048}
FT2_PER_UNIT = {"FT2": 1.0, "M2": 1.0 / 0.3048**2}
LBS_PER_UNIT = {"LBS": 1.0, "KG": 1.0 / 0.45359237}
SLUGFT2_PER_UNIT = {"SLUG*FT2": 1.0, "KG*M2": 1.0 / (14.593902937206364 * 0.3048**2)}
RAD_PER_UNIT = {"DEG": np.pi / 180.0, "RAD": 1.0}

#: Aerodynamic axes the native model applies (JSBSim's default Lift/Drag/Side and body moments).
FORCE_AXES = ("DRAG", "SIDE", "LIFT")
MOMENT_AXES = ("ROLL", "PITCH", "YAW")


class AircraftFileError(ValueError):
    """A JSBSim aircraft file the native model cannot reproduce (file and element named)."""


def _where(element) -> str:
    return f"{getattr(element, 'source', '?')}, line {getattr(element, 'line', '?')}"


def _value(element, tag: str, units: dict[str, float], default_unit: str, required=True):
    child = element.find(tag)
    if child is None:
        if required:
            raise AircraftFileError(f"{_where(element)}: <{element.tag}> lacks <{tag}>")
        return 0.0
    unit = child.get("unit", default_unit)
    if unit not in units:
        raise AircraftFileError(
            f"{_where(child)}: <{tag} unit={unit!r}> is not one of {', '.join(units)}"
        )
    try:
        return float((child.text or "").strip()) * units[unit]
    except ValueError:
        raise AircraftFileError(f"{_where(child)}: <{tag}> is not a number") from None


def _location_in(element) -> np.ndarray:
    """A ``<location unit=...>`` as structural inches (x, y, z)."""
    unit = element.get("unit", "IN")
    if unit not in FT_PER_UNIT:
        raise AircraftFileError(f"{_where(element)}: location unit {unit!r} not in IN, FT, M")
    scale = FT_PER_UNIT[unit] * 12.0
    return np.array([_value(element, axis, {unit: scale}, unit, False) for axis in "xyz"])


def _named_location(parent, name: str) -> np.ndarray:
    for location in parent.findall("location"):
        if location.get("name") == name:
            return _location_in(location)
    raise AircraftFileError(f"{_where(parent)}: <{parent.tag}> lacks <location name={name!r}>")


def _orientation_rad(element) -> tuple[float, float, float]:
    if element.find("orientation") is not None:
        raise AircraftFileError(
            f"{_where(element.find('orientation'))}: JSBSim ignores <orientation> on a "
            "thruster; its thrust axis is <orient unit=...><roll/><pitch/><yaw/></orient>"
        )
    orientation = element.find("orient")
    if orientation is None:
        return 0.0, 0.0, 0.0
    unit = orientation.get("unit", "DEG")
    scale = {unit: RAD_PER_UNIT.get(unit, np.nan)}
    if unit not in RAD_PER_UNIT:
        raise AircraftFileError(f"{_where(orientation)}: orientation unit {unit!r} not DEG/RAD")
    return tuple(_value(orientation, axis, scale, unit, False) for axis in ("roll", "pitch", "yaw"))


@dataclass(frozen=True)
class Engine:
    """One engine: the turbine model and where and along which axis its thrust acts."""

    turbine: Turbine
    location_in: np.ndarray
    pitch_rad: float
    yaw_rad: float

    def thrust_direction_body(self) -> np.ndarray:
        """Unit vector of the thrust in body axes (FGForce: pitch up tilts it to -z)."""
        cp, sp = np.cos(self.pitch_rad), np.sin(self.pitch_rad)
        cy, sy = np.cos(self.yaw_rad), np.sin(self.yaw_rad)
        return np.array([cp * cy, cp * sy, -sp])


@dataclass(frozen=True)
class Airframe:
    """Everything the native dynamics needs from the aircraft file, in ft, slug, lbf, rad."""

    source: str
    wing_area_ft2: float
    span_ft: float
    chord_ft: float
    aero_rp_in: np.ndarray
    weight_lbs: float
    cg_in: np.ndarray
    inertia_slugft2: np.ndarray
    engines: tuple[Engine, ...]
    aero: xmlfunc.FunctionSet
    moments_in_stability_axes: bool = False
    base_inertia_slugft2: np.ndarray | None = None
    mass_items: tuple[MassItem, ...] = ()

    @property
    def mass_slug(self) -> float:
        """Total mass (slug)."""
        return self.weight_lbs * SLUG_PER_LBM

    def loaded(self, weights: Mapping[str, float]) -> Airframe:
        """A copy with point-mass weights and tank contents set by their JSBSim properties.

        Parameters
        ----------
        weights : mapping
            ``{"inertia/pointmass-weight-lbs[i]" or "propulsion/tank[i]/contents-lbs": lbs}``;
            other keys are ignored (a configuration also carries flap and gear commands).

        Raises
        ------
        ValueError
            If a weight is negative or not finite.
        """
        items = []
        for item in self.mass_items:
            weight = (
                weights.get(item.property, item.weight_lbs) if item.property else item.weight_lbs
            )
            if not np.isfinite(weight) or weight < 0.0:
                raise ValueError(f"Airframe.loaded: {item.property} = {weight!r} lbs is not >= 0")
            items.append(replace(item, weight_lbs=float(weight)))
        weight, cg, inertia = _mass_properties(self.base_inertia_slugft2, tuple(items))
        return replace(
            self, weight_lbs=weight, cg_in=cg, inertia_slugft2=inertia, mass_items=tuple(items)
        )

    def body_arm_ft(self, location_in: np.ndarray) -> np.ndarray:
        """Body-axis vector (ft) from the CG to a structural location (in)."""
        return _to_body(np.asarray(location_in, dtype=float), self.cg_in)


def _parallel_axis(mass_slug: float, arm_ft: np.ndarray) -> np.ndarray:
    return mass_slug * (np.dot(arm_ft, arm_ft) * np.eye(3) - np.outer(arm_ft, arm_ft))


def _to_body(location_in: np.ndarray, cg_in: np.ndarray) -> np.ndarray:
    d = (location_in - cg_in) / 12.0
    return np.array([-d[0], d[1], -d[2]])


@dataclass(frozen=True)
class MassItem:
    """A mass of the loading: the empty aircraft, a point mass or a tank's contents.

    ``property`` is the JSBSim property that sets its weight at run time (None for the empty
    aircraft): ``inertia/pointmass-weight-lbs[i]`` or ``propulsion/tank[i]/contents-lbs``.
    """

    property: str | None
    weight_lbs: float
    location_in: np.ndarray


def _mass_items(root, propulsion) -> tuple[np.ndarray, tuple[MassItem, ...]]:
    balance = root.find("mass_balance")
    if balance is None:
        raise AircraftFileError(f"{_where(root)}: no <mass_balance>")
    ixx, iyy, izz, ixy, ixz, iyz = (
        _value(balance, tag, SLUGFT2_PER_UNIT, "SLUG*FT2", tag in ("ixx", "iyy", "izz"))
        for tag in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")
    )
    if balance.get("negated_crossproduct_inertia", "true") == "false":
        ixy, ixz, iyz = -ixy, -ixz, -iyz
    base = np.array([[ixx, -ixy, ixz], [-ixy, iyy, -iyz], [ixz, -iyz, izz]])
    items = [
        MassItem(
            None, _value(balance, "emptywt", LBS_PER_UNIT, "LBS"), _named_location(balance, "CG")
        )
    ]
    for i, point in enumerate(balance.findall("pointmass")):
        if point.find("form") is not None or point.find("ixx") is not None:
            raise AircraftFileError(f"{_where(point)}: point masses with own inertia unsupported")
        items.append(
            MassItem(
                f"inertia/pointmass-weight-lbs[{i}]",
                _value(point, "weight", LBS_PER_UNIT, "LBS"),
                _location_in(point.find("location")),
            )
        )
    for i, tank in enumerate(propulsion.findall("tank") if propulsion is not None else []):
        items.append(
            MassItem(
                f"propulsion/tank[{i}]/contents-lbs",
                _value(tank, "contents", LBS_PER_UNIT, "LBS", False),
                _location_in(tank.find("location")),
            )
        )
    return base, tuple(items)


def _mass_properties(
    base: np.ndarray, items: tuple[MassItem, ...]
) -> tuple[float, np.ndarray, np.ndarray]:
    weight = sum(item.weight_lbs for item in items)
    cg = sum(item.weight_lbs * item.location_in for item in items) / weight
    inertia = base.copy()
    for item in items:
        inertia += _parallel_axis(item.weight_lbs * SLUG_PER_LBM, _to_body(item.location_in, cg))
    return weight, cg, inertia


def _engines(root, aircraft_dir: Path) -> tuple[Engine, ...]:
    propulsion = root.find("propulsion")
    engines = []
    for element in propulsion.findall("engine") if propulsion is not None else []:
        path = aircraft_dir / "Engines" / f"{element.get('file')}.xml"
        if not path.is_file():
            raise AircraftFileError(f"{_where(element)}: engine file {path} not found")
        thruster = element.find("thruster")
        placed = (
            thruster if thruster is not None and thruster.find("location") is not None else element
        )
        _, pitch, yaw = _orientation_rad(placed)
        engines.append(
            Engine(load_turbine(path), _location_in(placed.find("location")), pitch, yaw)
        )
    return tuple(engines)


def _aerodynamics(root) -> tuple[xmlfunc.FunctionSet, bool]:
    aero = root.find("aerodynamics")
    if aero is None:
        raise AircraftFileError(f"{_where(root)}: no <aerodynamics>")
    for child in aero:
        if child.tag not in ("function", "axis", "description", "documentation"):
            raise AircraftFileError(
                f"{_where(child)}: <aerodynamics><{child.tag}> is outside the native model "
                "(allowed: function, axis)"
            )
    moment_frames = set()
    for axis in aero.findall("axis"):
        name = (axis.get("name") or "").upper()
        frame = (axis.get("frame") or "BODY").upper()
        allowed = (
            name in FORCE_AXES
            and frame == "BODY"
            or (name in MOMENT_AXES and frame in ("BODY", "STABILITY"))
        )
        if not allowed:
            raise AircraftFileError(
                f"{_where(axis)}: <axis name={axis.get('name')!r} frame={axis.get('frame')!r}>: "
                "the native model applies LIFT/DRAG/SIDE (wind) and ROLL/PITCH/YAW (body or "
                "STABILITY frame)"
            )
        if name in ("ROLL", "YAW"):
            moment_frames.add(frame)
    if len(moment_frames) > 1:
        raise AircraftFileError(
            f"{_where(aero)}: ROLL and YAW must use the same frame, got {sorted(moment_frames)}"
        )
    return xmlfunc.collect_functions(aero), "STABILITY" in moment_frames


def load_airframe(path: str | Path) -> Airframe:
    """Read the aircraft file ``path`` (its engines from ``<dir>/Engines/<file>.xml``).

    Raises
    ------
    AircraftFileError, icerisk.xmlfunc.XmlSubsetError, icerisk.native.engine.EngineFileError
        On anything the native model does not reproduce, naming the file and element.
    """
    path = Path(path)
    root = xmlfunc.parse_xml_file(path)
    metrics = root.find("metrics")
    if metrics is None:
        raise AircraftFileError(f"{path}: no <metrics>")
    base, items = _mass_items(root, root.find("propulsion"))
    weight, cg, inertia = _mass_properties(base, items)
    aero, stability_moments = _aerodynamics(root)
    return Airframe(
        source=str(path),
        wing_area_ft2=_value(metrics, "wingarea", FT2_PER_UNIT, "FT2"),
        span_ft=_value(metrics, "wingspan", FT_PER_UNIT, "FT"),
        chord_ft=_value(metrics, "chord", FT_PER_UNIT, "FT"),
        aero_rp_in=_named_location(metrics, "AERORP"),
        weight_lbs=weight,
        cg_in=cg,
        inertia_slugft2=inertia,
        engines=_engines(root, path.parent),
        aero=aero,
        moments_in_stability_axes=stability_moments,
        base_inertia_slugft2=base,
        mass_items=items,
    )
