"""Seeded Monte-Carlo draws of a scenario's random quantities.

Every draw is the inverse CDF of the quantity's distribution applied to a uniform number in [0, 1);
the uniform numbers come from one root seed (an int) through :class:`numpy.random.SeedSequence`,
never from a global random state.

What a run's draw depends on
----------------------------
- ``mc`` (plain Monte-Carlo): run ``i`` uses the generator of ``SeedSequence(root, spawn_key=(i,))``
  (the ``i``-th child of the root, as ``SeedSequence(root).spawn`` would give it). Its draw depends
  only on ``(root, i)`` and the list of random fields: not on the number of runs, the number of
  workers or the order the runs are flown. A campaign can be extended with more runs.
- ``lhs`` (Latin hypercube) and ``sobol`` (scrambled Sobol' points, ``scipy.stats.qmc``): the design
  of ``n_runs`` points is built from ``SeedSequence(root)``, and run ``i`` takes row ``i``. A draw
  depends on ``(root, i, n_runs)`` and the list of random fields, still not on workers or order;
  changing ``n_runs`` changes every draw, so a campaign's run count is fixed. Sobol' designs are
  balanced only for a power-of-two ``n_runs``.

The random fields are always taken in sorted order (column ``j`` of the uniforms is the ``j``-th
field in sorted order).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.stats import qmc

from icerisk.scenario import ResolvedScenario, Scenario


@dataclass(frozen=True)
class RunDraw:
    """The draw of one run: index, recorded seed, and ``{field: value}``."""

    run_index: int
    seed: int
    values: dict


def run_seed(root_seed: int, run_index: int) -> int:
    """Return the 32-bit seed recorded for run ``run_index`` (from ``(root, run_index)``)."""
    sequence = np.random.SeedSequence(root_seed, spawn_key=(run_index,))
    return int(sequence.generate_state(1, np.uint32)[0])


def _check(root_seed: int, n_runs: int) -> None:
    if isinstance(root_seed, bool) or not isinstance(root_seed, int) or root_seed < 0:
        raise ValueError(f"sampling: root seed must be an integer >= 0, got {root_seed!r}")
    if isinstance(n_runs, bool) or not isinstance(n_runs, int) or n_runs < 1:
        raise ValueError(f"sampling: the number of runs must be an integer >= 1, got {n_runs!r}")


def uniforms(method: str, root_seed: int, n_runs: int, n_dims: int,
             indices: np.ndarray | list[int] | None = None) -> np.ndarray:
    """Return the uniform numbers of the requested runs, shape ``(len(indices), n_dims)``.

    Parameters
    ----------
    method : {"mc", "lhs", "sobol"}
        Sampling design.
    root_seed : int
        Root seed (>= 0).
    n_runs : int
        Number of runs of the campaign (the design size for ``lhs`` and ``sobol``).
    n_dims : int
        Number of random fields.
    indices : sequence of int, optional
        Runs wanted (default all ``0 .. n_runs-1``).
    """
    _check(root_seed, n_runs)
    indices = np.arange(n_runs) if indices is None else np.asarray(indices, dtype=int)
    if indices.size and (indices.min() < 0 or indices.max() >= n_runs):
        raise ValueError(f"sampling: run indices must lie in [0, {n_runs - 1}]")
    if n_dims == 0:
        return np.zeros((indices.size, 0))
    if method == "mc":
        return np.array([
            np.random.default_rng(np.random.SeedSequence(root_seed, spawn_key=(int(i),)))
            .random(n_dims) for i in indices]).reshape(indices.size, n_dims)
    rng = np.random.default_rng(np.random.SeedSequence(root_seed))
    if method == "lhs":
        design = qmc.LatinHypercube(d=n_dims, rng=rng).random(n_runs)
    elif method == "sobol":
        design = qmc.Sobol(d=n_dims, scramble=True, rng=rng).random(n_runs)
    else:
        raise ValueError(f"sampling: method = {method!r}; allowed: mc, lhs, sobol")
    return design[indices]


def draws(scenario: Scenario, root_seed: int, n_runs: int,
          indices: np.ndarray | list[int] | None = None) -> list[RunDraw]:
    """Return the draws of the requested runs of ``scenario``.

    Parameters
    ----------
    scenario : Scenario
        Its ``sampling.method`` and distributions are used.
    root_seed, n_runs, indices
        As in :func:`uniforms`.
    """
    keys = scenario.random_keys()
    indices = np.arange(n_runs) if indices is None else np.asarray(indices, dtype=int)
    u = uniforms(scenario.method, root_seed, n_runs, len(keys), indices)
    columns = {key: scenario.distributions[key].ppf(u[:, j]) for j, key in enumerate(keys)}
    return [RunDraw(run_index=int(i), seed=run_seed(root_seed, int(i)),
                    values={key: columns[key][row].item() for key in keys})
            for row, i in enumerate(indices)]


#: Largest campaign. Every run's draws are built, validated and held in memory before the first
#: flight: 2.4 KB and 0.6 ms per run of the paper case (measured), so 1,000,000 runs take 2.4 GB
#: and 10 minutes before flying; more would end in a MemoryError, not a campaign.
MAX_RUNS = 1_000_000


def resolved_runs(scenario: Scenario, root_seed: int, n_runs: int,
                  indices: np.ndarray | list[int] | None = None) -> list[ResolvedScenario]:
    """Return the :class:`ResolvedScenario` of each requested run (draws applied, validated).

    Raises
    ------
    ValueError
        If ``n_runs`` is outside ``[1, MAX_RUNS]``.
    """
    if not 1 <= n_runs <= MAX_RUNS:
        raise ValueError(f"runs = {n_runs} is outside the allowed range [1, {MAX_RUNS}]")
    return [scenario.resolve(d.values, run_index=d.run_index, seed=d.seed)
            for d in draws(scenario, root_seed, n_runs, indices)]
