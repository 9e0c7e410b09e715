"""U.S. Standard Atmosphere 1976 (0 to 86 km geometric), vectorised over altitude.

The seven layers of the 1976 standard are defined in geopotential altitude with the constants of
the standard (g0 = 9.80665 m/s^2, R* = 8.31432 J/(mol K), M0 = 28.9644 g/mol, Earth radius for
the geopotential conversion r0 = 6356.766 km, gamma = 1.4). Inputs are geometric altitudes above
sea level, as JSBSim's ``position/h-sl-ft``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

G0_MPS2 = 9.80665
R_STAR_J_PER_MOL_K = 8.31432
M0_KG_PER_MOL = 0.0289644
R_AIR_J_PER_KG_K = R_STAR_J_PER_MOL_K / M0_KG_PER_MOL
GAMMA_AIR = 1.4
EARTH_RADIUS_GEOPOTENTIAL_M = 6_356_766.0

M_PER_FT = 0.3048
PA_PER_PSF = 4.4482216152605 / M_PER_FT**2
KGPM3_PER_SLUGPFT3 = 14.593902937206364 / M_PER_FT**3
RANKINE_PER_KELVIN = 1.8

#: Layer base geopotential altitudes (m) and temperature lapse rates (K/m).
_BASE_H_M = np.array([0.0, 11_000.0, 20_000.0, 32_000.0, 47_000.0, 51_000.0, 71_000.0])
_LAPSE_K_PER_M = np.array([-6.5e-3, 0.0, 1.0e-3, 2.8e-3, 0.0, -2.8e-3, -2.0e-3])
_TOP_H_M = 84_852.0
_SEA_LEVEL_T_K = 288.15
_SEA_LEVEL_P_PA = 101_325.0
_GMR = G0_MPS2 * M0_KG_PER_MOL / R_STAR_J_PER_MOL_K  # K/m


def _layer_bases() -> tuple[np.ndarray, np.ndarray]:
    temperatures, pressures = [_SEA_LEVEL_T_K], [_SEA_LEVEL_P_PA]
    for i in range(1, _BASE_H_M.size):
        t, p = _layer_state(temperatures[-1], pressures[-1], _LAPSE_K_PER_M[i - 1],
                            _BASE_H_M[i] - _BASE_H_M[i - 1])  # fmt: skip
        temperatures.append(t)
        pressures.append(p)
    return np.array(temperatures), np.array(pressures)


def _layer_state(t_base, p_base, lapse, dh):
    t = t_base + lapse * dh
    with np.errstate(divide="ignore", invalid="ignore"):
        gradient = p_base * (t_base / t) ** (_GMR / np.where(lapse != 0.0, lapse, 1.0))
    isothermal = p_base * np.exp(-_GMR * dh / t_base)
    return t, np.where(lapse != 0.0, gradient, isothermal)


_BASE_T_K, _BASE_P_PA = _layer_bases()


@dataclass(frozen=True)
class AirState:
    """Standard-atmosphere state (SI), arrays of the altitude's shape."""

    temperature_k: np.ndarray
    pressure_pa: np.ndarray
    density_kgpm3: np.ndarray
    speed_of_sound_mps: np.ndarray


def geopotential_altitude_m(altitude_m):
    """Return the geopotential altitude (m) of a geometric altitude (m): h r0 / (r0 + h)."""
    altitude_m = np.asarray(altitude_m, dtype=float)
    return altitude_m * EARTH_RADIUS_GEOPOTENTIAL_M / (EARTH_RADIUS_GEOPOTENTIAL_M + altitude_m)


def standard_atmosphere(altitude_m, nan_for_non_finite: bool = False) -> AirState:
    """Temperature, pressure, density and speed of sound of the 1976 standard atmosphere.

    Parameters
    ----------
    altitude_m : float or numpy.ndarray
        Geometric altitude above mean sea level (m), -5 km .. 86 km (below sea level the
        first layer is extended).
    nan_for_non_finite : bool, optional
        Give NaN values for a non-finite altitude instead of raising (a diverged draw of a
        batch, which the simulation then ends as ``non_finite``).

    Returns
    -------
    AirState
        Values in K, Pa, kg/m^3 and m/s.

    Raises
    ------
    ValueError
        If an altitude is outside [-5000, 86000] m, or not finite (unless
        ``nan_for_non_finite``).
    """
    altitude_m = np.asarray(altitude_m, dtype=float)
    finite = np.isfinite(altitude_m)
    if not nan_for_non_finite and not np.all(finite):
        raise ValueError("standard_atmosphere: altitude_m must be finite and within "
                         f"[-5000, 86000] m, got {np.count_nonzero(~finite)} non-finite")
    known = np.where(finite, altitude_m, 0.0)  # the non-finite ones get NaN values below
    if np.any((known < -5e3) | (known > 86e3)):
        raise ValueError(
            "standard_atmosphere: altitude_m must be finite and within [-5000, 86000] m, got "
            f"min {np.min(altitude_m[finite]):.6g}, max {np.max(altitude_m[finite]):.6g}"
        )
    h = np.minimum(geopotential_altitude_m(known), _TOP_H_M)
    layer = np.clip(np.searchsorted(_BASE_H_M, h, side="right") - 1, 0, _BASE_H_M.size - 1)
    temperature, pressure = _layer_state(
        _BASE_T_K[layer], _BASE_P_PA[layer], _LAPSE_K_PER_M[layer], h - _BASE_H_M[layer]
    )
    temperature = np.where(finite, temperature, np.nan)
    pressure = np.where(finite, pressure, np.nan)
    density = pressure / (R_AIR_J_PER_KG_K * temperature)
    sound = np.sqrt(GAMMA_AIR * R_AIR_J_PER_KG_K * temperature)
    return AirState(temperature, pressure, density, sound)


@dataclass(frozen=True)
class AirStateImperial:
    """Standard-atmosphere state in JSBSim units, arrays of the altitude's shape."""

    temperature_r: np.ndarray
    pressure_psf: np.ndarray
    density_slugpft3: np.ndarray
    speed_of_sound_fps: np.ndarray
    density_ratio: np.ndarray


def standard_atmosphere_ft(altitude_ft, nan_for_non_finite: bool = False) -> AirStateImperial:
    """:func:`standard_atmosphere` with the altitude in ft and the results in JSBSim units.

    Returns temperature (Rankine), pressure (lbf/ft^2), density (slug/ft^3), speed of sound
    (ft/s) and density ratio rho / rho_SL (dimensionless).
    """
    air = standard_atmosphere(np.asarray(altitude_ft, dtype=float) * M_PER_FT,
                              nan_for_non_finite)
    sea_level_density = _SEA_LEVEL_P_PA / (R_AIR_J_PER_KG_K * _SEA_LEVEL_T_K)
    return AirStateImperial(
        temperature_r=air.temperature_k * RANKINE_PER_KELVIN,
        pressure_psf=air.pressure_pa / PA_PER_PSF,
        density_slugpft3=air.density_kgpm3 / KGPM3_PER_SLUGPFT3,
        speed_of_sound_fps=air.speed_of_sound_mps / M_PER_FT,
        density_ratio=air.density_kgpm3 / sea_level_density,
    )
