"""Stall limits of the aircraft, evaluated from its JSBSim XML (no retyped tables).

* :func:`stall_alpha_deg` is ``aero/alpha-stall-deg`` of ``transport747.xml``:
  alpha_c(flaps, Mach, eta) = alpha_c0(Mach, flaps) - k_alpha_stall * eta.
* :func:`stall_speed_mps` is the 1-g stall speed ``sqrt(2 W / (rho S CLmax))`` with CLmax the
  model's ``aero/cl-max`` (wing-body lift at alpha_c, stabilizer and elevators at zero, thrust
  not counted). ``aero/cl-max`` depends on the dynamic pressure through the aeroelastic
  lift-slope factor, so the stall dynamic pressure ``W / (S CLmax)`` is found by fixed-point
  iteration (it converges in a few steps: the factor changes by 5e-4 per psf).

Both evaluate the same ``<function>`` elements JSBSim flies, through :mod:`icerisk.xmlfunc`; the
icing factor of the lift slope comes from ``systems/icing.xml`` for the chosen ice shape and the
default stall-AOA loss per unit eta from ``systems/interface.xml``. Inputs may be floats or
numpy arrays that broadcast together.
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import cache
from pathlib import Path

import numpy as np

from icerisk import aircraft, xmlfunc
from icerisk.paths import jsbsim_root

#: Allowed input ranges (name: (low, high)), units in the names.
LIMITS = {
    "flaps_deg": (0.0, 30.0),
    "mach": (0.0, 0.95),
    "eta": (0.0, 0.4),
    "altitude_m": (-300.0, 15_000.0),
    "weight_lbf": aircraft.WEIGHT_RANGE_LBF,
}
#: Ice shapes of ``icing/shape``.
ICE_SHAPES = {"all": 0, "tail": 1, "wing": 2}

LBF_TO_N = 4.4482216152605
FT2_TO_M2 = 0.09290304
PSF_TO_PA = 47.88025898
#: ISA sea-level values and gas constants (SI).
ISA_T0_K = 288.15
ISA_P0_PA = 101_325.0
ISA_LAPSE_K_PER_M = 0.0065
ISA_TROPOPAUSE_M = 11_000.0
GAS_CONSTANT_J_KG_K = 287.05287
G0_MPS2 = 9.80665
#: Fixed-point iterations on the stall dynamic pressure and their convergence tolerance (psf).
STALL_Q_ITERATIONS = 30
STALL_Q_TOLERANCE_PSF = 1e-6

ALPHA_STALL = "aero/alpha-stall-deg"
CL_MAX = "aero/cl-max"


def _validate(name: str, value) -> np.ndarray:
    array = np.asarray(value, dtype=float)
    low, high = LIMITS[name]
    bad = ~((array >= low) & (array <= high))  # also catches NaN
    if np.any(bad):
        first = array[bad].flat[0] if array.ndim else float(array)
        raise ValueError(f"icerisk.envelope: {name} = {first!r} is outside the allowed range "
                         f"[{low}, {high}]")
    return array


def _shape_index(shape: str) -> int:
    if shape not in ICE_SHAPES:
        raise ValueError(f"icerisk.envelope: shape = {shape!r} is not one of {sorted(ICE_SHAPES)}")
    return ICE_SHAPES[shape]


@cache
def _aero_functions(root: Path) -> xmlfunc.FunctionSet:
    return xmlfunc.load_functions(aircraft.aircraft_file(root))


@cache
def _system(root: Path, name: str):
    return xmlfunc.parse_xml_file(root / "systems" / f"{name}.xml")


@cache
def _icing_factor(root: Path, term: str) -> xmlfunc.XmlFunction:
    name = f"icing/k/{term}"
    for component in _system(root, "icing").iter("fcs_function"):
        if component.get("name") == name:
            return xmlfunc.parse_function(component.find("function"))
    raise ValueError(f"{root / 'systems' / 'icing.xml'}: no fcs_function {name!r}")


@cache
def default_k_alpha_stall_deg(root: Path | None = None) -> float:
    """Return the declared default of ``icing/k-alpha-stall-deg`` (deg per unit eta).

    Read from ``systems/interface.xml``, where the property is declared.
    """
    root = root or jsbsim_root()
    for prop in _system(root, "interface").iter("property"):
        if (prop.text or "").strip() == "icing/k-alpha-stall-deg":
            return float(prop.get("value"))
    raise ValueError(f"{root / 'systems' / 'interface.xml'}: icing/k-alpha-stall-deg not declared")


@cache
def wing_area_m2(root: Path | None = None) -> float:
    """Return the reference wing area of the aircraft XML (m^2)."""
    root = root or jsbsim_root()
    path = aircraft.aircraft_file(root)
    element = xmlfunc.parse_xml_file(path).find("metrics/wingarea")
    if element is None or element.get("unit") != "FT2":
        raise ValueError(f"{path}: <metrics><wingarea unit=\"FT2\"> required")
    return float(element.text) * FT2_TO_M2


def _evaluate(functions: xmlfunc.FunctionSet, target: str, props: Mapping) -> np.ndarray:
    """Evaluate one named function and the functions it reads, from ``props``."""
    values = dict(props)

    def value_of(name: str):
        if name not in values:
            if name not in functions.functions:
                raise KeyError(f"icerisk.envelope: {target} needs property {name!r}, which is "
                               "neither an input nor a function of the aircraft XML")
            function = functions.functions[name]
            for needed in function.required_properties:
                value_of(needed)
            values[name] = function(values)
        return values[name]

    return np.asarray(value_of(target), dtype=float)


def _inputs(root: Path, flaps_deg, mach, eta, shape: str, k_alpha_stall_deg) -> dict:
    k_alpha = default_k_alpha_stall_deg(root) if k_alpha_stall_deg is None else k_alpha_stall_deg
    return {
        "velocities/mach": _validate("mach", mach),
        "fcs/flap-pos-deg": _validate("flaps_deg", flaps_deg),
        "icing/eta": _validate("eta", eta),
        "icing/k-alpha-stall-deg": np.asarray(float(k_alpha)),
        "icing/k/CL_alpha": np.asarray(_icing_factor(root, "CL_alpha")(
            {"icing/shape": float(_shape_index(shape))}), dtype=float),
    }


def _scalar_or_array(value: np.ndarray):
    return float(value) if value.ndim == 0 else value


def stall_alpha_deg(flaps_deg, mach, eta, *, shape: str = "all",
                    k_alpha_stall_deg: float | None = None, root: Path | None = None):
    """Return the stall angle of attack alpha_c (deg, from the FRL).

    Parameters
    ----------
    flaps_deg : float or array_like
        Flap deflection (deg), 0-30.
    mach : float or array_like
        Mach number, 0-0.95.
    eta : float or array_like
        Icing severity factor, 0-0.4.
    shape : {"all", "tail", "wing"}
        Ice shape (does not change alpha_c; accepted for a uniform signature).
    k_alpha_stall_deg : float, optional
        Stall AOA loss per unit eta (deg); default the XML's ``icing/k-alpha-stall-deg``.
    root : pathlib.Path, optional
        JSBSim root; default :func:`icerisk.paths.jsbsim_root`.

    Returns
    -------
    float or numpy.ndarray
        alpha_c in degrees (an array if any input is one).

    Raises
    ------
    ValueError
        If an input is outside its range (the message names it and the range).
    """
    root = root or jsbsim_root()
    props = _inputs(root, flaps_deg, mach, eta, shape, k_alpha_stall_deg)
    return _scalar_or_array(_evaluate(_aero_functions(root), ALPHA_STALL, props))


def cl_max(flaps_deg, mach, eta, qbar_psf, *, shape: str = "all",
           k_alpha_stall_deg: float | None = None, root: Path | None = None):
    """Return the model's CLmax (``aero/cl-max``) at a dynamic pressure.

    Parameters
    ----------
    flaps_deg, mach, eta, shape, k_alpha_stall_deg, root
        As in :func:`stall_alpha_deg`.
    qbar_psf : float or array_like
        Dynamic pressure (lbf/ft^2), which sets the aeroelastic lift-slope factor.

    Returns
    -------
    float or numpy.ndarray
        Wing-body CLmax (-).
    """
    root = root or jsbsim_root()
    props = _inputs(root, flaps_deg, mach, eta, shape, k_alpha_stall_deg)
    props["aero/qbar-psf"] = np.asarray(qbar_psf, dtype=float)
    return _scalar_or_array(_evaluate(_aero_functions(root), CL_MAX, props))


def isa_density_kg_m3(altitude_m) -> np.ndarray:
    """Return the ISA air density (kg/m^3) at a geopotential altitude (m), up to 20 km."""
    h = np.asarray(altitude_m, dtype=float)
    t_trop = ISA_T0_K - ISA_LAPSE_K_PER_M * np.minimum(h, ISA_TROPOPAUSE_M)
    exponent = G0_MPS2 / (GAS_CONSTANT_J_KG_K * ISA_LAPSE_K_PER_M)
    p_trop = ISA_P0_PA * (t_trop / ISA_T0_K) ** exponent
    above = np.maximum(h - ISA_TROPOPAUSE_M, 0.0)
    pressure = p_trop * np.exp(-G0_MPS2 * above / (GAS_CONSTANT_J_KG_K * t_trop))
    return pressure / (GAS_CONSTANT_J_KG_K * t_trop)


def stall_speed_mps(weight_lbf, flaps_deg, mach, eta, altitude_m, *, shape: str = "all",
                    k_alpha_stall_deg: float | None = None, root: Path | None = None):
    """Return the 1-g stall speed V_c (true airspeed, m/s).

    V_c = sqrt(2 W / (rho S CLmax)), with CLmax the model's ``aero/cl-max`` at the flap
    setting, Mach number and icing severity, evaluated at the stall dynamic pressure
    W / (S CLmax) (fixed-point iteration), rho the ISA density at ``altitude_m`` and S the
    reference area of the aircraft XML.

    Parameters
    ----------
    weight_lbf : float or array_like
        Gross weight (lbf), within :data:`icerisk.aircraft.WEIGHT_RANGE_LBF`.
    flaps_deg, mach, eta, shape, k_alpha_stall_deg, root
        As in :func:`stall_alpha_deg`.
    altitude_m : float or array_like
        Altitude (m), -300 to 15,000.

    Returns
    -------
    float or numpy.ndarray
        Stall speed, true airspeed in m/s.

    Raises
    ------
    ValueError
        If an input is outside its range, or the iteration does not converge.
    """
    root = root or jsbsim_root()
    weight = _validate("weight_lbf", weight_lbf)
    altitude = _validate("altitude_m", altitude_m)
    area_ft2 = wing_area_m2(root) / FT2_TO_M2
    qbar = np.asarray(weight / (area_ft2 * 1.5))
    for _ in range(STALL_Q_ITERATIONS):
        clmax = np.asarray(cl_max(flaps_deg, mach, eta, qbar, shape=shape,
                                  k_alpha_stall_deg=k_alpha_stall_deg, root=root))
        updated = weight / (area_ft2 * clmax)
        converged = np.all(np.abs(updated - qbar) < STALL_Q_TOLERANCE_PSF)
        qbar = updated
        if converged:
            break
    else:
        raise ValueError("icerisk.envelope: stall dynamic-pressure iteration did not converge")
    speed = np.sqrt(2.0 * weight * LBF_TO_N / (isa_density_kg_m3(altitude) * wing_area_m2(root)
                                               * clmax))
    return _scalar_or_array(np.asarray(speed))
