"""Aerodynamic polars of the aircraft, evaluated by JSBSim straight from its XML.

For a flap setting, Mach number and altitude, and each icing severity eta asked, the aircraft
is put by JSBSim's initial conditions at each angle of attack (no sideslip, no rates,
stabilizer and elevators at 0, gear up, eta held at its value, ice shape as asked) and the
axis sums of ``transport747.xml`` are read and made coefficients:

* CL, CD, CY: the LIFT, DRAG and SIDE axes over ``qbar S`` (wind axes);
* Cm: the PITCH axis over ``qbar S cbar``; Cl, Cn (stability axes) over ``qbar S b``;
* CY_beta, Cl_beta, Cn_beta (1/rad): central differences over sideslip +-``BETA_STEP_DEG``.

The rate terms (names ending in ``_q``, ``_alphadot``, ``_p``, ``_r``) are left out: the polar is
static, and JSBSim's alpha-dot at an untrimmed initial condition is that of the accelerating
aircraft, not zero.

The stall of each eta is marked where the polar's CL is largest on its alpha grid
(``alpha_c_deg``, ``cl_max``), next to what :mod:`icerisk.envelope` reads from the same XML by
its own evaluator (``envelope_alpha_c_deg``, ``envelope_cl_max``): two code paths, which agree
within the alpha grid step (tests/test_polar.py).
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from icerisk import aircraft, envelope
from icerisk.fdm.session import FDMSession, session
from icerisk.xmlfunc import load_functions

#: Allowed ranges of the inputs (the aircraft tables' coverage); units in the names.
LIMITS = {
    "mach": (0.1, 0.9),
    "eta": (0.0, 0.4),
    "alpha_deg": (-10.0, 40.0),
    "altitude_m": (0.0, 12_000.0),
}
ICE_SHAPES = {"all": 0, "tail": 1, "wing": 2}
#: Sideslip step of the lateral static derivatives (deg): the beta terms are linear in beta
#: except CD_beta, which the side, roll and yaw axes do not contain.
BETA_STEP_DEG = 1.0
DEG_TO_RAD = np.pi / 180.0
#: Columns of the polar table, units in the names.
COLUMNS = ("eta", "alpha_deg", "CL", "CD", "Cm", "CY_beta_per_rad", "Cl_beta_per_rad",
           "Cn_beta_per_rad")
STALL_COLUMNS = ("eta", "alpha_c_deg", "cl_max", "envelope_alpha_c_deg", "envelope_cl_max")
#: Suffixes of the rate terms, which a static polar leaves out.
RATE_SUFFIXES = ("_q", "_alphadot", "_p", "_r")
AXES = {"LIFT": "CL", "DRAG": "CD", "SIDE": "CY", "PITCH": "Cm", "ROLL": "Cl", "YAW": "Cn"}


@dataclass(frozen=True)
class Polar:
    """A polar table and the stall marked on it.

    Attributes
    ----------
    flaps_deg, mach, altitude_m, shape
        The condition evaluated (deg, -, m, ice shape).
    rows : dict of str to numpy.ndarray
        One array per name of :data:`COLUMNS`, one entry per (eta, alpha) pair.
    stall : dict of str to numpy.ndarray
        One array per name of :data:`STALL_COLUMNS`, one entry per eta.
    """

    flaps_deg: float
    mach: float
    altitude_m: float
    shape: str
    rows: dict
    stall: dict


def _check_range(name: str, values) -> np.ndarray:
    array = np.atleast_1d(np.asarray(values, dtype=float))
    low, high = LIMITS[name]
    bad = ~((array >= low) & (array <= high))
    if array.size == 0 or np.any(bad):
        shown = array[bad][0] if np.any(bad) else "an empty list"
        raise ValueError(f"icerisk.fdm.polar: {name} = {shown!r} is outside the allowed range "
                         f"[{low}, {high}]")
    return array


def _axis_names(fdm: FDMSession) -> dict[str, tuple[str, ...]]:
    functions = load_functions(aircraft.aircraft_file(fdm.root))
    return {axis: tuple(name for name in functions.axes[axis]
                        if not name.endswith(RATE_SUFFIXES)) for axis in AXES}


def _coefficients(fdm: FDMSession, axes: dict, alpha_deg: float, beta_deg: float) -> dict:
    fdm.set("ic/alpha-deg", float(alpha_deg))
    fdm.set("ic/beta-deg", float(beta_deg))
    fdm.exec.run_ic()
    qbar_area = fdm.get("aero/qbar-area")
    scale = {"PITCH": qbar_area * fdm.get("metrics/cbarw-ft"),
             "ROLL": qbar_area * fdm.get("metrics/bw-ft"),
             "YAW": qbar_area * fdm.get("metrics/bw-ft")}
    return {AXES[axis]: sum(fdm.get(name) for name in names) / scale.get(axis, qbar_area)
            for axis, names in axes.items()}


def polar(flaps_deg: float, mach: float, etas, alphas_deg, *, altitude_m: float = 3000.0,
          shape: str = "all", weight_lbf: float | None = None) -> Polar:
    """Evaluate CL, CD, Cm and CY_beta, Cl_beta, Cn_beta against alpha through JSBSim.

    Parameters
    ----------
    flaps_deg : float
        Flap setting (deg), one of :data:`icerisk.aircraft.FLAP_SETTINGS_DEG`.
    mach : float
        Mach number, 0.1-0.9.
    etas : sequence of float
        Icing severities, each 0-0.4.
    alphas_deg : sequence of float
        Angles of attack (deg, FRL), each -10 to 40, increasing.
    altitude_m : float
        Altitude (m, 0-12,000): with the Mach number it sets the dynamic pressure, on which
        the lift slope depends (aeroelastic factor).
    shape : {"all", "tail", "wing"}
        Ice shape (published Twin Otter K set).
    weight_lbf : float, optional
        Gross weight (lbf); default the study weight. Only the CG position matters (0.25 MAC).

    Returns
    -------
    Polar
        The table and the stall marked per eta.

    Raises
    ------
    ValueError
        If an input is outside its range or the alphas do not increase (checked before any
        evaluation).
    """
    if float(flaps_deg) not in aircraft.FLAP_SETTINGS_DEG:
        raise ValueError(f"icerisk.fdm.polar: flaps_deg = {flaps_deg!r} is not one of "
                         f"{aircraft.FLAP_SETTINGS_DEG}")
    if shape not in ICE_SHAPES:
        raise ValueError(f"icerisk.fdm.polar: shape = {shape!r} is not one of {sorted(ICE_SHAPES)}")
    mach = float(_check_range("mach", mach)[0])
    altitude_m = float(_check_range("altitude_m", altitude_m)[0])
    etas = _check_range("eta", etas)
    alphas = _check_range("alpha_deg", alphas_deg)
    if alphas.size < 3 or np.any(np.diff(alphas) <= 0):
        raise ValueError("icerisk.fdm.polar: alphas_deg must hold at least 3 increasing values")
    study = aircraft.study_configuration()
    fdm = session()
    axes = _axis_names(fdm)
    rows = {name: [] for name in COLUMNS}
    stall = {name: [] for name in STALL_COLUMNS}
    for eta in etas:
        fdm.set_initial_conditions(altitude_m, mach=mach)
        props = aircraft.configuration_properties(
            study.weight_lbf if weight_lbf is None else weight_lbf, study.cg_mac,
            flaps_deg, False)
        props.update({"icing/eta-final": float(eta), "icing/t0-s": 0.0, "icing/tmax-s": 0.0,
                      "icing/shape": float(ICE_SHAPES[shape])})
        fdm.reset(props)
        qbar_psf = fdm.get("aero/qbar-psf")
        cl_curve = []
        for alpha in alphas:
            level = _coefficients(fdm, axes, alpha, 0.0)
            right = _coefficients(fdm, axes, alpha, BETA_STEP_DEG)
            left = _coefficients(fdm, axes, alpha, -BETA_STEP_DEG)
            step_rad = 2.0 * BETA_STEP_DEG * DEG_TO_RAD
            rows["eta"].append(float(eta))
            rows["alpha_deg"].append(float(alpha))
            for name in ("CL", "CD", "Cm"):
                rows[name].append(level[name])
            for name in ("CY", "Cl", "Cn"):
                rows[f"{name}_beta_per_rad"].append((right[name] - left[name]) / step_rad)
            cl_curve.append(level["CL"])
        peak = int(np.argmax(cl_curve))
        stall["eta"].append(float(eta))
        stall["alpha_c_deg"].append(float(alphas[peak]))
        stall["cl_max"].append(float(cl_curve[peak]))
        stall["envelope_alpha_c_deg"].append(envelope.stall_alpha_deg(flaps_deg, mach, eta,
                                                                      shape=shape))
        stall["envelope_cl_max"].append(envelope.cl_max(flaps_deg, mach, eta, qbar_psf,
                                                        shape=shape))
    return Polar(float(flaps_deg), mach, altitude_m, shape,
                 {k: np.asarray(v) for k, v in rows.items()},
                 {k: np.asarray(v) for k, v in stall.items()})


def _write_csv(path: Path, columns: tuple[str, ...], table: dict) -> None:
    with path.open("w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(columns)
        for row in zip(*(table[c] for c in columns), strict=True):
            writer.writerow([f"{value:.6g}" for value in row])


def _plot(result: Polar, path: Path) -> None:
    import matplotlib.pyplot as plt

    panels = (("CL", "CL (-)"), ("CD", "CD (-)"), ("Cm", "Cm (-, about the CG at 0.25 MAC)"),
              ("CY_beta_per_rad", "CY_beta (1/rad)"), ("Cl_beta_per_rad", "Cl_beta (1/rad)"),
              ("Cn_beta_per_rad", "Cn_beta (1/rad)"))
    etas = result.stall["eta"]
    colours = plt.get_cmap("viridis")(np.linspace(0.0, 0.75, etas.size))
    styles = ("-", "--", "-.", ":")
    fig, axes = plt.subplots(2, 3, figsize=(13, 7.5), constrained_layout=True)
    for ax, (column, label) in zip(axes.flat, panels, strict=True):
        for index, eta in enumerate(etas):
            mine = result.rows["eta"] == eta
            ax.plot(result.rows["alpha_deg"][mine], result.rows[column][mine],
                    color=colours[index], linestyle=styles[index % len(styles)],
                    label=f"eta {eta:g}")
            ax.axvline(result.stall["alpha_c_deg"][index], color=colours[index],
                       linestyle=styles[index % len(styles)], linewidth=0.6, alpha=0.6)
        if column == "CL":
            ax.scatter(result.stall["alpha_c_deg"], result.stall["cl_max"], color=colours,
                       marker="o", zorder=3, label="alpha_c, CLmax")
            for index in range(etas.size):
                ax.annotate(f"{result.stall['cl_max'][index]:.2f} at "
                            f"{result.stall['alpha_c_deg'][index]:.1f} deg",
                            (result.stall["alpha_c_deg"][index], result.stall["cl_max"][index]),
                            textcoords="offset points", xytext=(4, 4), fontsize=7)
        ax.set_xlabel("angle of attack alpha (deg, from the FRL)")
        ax.set_ylabel(label)
        ax.grid(True, linewidth=0.3)
    axes.flat[0].legend(fontsize=8, loc="lower right")
    fig.suptitle(f"transport747 polar: flaps {result.flaps_deg:g} deg, Mach {result.mach:g}, "
                 f"{result.altitude_m:g} m, {result.shape} iced (thin lines: alpha_c per eta)")
    fig.savefig(path, dpi=120)
    plt.close(fig)


def write_polar(out_dir, flaps_deg: float, mach: float, etas, alphas_deg, **kwargs) -> Polar:
    """Evaluate :func:`polar` and write ``polar.csv``, ``stall.csv`` and ``polar.png``.

    Parameters
    ----------
    out_dir : str or pathlib.Path
        Output folder (created if needed).
    flaps_deg, mach, etas, alphas_deg, **kwargs
        As in :func:`polar`.

    Returns
    -------
    Polar
        The evaluated polar.
    """
    result = polar(flaps_deg, mach, etas, alphas_deg, **kwargs)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    _write_csv(out / "polar.csv", COLUMNS, result.rows)
    _write_csv(out / "stall.csv", STALL_COLUMNS, result.stall)
    _plot(result, out / "polar.png")
    return result
