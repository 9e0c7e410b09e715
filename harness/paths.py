"""Locations of the JSBSim data (aircraft and system XML) and of the shipped scenarios.

The project root is the JSBSim root: ``aircraft/`` and ``systems/`` sit at its top. In a source
checkout (or an editable install) that root is the repository; in a wheel the same folders are
shipped as the package ``icerisk.jsbsim_data``.
"""

from __future__ import annotations

import hashlib
import importlib.util
from pathlib import Path

AIRCRAFT_NAME = "transport747"


def jsbsim_root() -> Path:
    """Return the JSBSim root directory holding ``aircraft/`` and ``systems/``.

    Returns
    -------
    pathlib.Path
        The source tree when it is present, else the installed ``icerisk.jsbsim_data`` package.
    """
    source_root = Path(__file__).resolve().parent.parent
    if (source_root / "aircraft" / AIRCRAFT_NAME).is_dir():
        return source_root
    # ``icerisk.jsbsim_data`` is a namespace package (data folders only): take its folder on disk.
    spec = importlib.util.find_spec("icerisk.jsbsim_data")
    for location in (spec.submodule_search_locations or []) if spec else []:
        if (Path(location) / "aircraft" / AIRCRAFT_NAME).is_dir():
            return Path(location)
    raise FileNotFoundError(
        f"no JSBSim data: neither {source_root / 'aircraft' / AIRCRAFT_NAME} nor an installed "
        "icerisk.jsbsim_data package holds the aircraft; reinstall icerisk")


def xml_files(root: Path | None = None) -> list[Path]:
    """Return every JSBSim XML file of the project (aircraft, engines, systems), sorted.

    Parameters
    ----------
    root : pathlib.Path, optional
        JSBSim root; defaults to :func:`jsbsim_root`.
    """
    root = root or jsbsim_root()
    return sorted([*(root / "aircraft").rglob("*.xml"), *(root / "systems").glob("*.xml")])


def xml_hashes(root: Path | None = None) -> dict[str, str]:
    """Return ``{relative path: sha256 hex digest}`` of every project XML file.

    Used by run manifests so a result can be traced to the exact model that produced it.
    """
    root = root or jsbsim_root()
    return {
        str(path.relative_to(root)): hashlib.sha256(path.read_bytes()).hexdigest()
        for path in xml_files(root)
    }
