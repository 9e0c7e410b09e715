"""Write, cache and import the generated kernel module of one aircraft and system version.

The module's text is generated from the XML (:mod:`icerisk.native.compiled.codegen`); its file
name carries the SHA-256 of that text and of :mod:`icerisk.native.compiled.scalar` (whose
functions numba compiles into the kernels), so a change of any XML file, of the generator or of
the scalar functions gives a new module. numba's ``cache=True`` keeps the machine code in the
``__pycache__`` folder next to it: a second process loads it instead of compiling. The folder is
``$ICERISK_KERNEL_CACHE`` or ``~/.cache/icerisk/kernels``; ``manifest.json`` there lists the XML
files and their SHA-256 for each module.
"""

from __future__ import annotations

import contextlib
import fcntl
import hashlib
import importlib.util
import json
import os
import sys
from pathlib import Path
from types import ModuleType

from icerisk.native.compiled import scalar

ENVIRONMENT_VARIABLE = "ICERISK_KERNEL_CACHE"


def cache_folder() -> Path:
    """The kernel cache folder (created if missing)."""
    folder = Path(os.environ.get(ENVIRONMENT_VARIABLE, Path.home() / ".cache/icerisk/kernels"))
    folder.mkdir(parents=True, exist_ok=True)
    return folder


def kernel_key(source: str) -> str:
    """SHA-256 (hex, 20 characters) of the generated source and the scalar functions."""
    digest = hashlib.sha256(source.encode())
    digest.update(Path(scalar.__file__).read_bytes())
    return digest.hexdigest()[:20]


def _record_manifest(folder: Path, key: str, xml_files) -> None:
    manifest = folder / "manifest.json"
    try:
        entries = json.loads(manifest.read_text())
    except (OSError, ValueError):
        entries = {}
    entries[key] = {str(f): hashlib.sha256(Path(f).read_bytes()).hexdigest() for f in xml_files}
    temporary = manifest.with_suffix(f".{os.getpid()}.tmp")
    temporary.write_text(json.dumps(entries, indent=1, sort_keys=True))
    os.replace(temporary, manifest)


@contextlib.contextmanager
def compile_lock(source: str):
    """Exclusive lock of one kernel version: one process compiles, the others wait and then
    load the cached machine code."""
    path = cache_folder() / f"icerisk_kernels_{kernel_key(source)}.lock"
    with open(path, "a") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


def load_module(source: str, xml_files=()) -> ModuleType:
    """Import the kernel module of ``source`` from the cache folder, writing it if new.

    Parameters
    ----------
    source : str
        Generated module text.
    xml_files : iterable of path
        The XML files it was generated from (listed in the manifest).
    """
    folder = cache_folder()
    key = kernel_key(source)
    path = folder / f"icerisk_kernels_{key}.py"
    if not path.exists():
        temporary = path.with_suffix(f".{os.getpid()}.tmp")
        temporary.write_text(source)
        os.replace(temporary, path)  # atomic: another process never reads half a file
        _record_manifest(folder, key, xml_files)
    name = f"icerisk_kernels_{key}"
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module
