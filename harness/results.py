"""Campaign results to statistics: read run extremes from a campaign folder or a CSV file, analyse.

This is the statistics path of ``icerisk analyze``, ``icerisk export``, the study and the factor
table. It imports neither JSBSim nor the native model (a test runs it with ``jsbsim``
unimportable), so the statistics run where the simulator is absent.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

from icerisk.campaign import store
from icerisk.stats import analysis
from icerisk.stats.describe import SampleError, validate_extremes

REQUIRED = store.EXTREME_COLUMNS
OPTIONAL = store.LIMIT_COLUMNS


def _float(text, path: Path, column: str, row: int) -> float:
    try:
        return float(text)
    except (TypeError, ValueError):
        raise SampleError(f"{path}: column '{column}', row {row}: {text!r} is not a number") \
            from None


def read_csv(path: Path) -> dict[str, list[float]]:
    """Read the extreme columns of a CSV file; missing optional columns are left out."""
    with path.open(newline="") as fh:
        reader = csv.DictReader(fh)
        header = reader.fieldnames or []
        for name in REQUIRED:
            if name not in header:
                raise SampleError(f"{path}: column '{name}' is missing (columns: "
                                  f"{', '.join(header) or 'none'})")
        present = [c for c in REQUIRED + OPTIONAL if c in header]
        data: dict[str, list[float]] = {c: [] for c in present}
        for i, row in enumerate(reader, start=2):
            for c in present:
                data[c].append(_float(row[c], path, c, i))
    validate_extremes(data, str(path), rows=range(2, 2 + len(data[REQUIRED[0]])))
    return data


def load(source: Path) -> dict[str, list[float]]:
    """Columns of a campaign folder or CSV file."""
    if source.is_dir():
        data = store.read_ok_extremes(source)
        validate_extremes(data, str(source), row_name="ok run")
        return data
    if source.is_file():
        return read_csv(source)
    raise SampleError(f"{source}: no such file or folder")


def analyze_campaign(folder: Path, out_dir: Path, seed: int, n_boot_gof: int,
                     n_boot_risk: int, compare: dict | None = None) -> dict:
    """Run the statistics on a campaign's ``ok`` runs and write their outputs; return the JSON.

    Parameters
    ----------
    folder : pathlib.Path
        Campaign folder (its ``results.sqlite``).
    out_dir : pathlib.Path
        Folder for the tables, figures and ``analysis.json``.
    seed : int
        Root seed of the bootstrap streams.
    n_boot_gof, n_boot_risk : int
        Bootstrap sizes of the goodness-of-fit p-values and of the risk intervals.
    compare : dict, optional
        Second sample (columns) for the two-sample tests.

    Returns
    -------
    dict
        The content of ``out_dir / "analysis.json"``.

    Raises
    ------
    icerisk.stats.describe.SampleError
        If the sample is too small or degenerate for the statistics (the message says why).
    """
    data = store.read_ok_extremes(folder)
    result = analysis.analyze(
        data["v_min_mps"], data["alpha_max_deg"], data.get("v_c_mps"), data.get("alpha_c_deg"),
        n_boot_gof=n_boot_gof, n_boot_risk=n_boot_risk, seed=seed, compare=compare,
        source=str(folder))
    analysis.write_outputs(result, out_dir)
    return json.loads((Path(out_dir) / "analysis.json").read_text())
