"""transport747 loading: the properties of the harness and docs/interfaces.md exist; mass setup."""

import re
from pathlib import Path

import pytest

from icerisk import aircraft
from icerisk.fdm import session as fdm

INTERFACES = Path(__file__).resolve().parent.parent / "docs" / "interfaces.md"
SURFACES = ("elevator-left", "elevator-right", "aileron-left", "aileron-right", "rudder")
SENSOR_UNITS = {"theta": "deg", "q": "deg_sec", "nz": "g", "airspeed": "mps"}


def interface_properties() -> list[str]:
    """Expand every property name of the cross-file table of docs/interfaces.md."""
    text = INTERFACES.read_text()
    section = text.split("## Cross-file properties", 1)[1].split("\n## ", 1)[0]
    names: list[str] = []
    for line in section.splitlines():
        if not line.startswith("| `"):
            continue
        first_cell = line.split("|")[1]
        for token in re.findall(r"`([^`]+)`", first_cell):
            names += expand(token)
    return names


def expand(token: str) -> list[str]:
    """Expand `<surface>`, `<sensor>`/`<unit>`, `[0..3]` and skip `<term>` (tested in icing)."""
    if "<term>" in token:
        return []
    if "<surface>" in token:
        return [n for s in SURFACES for n in expand(token.replace("<surface>", s))]
    if "<sensor>" in token:
        return [n for s, u in SENSOR_UNITS.items()
                for n in expand(token.replace("<sensor>", s).replace("<unit>", u))]
    match = re.search(r"\[(\d)\.\.(\d)\]", token)
    if match:
        low, high = int(match.group(1)), int(match.group(2))
        return [token.replace(match.group(0), f"[{i}]") for i in range(low, high + 1)]
    return [token]


@pytest.fixture(scope="module")
def session():
    return fdm.session()


def test_interface_table_is_parsed():
    names = interface_properties()
    # the table names at least the 5 x 4 surface fault properties and the pilot inceptors
    assert "fault/rudder/effectiveness" in names and "pilot/column-norm" in names
    assert len(names) > 60, len(names)


def test_every_named_property_exists(session):
    """One test for all names: the properties of docs/interfaces.md and of icerisk.aircraft
    exist after load; the failure lists every missing one with where it is named."""
    named = {**{n: "docs/interfaces.md" for n in interface_properties()},
             **{n: "icerisk.aircraft" for n in aircraft.HARNESS_PROPERTIES}}
    missing = sorted(f"{name} ({source})" for name, source in named.items()
                     if not session.has_property(name))
    assert missing == [], f"{len(missing)} named properties do not exist after load: {missing}"
    assert len(named) > 60  # both lists were read


def test_misspelt_property_fails(session):
    assert not session.has_property("pilot/colum-norm")
    with pytest.raises(KeyError, match="colum-norm"):
        session.handle("pilot/colum-norm")


def test_four_engines(session):
    assert session.engine_count == 4


@pytest.mark.parametrize("weight_lbf, cg_mac", [(450_000, 0.15), (450_000, 0.35), (564_032, 0.25),
                                                (636_636, 0.20), (775_000, 0.15),
                                                (775_000, 0.35)])
def test_weight_and_cg_are_set_exactly(session, weight_lbf, cg_mac):
    session.set_initial_conditions(altitude_m=3000.0, speed_mps=120.0)
    session.reset(aircraft.configuration_properties(weight_lbf, cg_mac, 10.0, False))
    data = aircraft.mass_data()
    expected_cg_in = data.lemac_x_in + cg_mac * data.mac_in
    # exact arithmetic up to float rounding: 1e-9 relative on the weight, 1e-6 in on the CG
    assert session.get("inertia/weight-lbs") == pytest.approx(weight_lbf, rel=1e-9)
    assert session.get("inertia/cg-x-in") == pytest.approx(expected_cg_in, abs=1e-6)


def test_lemac_is_the_published_station():
    # LEMAC at body station 1258 in, MAC 27.31 ft (transport-747.md, [V])
    data = aircraft.mass_data()
    assert data.lemac_x_in == pytest.approx(1258.0, abs=1e-9)
    assert data.mac_in == pytest.approx(27.31 * 12.0, rel=1e-12)


def test_default_loading_gives_published_inertias(session):
    # CR-2144 cruise inertias at 636,636 lbf (transport-747.md [V]); the empty inertias are set
    # so that the default distribution reproduces them: 0.1 % covers the rounding of the inputs
    session.set_initial_conditions(altitude_ft=20000.0, mach=0.5)
    session.reset(aircraft.configuration_properties(636_636, 0.25, 0.0, False))
    # JSBSim's inertia/ixz-slugs_ft2 is the inertia-matrix entry J13 = -Ixz (Ixz = int x z dm)
    published = {"ixx": 18.2e6, "iyy": 33.1e6, "izz": 49.7e6, "ixz": -0.97e6}
    for axis, value in published.items():
        model = session.get(f"inertia/{axis}-slugs_ft2")
        assert model == pytest.approx(value, rel=1e-3), f"{axis}: {model:.4g} vs {value:.4g}"


def test_approach_weight_pitch_inertia(session):
    # CR-2144 condition 2 (564,032 lbf): Iyy 32.3e6 [V]. The model's payload split gives
    # 31.85e6; 2 % is the spread between CR-2144 (32.3e6) and Roskam (30.5e6) at this weight
    session.set_initial_conditions(altitude_ft=100.0, mach=0.25)
    session.reset(aircraft.configuration_properties(564_032, 0.25, 20.0, False))
    iyy = session.get("inertia/iyy-slugs_ft2")
    assert abs(iyy / 32.3e6 - 1.0) < 0.02, f"Iyy {iyy:.4g}: {100 * (iyy / 32.3e6 - 1):+.2f} %"


@pytest.mark.parametrize("kwargs, field", [
    ({"weight_lbf": 449_999.0}, "weight_lbf"), ({"weight_lbf": 775_001.0}, "weight_lbf"),
    ({"cg_mac": 0.149}, "cg_mac"), ({"cg_mac": 0.36}, "cg_mac"),
    ({"flaps_deg": 15.0}, "flaps_deg"), ({"weight_lbf": float("nan")}, "weight_lbf"),
])
def test_bad_configuration_is_rejected(kwargs, field):
    with pytest.raises(ValueError, match=field):
        aircraft.configuration_properties(**kwargs)


def test_surface_travel_matches_actuators():
    # the limits of icerisk.aircraft are the clip limits of systems/actuators.xml
    from xml.etree import ElementTree as ET
    root = ET.parse(Path(__file__).resolve().parent.parent / "systems" / "actuators.xml").getroot()
    clips = {}
    for actuator in root.iter("actuator"):
        name = actuator.get("name").removeprefix("fcs/").removesuffix("-act-deg")
        clip = actuator.find("clipto")
        clips[name] = (float(clip.find("min").text), float(clip.find("max").text))
    for surface, travel in aircraft.SURFACE_TRAVEL_DEG.items():
        assert clips[surface] == travel, surface
    with pytest.raises(KeyError, match="unknown surface"):
        aircraft.surface_travel_deg("elevator")


def test_study_reset_file(session):
    # aircraft/transport747/reset-study.xml holds the study point of icerisk.aircraft
    study = aircraft.study_configuration()
    assert session.exec.load_ic("reset-study", True)
    session.exec.run_ic()
    assert session.get("position/h-sl-ft") * 0.3048 == pytest.approx(study.altitude_m, abs=0.01)
    assert session.get("velocities/vt-fps") * 0.3048 == pytest.approx(study.airspeed_mps,
                                                                      abs=0.001)
