"""Run parameters: the properties a backend writes for one resolved scenario.

Both backends use these (JSBSim through ``icerisk.fdm.fly``, the native model through
``icerisk.native.simulation``), so they cannot drift apart; the names are those of
docs/interfaces.md.
"""

from __future__ import annotations

from icerisk import aircraft
from icerisk.scenario import SENSOR_CHANNELS, ResolvedScenario


def run_properties(scenario: ResolvedScenario) -> dict[str, float]:
    """Return every property written after the reset, for this run (docs/interfaces.md names)."""
    init = scenario.initial
    props = {
        **aircraft.configuration_properties(init.weight_lbf, init.cg_mac, init.flaps_deg,
                                            init.gear_down),
        "icing/t0-s": scenario.icing.t0_s,
        "icing/tmax-s": scenario.icing.tmax_s,
        "icing/eta-final": scenario.icing.eta_final,
        "icing/shape": float(scenario.icing.shape_index()),
        "icing/k-alpha-stall-deg": scenario.icing.k_alpha_stall_deg,
        "fcs/fbw/engaged": 0.0,
        "fcs/ap/engaged": 0.0,
        "pilot/column-norm": 0.0,
        "pilot/wheel-norm": 0.0,
        "pilot/pedal-norm": 0.0,
        "propulsion/fuel_freeze": 1.0,
        "fcs/fbw/param/ice-protection-norm": scenario.law.ice_protection_norm,
        "fault/yaw-damper/mode": 1.0 if scenario.law.yaw_damper == "failed" else 0.0,
        "fault/yaw-damper/onset-s": scenario.law.yaw_damper_fail_s,
    }
    for fault in scenario.faults:
        prefix = f"fault/{fault.jsbsim_channel}"
        props[f"{prefix}/mode"] = float(fault.mode_code())
        props[f"{prefix}/onset-s"] = fault.onset_s
        if fault.channel in SENSOR_CHANNELS:
            props[f"{prefix}/stuck-deg"] = fault.value_deg if fault.mode == "stuck" else 0.0
            props[f"{prefix}/bias-deg"] = fault.value_deg if fault.mode == "bias" else 0.0
            props[f"{prefix}/scale"] = fault.factor if fault.mode == "scale" else 1.0
        else:
            props[f"{prefix}/stuck-deg"] = fault.value_deg if fault.mode == "stuck" else 0.0
            props[f"{prefix}/effectiveness"] = fault.factor if fault.mode == "loss" else 1.0
    return props


def engage_properties(scenario: ResolvedScenario) -> dict[str, float]:
    """Return the properties written after the trim (normal law, autopilot)."""
    ap = scenario.autopilot
    props = {"fcs/fbw/engaged": 1.0, "fcs/ap/engaged": 1.0 if ap.engaged else 0.0}
    if ap.engaged:
        props.update({"fcs/ap/airspeed-cmd-mps": ap.airspeed_cmd_mps,
                      "fcs/ap/theta-cmd-deg": ap.theta_cmd_deg,
                      "fcs/ap/phi-cmd-deg": ap.phi_cmd_deg})
    return props
