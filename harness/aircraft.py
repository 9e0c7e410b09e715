"""Aircraft-specific knowledge of the transport747 for the Python side.

How a configuration (gross weight, CG, flaps, gear) is written through JSBSim properties, the
default study configuration with its justification, the surface travels, and the list of
properties the harness reads or writes. Mass data (empty weight and CG, payload stations, fuel
tanks, reference chord) are read from ``aircraft/transport747/transport747.xml``, never retyped.

Study configuration (seed paper: trim at 3000 m, 120 m/s; justification in docs/aircraft.md)
-------------------------------------------------------------------------------------------
* weight 564,032 lbf: the CR-2144 approach weight (condition 2), whose inertias are published;
* CG 0.25 MAC, where every published derivative is referenced;
* flaps 10 deg: at 201 kt EAS the flaps-10 placard (240 kt) leaves 39 kt; the ice-free stall
  margin is V/V_stall = 1.57 and the iced (eta = 0.3, all iced) trim stays about 8 deg below
  the iced stall AOA, whereas clean (flaps 0) the wing would fly at 1.2-1.3 V_stall, near
  buffet (transport-747.md);
* gear up.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from xml.etree import ElementTree as ET

from icerisk.paths import AIRCRAFT_NAME, jsbsim_root

#: Allowed gross weight (lbf) and CG (fraction of MAC) of :func:`mass_properties`.
WEIGHT_RANGE_LBF = (450_000.0, 775_000.0)
CG_RANGE_MAC = (0.15, 0.35)
#: Flap settings of the aircraft (deg).
FLAP_SETTINGS_DEG = (0.0, 1.0, 5.0, 10.0, 20.0, 25.0, 30.0)
#: Flap placard speeds (kt EAS ~ CAS at these altitudes) of the 747-100/200 class [I].
FLAP_PLACARD_KT = {0.0: 365.0, 1.0: 280.0, 5.0: 260.0, 10.0: 240.0, 20.0: 230.0, 25.0: 205.0,
                   30.0: 180.0}
#: Fraction of the weight above empty carried as fuel (the rest is payload); fuel is clipped to
#: the tank capacity.
FUEL_FRACTION_OF_USEFUL_LOAD = 0.5

STUDY_ALTITUDE_M = 3000.0
STUDY_AIRSPEED_MPS = 120.0
STUDY_WEIGHT_LBF = 564_032.0
STUDY_CG_MAC = 0.25
STUDY_FLAPS_DEG = 10.0
STUDY_GEAR_DOWN = False

#: Surface travel (deg, min, max) in the sign conventions of docs/interfaces.md; the same limits
#: as systems/actuators.xml.
SURFACE_TRAVEL_DEG = {
    "elevator-left": (-25.0, 15.0),
    "elevator-right": (-25.0, 15.0),
    "stabilizer": (-12.0, 3.0),
    "aileron-left": (-20.0, 20.0),
    "aileron-right": (-20.0, 20.0),
    "rudder": (-25.0, 25.0),
}
FAULT_SURFACES = ("elevator-left", "elevator-right", "aileron-left", "aileron-right", "rudder")

#: Properties written by :func:`mass_properties` and :func:`configuration_properties`.
PAYLOAD_FORWARD = "inertia/pointmass-weight-lbs[0]"
PAYLOAD_AFT = "inertia/pointmass-weight-lbs[1]"
FUEL_TANKS = ("propulsion/tank[0]/contents-lbs", "propulsion/tank[1]/contents-lbs")
FLAP_COMMAND = "fcs/flap-cmd-deg"
GEAR_COMMAND = "gear/gear-cmd-norm"


def _surface_properties() -> tuple[str, ...]:
    names = []
    for surface in FAULT_SURFACES:
        names += [f"fcs/{surface}-cmd-deg", f"fcs/{surface}-act-deg", f"fcs/{surface}-pos-deg",
                  f"fcs/{surface}-pos-rad"]
        names += [f"fault/{surface}/{leaf}" for leaf in ("mode", "stuck-deg", "effectiveness",
                                                         "onset-s")]
    return tuple(names)


#: Every JSBSim property the harness reads or writes (docs/interfaces.md and this module).
HARNESS_PROPERTIES: tuple[str, ...] = (
    "pilot/column-norm", "pilot/wheel-norm", "pilot/pedal-norm",
    *(f"fcs/throttle-cmd-norm[{i}]" for i in range(4)),
    *(f"fcs/throttle-pos-norm[{i}]" for i in range(4)),
    "fcs/pitch-trim-cmd-norm", FLAP_COMMAND, "fcs/flap-pos-deg", GEAR_COMMAND, "gear/gear-pos-norm",
    "icing/eta-final", "icing/t0-s", "icing/tmax-s", "icing/eta", "icing/shape",
    "icing/k-alpha-stall-deg", "aero/alpha-stall-deg", "aero/cl-max",
    "sensors/alpha-deg", "sensors/theta-deg", "sensors/q-deg_sec", "sensors/nz-g",
    "sensors/airspeed-mps",
    "fault/aoa/mode", "fault/aoa/stuck-deg", "fault/aoa/scale", "fault/aoa/bias-deg",
    "fault/aoa/onset-s",
    "fault/yaw-damper/mode", "fault/yaw-damper/onset-s", "fcs/fbw/param/ice-protection-norm",
    *_surface_properties(),
    "fcs/stabilizer-cmd-deg", "fcs/stabilizer-pos-deg", "fcs/stabilizer-pos-rad",
    "fcs/fbw/engaged", "fcs/fbw/elevator-left-cmd-deg", "fcs/fbw/elevator-right-cmd-deg",
    "fcs/fbw/stabilizer-cmd-deg",
    "fcs/ap/engaged", "fcs/ap/airspeed-cmd-mps", "fcs/ap/theta-cmd-deg", "fcs/ap/phi-cmd-deg",
    "fcs/ap/column-cmd-norm", "fcs/ap/aileron-cmd-norm", "fcs/ap/rudder-cmd-norm",
    "fcs/ap/throttle-cmd-norm",
    PAYLOAD_FORWARD, PAYLOAD_AFT, *FUEL_TANKS,
    "inertia/weight-lbs", "inertia/cg-x-in",
)


@dataclass(frozen=True)
class StudyConfiguration:
    """Trim point and configuration of the study (SI and aviation units as named)."""

    altitude_m: float
    airspeed_mps: float
    weight_lbf: float
    cg_mac: float
    flaps_deg: float
    gear_down: bool


@dataclass(frozen=True)
class MassData:
    """Mass data read from the aircraft XML (lbf, inches in the structural frame)."""

    empty_weight_lbf: float
    empty_cg_x_in: float
    payload_x_in: tuple[float, float]
    tank_x_in: tuple[float, ...]
    tank_capacity_lbf: tuple[float, ...]
    lemac_x_in: float
    mac_in: float


def study_configuration() -> StudyConfiguration:
    """Return the default study configuration (see the module docstring)."""
    return StudyConfiguration(STUDY_ALTITUDE_M, STUDY_AIRSPEED_MPS, STUDY_WEIGHT_LBF,
                              STUDY_CG_MAC, STUDY_FLAPS_DEG, STUDY_GEAR_DOWN)


def weight_range_lbf() -> tuple[float, float]:
    """Return the allowed gross-weight range (lbf)."""
    return WEIGHT_RANGE_LBF


def surface_travel_deg(surface: str) -> tuple[float, float]:
    """Return the travel (min, max) of a control surface in degrees.

    Parameters
    ----------
    surface : str
        One of the keys of :data:`SURFACE_TRAVEL_DEG` (e.g. ``"elevator-left"``).

    Raises
    ------
    KeyError
        If the surface is unknown; the message lists the known ones.
    """
    if surface not in SURFACE_TRAVEL_DEG:
        raise KeyError(f"unknown surface {surface!r}; known: {sorted(SURFACE_TRAVEL_DEG)}")
    return SURFACE_TRAVEL_DEG[surface]


def aircraft_file(root: Path | None = None) -> Path:
    """Return the path of the aircraft XML file."""
    root = root or jsbsim_root()
    return root / "aircraft" / AIRCRAFT_NAME / f"{AIRCRAFT_NAME}.xml"


def _number(element: ET.Element | None, what: str, path: Path) -> float:
    if element is None or element.text is None:
        raise ValueError(f"{path}: missing {what}")
    return float(element.text)


def _x_in(location: ET.Element | None, what: str, path: Path) -> float:
    if location is None or location.get("unit", "IN") != "IN":
        raise ValueError(f"{path}: {what} must be a <location unit=\"IN\">")
    return _number(location.find("x"), f"{what}/x", path)


@cache
def mass_data(path: Path | None = None) -> MassData:
    """Read the mass data of the aircraft XML.

    Parameters
    ----------
    path : pathlib.Path, optional
        Aircraft XML file; default :func:`aircraft_file`.

    Returns
    -------
    MassData
        Empty weight and CG, the two payload stations (forward, aft), tank stations and
        capacities, LEMAC station (AERORP minus a quarter chord) and MAC (in).
    """
    path = path or aircraft_file()
    root = ET.parse(path).getroot()
    mass = root.find("mass_balance")
    if mass is None:
        raise ValueError(f"{path}: missing <mass_balance>")
    empty = mass.find("emptywt")
    if empty is None or empty.get("unit") != "LBS":
        raise ValueError(f"{path}: <emptywt unit=\"LBS\"> required")
    points = {pm.get("name"): pm for pm in mass.findall("pointmass")}
    missing = {"payload-forward", "payload-aft"} - set(points)
    if missing:
        raise ValueError(f"{path}: missing point masses {sorted(missing)}")
    order = [pm.get("name") for pm in mass.findall("pointmass")]
    if order[:2] != ["payload-forward", "payload-aft"]:
        raise ValueError(f"{path}: point masses 0 and 1 must be payload-forward, payload-aft")
    tanks = root.findall("propulsion/tank")
    chord = root.find("metrics/chord")
    if chord is None or chord.get("unit") != "FT":
        raise ValueError(f"{path}: <metrics><chord unit=\"FT\"> required")
    mac_in = 12.0 * _number(chord, "metrics/chord", path)
    aerorp = next((loc for loc in root.findall("metrics/location") if loc.get("name") == "AERORP"),
                  None)
    cg = next((loc for loc in mass.findall("location") if loc.get("name") == "CG"), None)
    for tank in tanks:
        if tank.find("capacity") is None or tank.find("capacity").get("unit") != "LBS":
            raise ValueError(f"{path}: every tank needs <capacity unit=\"LBS\">")
    return MassData(
        empty_weight_lbf=_number(empty, "mass_balance/emptywt", path),
        empty_cg_x_in=_x_in(cg, "mass_balance CG", path),
        payload_x_in=tuple(_x_in(points[n].find("location"), f"pointmass {n}", path)
                           for n in ("payload-forward", "payload-aft")),
        tank_x_in=tuple(_x_in(t.find("location"), "tank location", path) for t in tanks),
        tank_capacity_lbf=tuple(_number(t.find("capacity"), "tank capacity", path) for t in tanks),
        lemac_x_in=_x_in(aerorp, "metrics AERORP", path) - 0.25 * mac_in,
        mac_in=mac_in,
    )


def _check(name: str, value: float, allowed: tuple[float, float], unit: str) -> float:
    value = float(value)
    low, high = allowed
    if not (math.isfinite(value) and low <= value <= high):
        raise ValueError(f"aircraft configuration: {name} = {value!r} is outside the allowed range "
                         f"[{low}, {high}] {unit}")
    return value


def cg_station_in(cg_mac: float, data: MassData | None = None) -> float:
    """Return the body station (in) of a CG given as a fraction of the MAC."""
    data = data or mass_data()
    return data.lemac_x_in + cg_mac * data.mac_in


def mass_properties(weight_lbf: float, cg_mac: float = STUDY_CG_MAC) -> dict[str, float]:
    """Return the property values that give a gross weight and a CG position.

    Half of the load above the empty weight is fuel (equally in the wing tanks, clipped to
    their capacity), the rest payload, split between the forward and aft payload stations so
    that the CG lands at ``cg_mac``.

    Parameters
    ----------
    weight_lbf : float
        Gross weight (lbf), within :data:`WEIGHT_RANGE_LBF`.
    cg_mac : float
        CG station as a fraction of the MAC, within :data:`CG_RANGE_MAC`.

    Returns
    -------
    dict
        ``{property: value}`` for the two payload point masses (lbf) and the tank contents (lbf).

    Raises
    ------
    ValueError
        If a value is outside its range (the message names the field and the range).
    """
    weight = _check("weight_lbf", weight_lbf, WEIGHT_RANGE_LBF, "lbf")
    cg = _check("cg_mac", cg_mac, CG_RANGE_MAC, "MAC fraction")
    data = mass_data()
    useful = weight - data.empty_weight_lbf
    n_tanks = len(data.tank_x_in)
    fuel_each = min(FUEL_FRACTION_OF_USEFUL_LOAD * useful / n_tanks, *data.tank_capacity_lbf)
    payload = useful - n_tanks * fuel_each
    moment = (weight * cg_station_in(cg, data) - data.empty_weight_lbf * data.empty_cg_x_in
              - fuel_each * sum(data.tank_x_in))
    x_fwd, x_aft = data.payload_x_in
    aft = (moment - payload * x_fwd) / (x_aft - x_fwd)
    forward = payload - aft
    if forward < 0.0 or aft < 0.0:
        raise ValueError(f"aircraft configuration: weight_lbf = {weight} with cg_mac = {cg} "
                         "cannot be reached with non-negative payload at the two payload "
                         "stations")
    values = {PAYLOAD_FORWARD: forward, PAYLOAD_AFT: aft}
    values.update({tank: fuel_each for tank in FUEL_TANKS})
    return values


def configuration_properties(weight_lbf: float = STUDY_WEIGHT_LBF, cg_mac: float = STUDY_CG_MAC,
                             flaps_deg: float = STUDY_FLAPS_DEG,
                             gear_down: bool = STUDY_GEAR_DOWN) -> dict[str, float]:
    """Return the property values of a complete configuration (mass, flaps, gear).

    Parameters
    ----------
    weight_lbf, cg_mac
        As in :func:`mass_properties`.
    flaps_deg : float
        One of :data:`FLAP_SETTINGS_DEG`.
    gear_down : bool
        Landing gear extended.

    Raises
    ------
    ValueError
        If the flap setting is not one of the aircraft's, or the mass is out of range.
    """
    if float(flaps_deg) not in FLAP_SETTINGS_DEG:
        raise ValueError(f"aircraft configuration: flaps_deg = {flaps_deg!r} is not one of "
                         f"{FLAP_SETTINGS_DEG}")
    values = mass_properties(weight_lbf, cg_mac)
    values[FLAP_COMMAND] = float(flaps_deg)
    values[GEAR_COMMAND] = 1.0 if gear_down else 0.0
    return values
