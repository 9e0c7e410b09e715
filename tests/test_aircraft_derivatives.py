"""transport747 stability and control derivatives by small perturbations of the trimmed model.

Each derivative is a central difference of JSBSim's aerodynamic forces and moments
(``forces/fw*-aero-lbs``, ``moments/m-aero-lbsft`` and the stability-axis rolling and yawing
moments) about the trim, with one state or surface perturbed through the initial conditions
(``run_ic``, no time step). JSBSim derives alpha-dot from the accelerations of that state, so a
perturbation of alpha or q also produces an alpha-dot; its contribution, read from the model's
own alpha-dot terms, is removed to get the published (alpha-dot = 0) derivatives, and the
alpha-dot derivatives are checked from the same terms. Surfaces are moved exactly with the
fault channel (stuck at trim +- 1 deg). Rates are perturbed about the stability axes.
"""

import math

import pytest

from icerisk import aircraft
from icerisk.fdm import session as fdm

D2R = math.pi / 180.0

CONDITIONS = {
    2: dict(ic=dict(altitude_ft=100.0, mach=0.25), weight=564_032, flaps=20.0),
    5: dict(ic=dict(altitude_ft=20_000.0, mach=0.50), weight=636_636, flaps=0.0),
    9: dict(ic=dict(altitude_ft=40_000.0, mach=0.80), weight=636_636, flaps=0.0),
}
#: Published derivatives (transport-747.md). Longitudinal: Heffley & Jewell table [V].
#: Lateral: condition 2 the flaps-20 set [V, two transcriptions]; condition 5 the CR-2144
#: digitized 20,000 ft / Mach 0.50 column [T]; condition 9 Etkin & Reid [T] with the aileron
#: sign converted to right-roll-positive (Cl_da 1.368e-2, Cn_da 1.973e-4).
REFERENCE = {
    2: dict(CL_alpha=5.70, CD_alpha=0.66, Cm_alpha=-1.26, CL_q=5.40, Cm_q=-20.8,
            CL_alphadot=6.7, Cm_alphadot=-3.2, CL_de=0.338, Cm_de=-1.34,
            CY_beta=-0.96, Cl_beta=-0.221, Cn_beta=0.150, Cl_p=-0.45, Cn_p=-0.121, Cl_r=0.101,
            Cn_r=-0.30, Cl_da=0.0461, Cn_da=0.0064, CY_dr=0.175, Cl_dr=0.007, Cn_dr=-0.109),
    5: dict(CL_alpha=4.67, CD_alpha=0.366, Cm_alpha=-1.146, CL_q=5.13, Cm_q=-20.7,
            CL_alphadot=6.53, Cm_alphadot=-3.35, CL_de=0.356, Cm_de=-1.43,
            CY_beta=-0.90, Cl_beta=-0.19, Cn_beta=0.145, Cl_p=-0.32, Cn_p=-0.07, Cl_r=0.22,
            Cn_r=-0.28, Cl_da=0.013, Cn_da=0.0016, CY_dr=0.145, Cl_dr=0.005, Cn_dr=-0.11),
    9: dict(CL_alpha=4.92, CD_alpha=0.425, Cm_alpha=-1.033, CL_q=6.00, Cm_q=-24.0,
            CL_alphadot=5.91, Cm_alphadot=-6.41, CL_de=0.367, Cm_de=-1.45,
            CY_beta=-0.8771, Cl_beta=-0.2797, Cn_beta=0.1946, Cl_p=-0.3295, Cn_p=-0.04073,
            Cl_r=0.3040, Cn_r=-0.2737, Cl_da=1.368e-2, Cn_da=1.973e-4, CY_dr=0.1146,
            Cl_dr=6.976e-3, Cn_dr=-0.1257),
}
#: Relative tolerances, sized to the scatter between the republished sources:
#: CL_alpha 3 % (Hanke's rigid slope and Heffley's differ by 2-3 % once aeroelasticity is
#: removed); CD_alpha 5 % (the drag polar is a fit through CD and CD_alpha, read to 2 digits);
#: Cm_alpha 4 % and Cm_q 4 % (Heffley vs Etkin 1 %, Hanke graphs vs Heffley 3-6 % at Mach 0.3-0.6);
#: CL_q, CL_alphadot, Cm_alphadot 5 % (Heffley vs Etkin 1-1.5 % at condition 9; the sign of
#: CL_alphadot differs between republications); CL_de, Cm_de 3 % (Heffley vs Etkin 0.6 %);
#: lateral 3 % at conditions 2 and 9 (two transcriptions agree), 10 % at condition 5 (digitized
#: curves, +-10-20 %).
RELATIVE = dict(CL_alpha=0.03, CD_alpha=0.05, Cm_alpha=0.04, CL_q=0.05, Cm_q=0.04,
                CL_alphadot=0.05, Cm_alphadot=0.05, CL_de=0.03, Cm_de=0.03)
LATERAL_RELATIVE = {2: 0.03, 5: 0.10, 9: 0.03}
#: No absolute floor: a floor as large as the smallest published derivatives (Cn_da 2e-4 at
#: condition 9) would let a wrongly signed one pass. The relative tolerances hold for every
#: derivative (the model's tables reproduce the published values to 0.2 % or better).


@pytest.fixture(scope="module")
def session():
    return fdm.session()


def coefficients(session):
    qs, b, c = (session.get(n) for n in ("aero/qbar-area", "metrics/bw-ft", "metrics/cbarw-ft"))
    return dict(
        CL=session.get("forces/fwz-aero-lbs") / qs, CD=session.get("forces/fwx-aero-lbs") / qs,
        CY=session.get("forces/fwy-aero-lbs") / qs,
        Cl=session.get("moments/roll-stab-aero-lbsft") / (qs * b),
        Cm=session.get("moments/m-aero-lbsft") / (qs * c),
        Cn=session.get("moments/yaw-stab-aero-lbsft") / (qs * b),
        CL_adot_term=session.get("aero/coefficient/CL_alphadot") / qs,
        Cm_adot_term=session.get("aero/coefficient/Cm_alphadot") / (qs * c),
        adot_hat=session.get("aero/alphadot-rad_sec") * session.get("aero/ci2vel"),
    )


def perturbed(session, ic: dict):
    saved = {name: session.get(name) for name in ic}
    session.set_properties(ic)
    session.exec.run_ic()
    result = coefficients(session)
    session.set_properties(saved)
    return result


def static(c, key):
    """Coefficient without its alpha-dot term (published derivatives are at alpha-dot = 0)."""
    return c[key] - c.get(f"{key}_adot_term", 0.0)


def measure(session, condition):
    c = CONDITIONS[condition]
    session.set_initial_conditions(**c["ic"])
    session.reset(aircraft.configuration_properties(c["weight"], 0.25, c["flaps"], False))
    session.trim()
    alpha, theta = session.get("aero/alpha-deg"), session.get("attitude/theta-deg")
    session.set_properties({"ic/alpha-deg": alpha, "ic/theta-deg": theta, "ic/beta-deg": 0.0,
                            "ic/p-rad_sec": 0.0, "ic/q-rad_sec": 0.0, "ic/r-rad_sec": 0.0})
    out = {}
    d = 0.5  # deg
    up = perturbed(session, {"ic/alpha-deg": alpha + d, "ic/theta-deg": theta + d})
    dn = perturbed(session, {"ic/alpha-deg": alpha - d, "ic/theta-deg": theta - d})
    for key in ("CL", "CD", "Cm"):
        out[f"{key}_alpha"] = (static(up, key) - static(dn, key)) / (2 * d * D2R)
    up = perturbed(session, {"ic/beta-deg": d})
    dn = perturbed(session, {"ic/beta-deg": -d})
    for key in ("CY", "Cl", "Cn"):
        out[f"{key}_beta"] = (up[key] - dn[key]) / (2 * d * D2R)
    rate = 0.01  # rad/s
    ci2vel, bi2vel = session.get("aero/ci2vel"), session.get("aero/bi2vel")
    up = perturbed(session, {"ic/q-rad_sec": rate})
    dn = perturbed(session, {"ic/q-rad_sec": -rate})
    for key in ("CL", "Cm"):
        out[f"{key}_q"] = (static(up, key) - static(dn, key)) / (2 * rate * ci2vel)
        out[f"{key}_alphadot"] = ((up[f"{key}_adot_term"] - dn[f"{key}_adot_term"])
                                  / (up["adot_hat"] - dn["adot_hat"]))
    a = alpha * D2R
    for name, (p_body, r_body) in {"p": (math.cos(a), math.sin(a)),
                                   "r": (-math.sin(a), math.cos(a))}.items():
        up = perturbed(session, {"ic/p-rad_sec": rate * p_body, "ic/r-rad_sec": rate * r_body})
        dn = perturbed(session, {"ic/p-rad_sec": -rate * p_body, "ic/r-rad_sec": -rate * r_body})
        for key in ("CY", "Cl", "Cn"):
            out[f"{key}_{name}"] = (up[key] - dn[key]) / (2 * rate * bi2vel)
    groups = {"de": ("elevator-left", "elevator-right"), "da": ("aileron-left", "aileron-right"),
              "dr": ("rudder",)}
    for name, surfaces in groups.items():
        trimmed = {s: session.get(f"fcs/{s}-pos-deg") for s in surfaces}
        results = []
        for sign in (1.0, -1.0):
            faults = {}
            for s in surfaces:
                faults.update({f"fault/{s}/mode": 1, f"fault/{s}/onset-s": 0.0,
                               f"fault/{s}/stuck-deg": trimmed[s] + sign})
            session.set_properties(faults)
            results.append(perturbed(session, {}))
            session.set_properties({f"fault/{s}/mode": 0 for s in surfaces})
        for key in ("CL", "Cm", "CY", "Cl", "Cn"):
            out[f"{key}_{name}"] = (static(results[0], key) - static(results[1], key)) / (2 * D2R)
    session.exec.run_ic()
    return out


@pytest.fixture(scope="module")
def measured(session):
    return {condition: measure(session, condition) for condition in CONDITIONS}


CASES = [(condition, name) for condition in REFERENCE for name in REFERENCE[condition]]


@pytest.mark.parametrize("condition, name", CASES)
def test_derivative_matches_reference(measured, condition, name):
    model, reference = measured[condition][name], REFERENCE[condition][name]
    tolerance = RELATIVE.get(name, LATERAL_RELATIVE[condition])
    error = model - reference
    allowed = tolerance * abs(reference)
    percent = 100.0 * error / reference
    assert abs(error) <= allowed, (f"condition {condition} {name}: model {model:.5g}, "
                                   f"reference {reference:.5g}, error {percent:+.2f} % "
                                   f"(allowed {100 * allowed / abs(reference):.1f} %)")


def test_one_sided_elevator_is_half_the_authority_and_rolls(measured, session):
    # each side carries half of Cm_de (Hanke: about 25 % per segment, two segments per side)
    c = CONDITIONS[5]
    session.set_initial_conditions(**c["ic"])
    session.reset(aircraft.configuration_properties(c["weight"], 0.25, c["flaps"], False))
    session.trim()
    base = session.get("fcs/elevator-left-pos-deg")
    results = []
    for sign in (1.0, -1.0):
        session.set_properties({"fault/elevator-left/mode": 1, "fault/elevator-left/onset-s": 0.0,
                                "fault/elevator-left/stuck-deg": base + sign})
        session.exec.run_ic()
        results.append(coefficients(session))
    session.set("fault/elevator-left/mode", 0)
    left_only = (static(results[0], "Cm") - static(results[1], "Cm")) / (2 * D2R)
    assert left_only == pytest.approx(0.5 * measured[5]["Cm_de"], rel=1e-6)
    # its half of the tail lift acts 14.5 ft outboard (strip estimate, y/b = 0.0741): a rolling
    # moment 0.5 CL_de y/b per rad, right roll for trailing edge down; the symmetric pair has none
    roll = (results[0]["Cl"] - results[1]["Cl"]) / (2 * D2R)
    assert roll == pytest.approx(0.5 * REFERENCE[5]["CL_de"] * 0.0741, rel=1e-3)
    assert abs(measured[5]["Cl_de"]) < 1e-9
