"""Ground contact points of an aircraft file and the height of the lowest one above the ground.

JSBSim holds an aircraft on the contact points of its ``<ground_reactions>`` (gear bogies and
structural points) with spring-damper forces, so the CG never reaches the ground in a crash; a
flight touches the ground when any contact point does. A contact point's height above flat
ground at sea level is the CG altitude minus the point's downward offset from the CG at the
current attitude (heading does not matter):

    h_point = h_cg - (-sin(theta) x_b + sin(phi) cos(theta) y_b + cos(phi) cos(theta) z_b),

with ``(x_b, y_b, z_b)`` the point's body-axis arm from the CG (x forward, y right, z down).
A retractable contact (a gear bogie) is in the ground reactions only with the gear down, as in
JSBSim's FGLGear.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from icerisk import xmlfunc

#: Length units of a ``<location unit=...>``, in inches.
IN_PER_UNIT = {"IN": 1.0, "FT": 12.0, "M": 1.0 / 0.0254}


@dataclass(frozen=True)
class ContactPoint:
    """One contact of ``<ground_reactions>``: name, type (BOGEY, STRUCTURE), location (in,
    structural axes: x aft, y right, z up) and whether it retracts with the gear."""

    name: str
    kind: str
    location_in: tuple[float, float, float]
    retractable: bool


def load_contacts(path: str | Path) -> tuple[ContactPoint, ...]:
    """Read the contact points of an aircraft file, in file order (JSBSim's unit order).

    Raises
    ------
    ValueError
        If there is no ``<ground_reactions>`` with a contact, or a contact lacks its location,
        a coordinate or a known unit (naming the file and the contact).
    """
    path = Path(path)
    root = xmlfunc.parse_xml_file(path)
    reactions = root.find("ground_reactions")
    found = [] if reactions is None else reactions.findall("contact")
    if not found:
        raise ValueError(f"{path}: <ground_reactions> has no <contact>: the ground cannot be "
                         "detected")
    contacts = []
    for i, contact in enumerate(found):
        where = f"{path}: <ground_reactions> contact {i} ({contact.get('name', 'unnamed')})"
        location = contact.find("location")
        if location is None:
            raise ValueError(f"{where}: no <location>")
        unit = location.get("unit", "IN").upper()
        if unit not in IN_PER_UNIT:
            raise ValueError(f"{where}: location unit {unit!r}; allowed: {sorted(IN_PER_UNIT)}")
        try:
            xyz = tuple(float(location.find(axis).text) * IN_PER_UNIT[unit] for axis in "xyz")
        except (AttributeError, TypeError, ValueError) as error:
            raise ValueError(f"{where}: <location> needs numeric <x>, <y>, <z>") from error
        retract = contact.find("retractable")
        retractable = retract is not None and float(retract.text) != 0.0
        contacts.append(ContactPoint(name=contact.get("name", f"contact {i}"),
                                     kind=contact.get("type", "BOGEY").upper(),
                                     location_in=xyz, retractable=retractable))
    return tuple(contacts)


def in_contact_set(contacts, gear_down: bool) -> tuple[ContactPoint, ...]:
    """Return the contacts that can touch the ground: all with the gear down, else the fixed
    ones (structure and non-retractable gear)."""
    return tuple(c for c in contacts if gear_down or not c.retractable)


def body_arms_ft(contacts, cg_in) -> np.ndarray:
    """Return the body-axis arms (ft) from the CG (structural, in) to the contacts, ``(3, N)``."""
    locations = np.array([c.location_in for c in contacts], dtype=float).T
    d = (locations - np.asarray(cg_in, dtype=float)[:, None]) / 12.0
    return np.array([-d[0], d[1], -d[2]])


def contact_heights_ft(altitude_ft, phi_rad, theta_rad, arms_ft) -> np.ndarray:
    """Return the height (ft) above flat ground at sea level of each contact point.

    Parameters
    ----------
    altitude_ft, phi_rad, theta_rad : float or array_like, shape (B,)
        CG altitude above sea level (ft), bank and pitch angles (rad).
    arms_ft : numpy.ndarray, shape (3, N)
        Body-axis arms from :func:`body_arms_ft`.

    Returns
    -------
    numpy.ndarray, shape (N,) or (N, B)
    """
    phi, theta = np.asarray(phi_rad, dtype=float), np.asarray(theta_rad, dtype=float)
    down = (np.multiply.outer(arms_ft[0], -np.sin(theta))
            + np.multiply.outer(arms_ft[1], np.sin(phi) * np.cos(theta))
            + np.multiply.outer(arms_ft[2], np.cos(phi) * np.cos(theta)))
    return np.asarray(altitude_ft, dtype=float) - down


def impact_reason(time_s: float, airspeed_mps: float, contact: str) -> str:
    """Return the reason of a ``ground_impact`` run (the same text on both backends)."""
    return (f"ground impact at t = {time_s:.2f} s, true airspeed {airspeed_mps:.1f} m/s, "
            f"first contact {contact}")
