"""Which random input drives the risk: Sobol' indices of V_min, alpha_max and the margin g.

Two sources (``icerisk sensitivity``):

* a campaign folder: first-order indices from its stored runs at no extra flight
  (:func:`icerisk.stats.sensitivity.given_data_first_order`; the draws of a Monte-Carlo campaign
  are independent);
* a scenario: a Saltelli design of its random inputs (:func:`icerisk.stats.sensitivity
  .saltelli_design`, ``N (d + 2)`` flights) flown on the campaign executors into
  ``OUT/campaign`` (resumable), then first- and total-order indices with bootstrap intervals.

The outputs are V_min (m/s), alpha_max (deg) and the limit-state margin g of
:func:`icerisk.stats.reliability.limit_state` (ground impact and non-finite: -1). Runs without an
outcome (trim failure, error) are left out of the given-data indices and refuse a design.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import TextIO

import numpy as np

from icerisk import scenario as scenario_mod
from icerisk.campaign import spotcheck
from icerisk.campaign.sampling import run_seed
from icerisk.campaign.store import DATABASE, ResultStore, read_columns
from icerisk.stats import reliability as rel
from icerisk.stats import sensitivity as sens
from icerisk.study.reliability import marginals

OUTPUTS = (("v_min_mps", "V_min (m/s)"), ("alpha_max_deg", "alpha_max (deg)"),
           ("g", "margin g (-)"))


def _table(folder: Path) -> tuple[list[str], dict[str, np.ndarray]]:
    """Draw names and columns (draws, status, extremes) of a campaign database."""
    columns = read_columns(folder)
    return [n[len("draw."):] for n in columns if n.startswith("draw.")], columns


def _outputs(columns: dict[str, np.ndarray]) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Mask of runs with an outcome and the three outputs of those runs."""
    status = columns["status"].astype(str)
    keep = ~np.isin(status, rel.NO_OUTCOME_STATUSES)
    ok = status[keep] == "ok"
    v_min, v_c, a_max, a_c = (columns[n][keep] for n in ("v_min_mps", "v_c_mps",
                                                         "alpha_max_deg", "alpha_c_deg"))
    g = np.full(ok.size, rel.FAILED_FLIGHT_MARGIN)
    g[ok] = rel.limit_state(v_min[ok], v_c[ok], a_max[ok], a_c[ok], "ok")
    return keep, {"v_min_mps": v_min, "alpha_max_deg": a_max, "g": g}


def from_campaign(folder: Path, *, seed: int = 0) -> dict:
    """Given-data first-order indices of a finished campaign's outputs (no flight)."""
    keys, columns = _table(folder)
    if not keys:
        raise ValueError(f"{folder}: the campaign has no random input (no draw columns)")
    keep, outputs = _outputs(columns)
    x = np.column_stack([columns[f"draw.{k}"][keep].astype(float) for k in keys])
    result = {"source": str(folder), "method": "given-data", "inputs": keys,
              "n_runs": int(keep.sum()), "indices": {}}
    for name, _ in OUTPUTS:
        y = outputs[name]
        finite = np.isfinite(y)  # V_min / alpha_max of a ground impact are not defined
        result["indices"][name] = sens.given_data_first_order(
            x[finite], y[finite], names=keys, seed=seed).to_dict()
    return result


def from_design(scenario_name: str, overrides, n_base: int, seed: int, out_dir: Path,
                executor, backend: str, *, spot_check: int = 10,
                stream: TextIO | None = None) -> dict:
    """Fly a Saltelli design of the scenario's random inputs; first- and total-order indices.

    With a native backend, ``spot_check`` of the design's flights are re-flown on JSBSim
    (:func:`icerisk.campaign.spotcheck.spot_check_stored`; 0: none); the comparison is
    ``spot_check`` in the result.
    """
    stream = sys.stderr if stream is None else stream
    loaded = scenario_mod.load(scenario_name, list(overrides))
    keys, margins_ = marginals(loaded)
    design = sens.saltelli_design(margins_, n_base, names=keys, seed=seed)
    folder = Path(out_dir) / "campaign"
    folder.mkdir(parents=True, exist_ok=True)
    with ResultStore(folder / DATABASE, keys) as store:
        done = store.done_indices()
        runs = [loaded.resolve(dict(zip(keys, map(float, x), strict=True)), run_index=i,
                               seed=run_seed(seed, i))
                for i, x in enumerate(design.x) if i not in done]
        print(f"[sensitivity] Saltelli design: {len(design.x)} flights, {len(runs)} to fly",
              file=stream, flush=True)
        for record in executor.run(runs):
            store.add(record)
    _, columns = _table(folder)
    status = columns["status"].astype(str)
    if np.isin(status, rel.NO_OUTCOME_STATUSES).any():
        bad = int(np.isin(status, rel.NO_OUTCOME_STATUSES).sum())
        raise ValueError(f"{folder}: {bad} design flights have no outcome (trim failure or "
                         "error): the Saltelli estimators need every point")
    _, outputs = _outputs(columns)
    check = None
    if backend != "jsbsim" and spot_check:
        print(f"[sensitivity] JSBSim spot-check of {spot_check} flights ...", file=stream,
              flush=True)  # the result is in the summary
        check = spotcheck.spot_check_stored(folder, loaded, keys, seed,
                                            executor.with_backend("jsbsim"), k=spot_check)
    result = {"source": scenario_name, "method": "saltelli", "inputs": keys,
              "n_runs": len(design.x), "n_base": n_base, "spot_check": check, "indices": {}}
    for name, _ in OUTPUTS:
        y = outputs[name]
        if not np.isfinite(y).all():  # ground impacts have no V_min / alpha_max: g only
            result["indices"][name] = None
            continue
        result["indices"][name] = sens.sobol_indices(design, y).to_dict()
    return result


def write(result: dict, out_dir: Path) -> list[Path]:
    """``sensitivity.json`` and the bar chart ``sensitivity.png``; return the paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / "sensitivity.json"
    path.write_text(json.dumps(result, indent=2, default=float) + "\n")
    names = result["inputs"]
    fig, axes = plt.subplots(1, len(OUTPUTS), figsize=(4.2 * len(OUTPUTS), 3.8), dpi=110,
                             sharey=True)
    y_pos = np.arange(len(names))
    for ax, (key, label) in zip(axes, OUTPUTS, strict=True):
        idx = result["indices"].get(key)
        ax.set_title(label, fontsize=10)
        ax.set_xlabel("Sobol' index (-)")
        ax.grid(True, axis="x", alpha=0.3)
        if idx is None:
            ax.text(0.5, 0.5, "not defined\n(ground impacts)", ha="center", va="center",
                    transform=ax.transAxes)
            continue
        first = np.array(idx["first"], dtype=float)
        err = np.vstack([first - np.array(idx["first_low"], dtype=float),
                         np.array(idx["first_high"], dtype=float) - first])
        ax.barh(y_pos - 0.18, first, 0.36, xerr=np.abs(err), color="tab:blue",
                label="first order")
        total = np.array(idx["total"], dtype=float)
        if np.isfinite(total).any():
            terr = np.vstack([total - np.array(idx["total_low"], dtype=float),
                              np.array(idx["total_high"], dtype=float) - total])
            ax.barh(y_pos + 0.18, total, 0.36, xerr=np.abs(terr), color="tab:orange",
                    label="total order")
        ax.axvline(0.0, color="black", lw=0.8)
        ax.legend(loc="best", fontsize=8)
    axes[0].set_yticks(y_pos, names, fontsize=8)
    fig.suptitle(f"Sensitivity of the outputs to the random inputs ({result['method']}, "
                 f"{result['n_runs']} runs): {result['source']}", fontsize=10)
    fig.tight_layout()
    png = out_dir / "sensitivity.png"
    fig.savefig(png)
    plt.close(fig)
    return [path, png]
