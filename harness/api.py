"""The notebook API: load a scenario, fly it, run a campaign, read and analyse its results.

Every function here is re-exported by :mod:`icerisk` itself (``icerisk.load_scenario`` ...). The
statistics functions (:func:`read_results`, :func:`analyze`) import neither JSBSim nor the native
model; the flying functions import the backend they fly on when they are called.
"""

from __future__ import annotations

import io
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from icerisk import scenario as scenario_mod

if TYPE_CHECKING:
    import pandas

    from icerisk.campaign.runner import CampaignSummary
    from icerisk.flight.backend import FlightResult


def load_scenario(name_or_path: str | Path, overrides: Sequence[str] = ()
                  ) -> scenario_mod.Scenario:
    """Load and validate a scenario.

    Parameters
    ----------
    name_or_path : str or pathlib.Path
        A shipped scenario name (``"paper-case"``, ``"paper-case-altitude"``) or a TOML file.
    overrides : sequence of str, optional
        ``"KEY=VALUE"`` overrides, as ``--set`` on the command line
        (e.g. ``"icing.eta_final=0.3"``; a random field becomes fixed).

    Returns
    -------
    icerisk.scenario.Scenario
        The validated scenario; ``.resolve()`` gives its nominal flight.

    Raises
    ------
    icerisk.scenario.ScenarioError
        If the file, a key or a value is bad (the message names the file, key and range).
    """
    return scenario_mod.load(name_or_path, list(overrides))


def _as_scenario(scenario: scenario_mod.Scenario | str | Path) -> scenario_mod.Scenario:
    return scenario if isinstance(scenario, scenario_mod.Scenario) else load_scenario(scenario)


def fly(scenario: scenario_mod.Scenario | str | Path, *, backend: str = "jsbsim",
        run_index: int | None = None, root_seed: int = 0) -> FlightResult:
    """Fly one flight of a scenario and return its record and time series.

    Parameters
    ----------
    scenario : Scenario, str or pathlib.Path
        A loaded scenario, or a shipped name / TOML path.
    backend : {"jsbsim", "native"}, optional
        Flight model (default JSBSim, the reference).
    run_index : int, optional
        Fly the draw of this campaign run (seeded from ``root_seed``) instead of the nominal
        values of the scenario.
    root_seed : int, optional
        Root seed of the draws (used with ``run_index``).

    Returns
    -------
    icerisk.flight.backend.FlightResult
        ``.record`` (status, reason, extremes: ``v_min_mps``, ``alpha_max_deg`` ...) and
        ``.timeseries`` (``{column with unit: array}``, one value per 20 ms frame).
    """
    from icerisk.campaign import sampling
    from icerisk.flight.backend import make_backend

    loaded = _as_scenario(scenario)
    if run_index is None:
        resolved = loaded.resolve()
    else:
        resolved = sampling.resolved_runs(loaded, root_seed, run_index + 1)[run_index]
    return make_backend(backend).fly([resolved], timeseries=True)[0]


def run_campaign(scenario: scenario_mod.Scenario | str | Path, runs: int, out: str | Path, *,
                 seed: int = 0, workers: int | None = None, scheduler: str | None = None,
                 backend: str = "jsbsim", quiet: bool = False) -> CampaignSummary:
    """Fly a Monte-Carlo campaign into a folder (resuming it when it is already there).

    Parameters
    ----------
    scenario : Scenario, str or pathlib.Path
        A loaded scenario, or a shipped name / TOML path.
    runs : int
        Number of runs (>= 1).
    out : str or pathlib.Path
        Campaign folder: ``results.sqlite``, ``manifest.json``.
    seed : int, optional
        Root seed (>= 0); run i's draws depend only on it and i.
    workers : int, optional
        Process-pool size (default: the CPU count).
    scheduler : str, optional
        Dask scheduler address (``tcp://host:port``) instead of a local pool.
    backend : {"jsbsim", "native"}, optional
        Flight model.
    quiet : bool, optional
        Do not print progress lines on standard error.

    Returns
    -------
    icerisk.campaign.runner.CampaignSummary
        Runs flown now and already done, counts per status.
    """
    from icerisk.campaign.runner import make_executor
    from icerisk.campaign.runner import run_campaign as _run

    loaded = _as_scenario(scenario)
    executor = make_executor(backend, workers, scheduler)
    stream = io.StringIO() if quiet else sys.stderr
    return _run(loaded, runs, seed, Path(out), executor, backend, stream=stream)


def read_results(folder: str | Path) -> pandas.DataFrame:
    """Read a campaign's results database as a pandas DataFrame, one row per run.

    Parameters
    ----------
    folder : str or pathlib.Path
        Campaign folder (holding ``results.sqlite``).

    Returns
    -------
    pandas.DataFrame
        Columns ``run_index``, ``seed``, ``draw.<field>``, ``status``, ``reason``,
        ``wall_time_s``, the extremes with units in their names (``v_min_mps``,
        ``alpha_max_deg`` ...) and the flags; indexed by ``run_index``.
    """
    import pandas as pd

    from icerisk.campaign.store import DATABASE, open_existing

    db, names = open_existing(Path(folder) / DATABASE)
    try:
        frame = pd.read_sql_query("SELECT * FROM runs ORDER BY run_index", db)
    finally:
        db.close()
    return frame.set_index("run_index", drop=False)


def analyze(source: str | Path, *, v_c_mps: float | None = None,
            alpha_c_deg: float | None = None, out: str | Path | None = None, seed: int = 0,
            n_boot_gof: int | None = None, n_boot_risk: int | None = None) -> dict:
    """Fit the marginals and copulas to run extremes and compute the flight risk.

    Parameters
    ----------
    source : str or pathlib.Path
        Campaign folder or CSV file of run extremes (``v_min_mps``, ``alpha_max_deg`` and
        optionally ``v_c_mps``, ``alpha_c_deg``).
    v_c_mps, alpha_c_deg : float, optional
        Critical speed (m/s) and stall angle of attack (deg) for every run, instead of columns.
    out : str or pathlib.Path, optional
        Folder for the tables, figures and ``analysis.json`` (nothing is written without it).
    seed : int, optional
        Root seed of the bootstrap streams.
    n_boot_gof, n_boot_risk : int, optional
        Bootstrap sizes (defaults of :mod:`icerisk.stats.analysis` and :mod:`icerisk.stats.gof`).

    Returns
    -------
    dict
        Every number of the analysis (``describe``, ``marginals``, ``copulas``, ``risk``: each
        risk with ``p``, ``ci_low``, ``ci_high`` and its MIL-STD-882 ``level``).
    """
    from icerisk.results import analyze_sample, load_with_exclusions
    from icerisk.stats import analysis, gof

    data, excluded = load_with_exclusions(Path(source))
    v_c = v_c_mps if v_c_mps is not None else data.get("v_c_mps")
    alpha_c = alpha_c_deg if alpha_c_deg is not None else data.get("alpha_c_deg")
    result = analyze_sample(
        data, excluded, v_c, alpha_c,
        n_boot_gof=gof.DEFAULT_N_BOOT if n_boot_gof is None else n_boot_gof,
        n_boot_risk=analysis.DEFAULT_N_BOOT_RISK if n_boot_risk is None else n_boot_risk,
        seed=seed, source=str(source))
    if out is not None:
        analysis.write_outputs(result, Path(out))
    return result.summary
