"""Seeded draws: per-run independence of count and order, distributions, LHS/Sobol' designs."""

import numpy as np
import pytest
from scipy import stats as sps

from icerisk.campaign import sampling
from icerisk.scenario import build

TABLE = {"distributions": {
    "icing.eta_final": {"dist": "uniform", "low": 0.1, "high": 0.3},
    "pilot.tau_s": {"dist": "truncnormal", "mean": 0.2, "std": 0.05, "low": 0.15, "high": 0.3},
    "pilot.tn_s": {"dist": "normal", "mean": 0.15, "std": 0.01},
    "initial.altitude_m": {"dist": "choice", "values": [2000.0, 3000.0, 4000.0]},
}}


def scenario(method="mc"):
    return build({**TABLE, "sampling": {"method": method}}, "test.toml")


def test_monte_carlo_draw_depends_only_on_root_and_index():
    s = scenario()
    full = sampling.draws(s, 123, 50)
    assert sampling.draws(s, 123, 8, [7])[0] == full[7]  # fewer runs: same draw
    backwards = sampling.draws(s, 123, 50, list(range(49, -1, -1)))
    assert backwards[::-1] == full  # any order: same draws
    assert sampling.draws(s, 124, 50)[7].values != full[7].values


def test_run_seed_is_the_spawned_child_of_the_root():
    children = np.random.SeedSequence(42).spawn(5)
    for i, child in enumerate(children):
        assert sampling.run_seed(42, i) == int(child.generate_state(1, np.uint32)[0])


def test_distributions_have_their_moments():
    n = 4000
    values = {k: np.array([d.values[k] for d in sampling.draws(scenario(), 7, n)])
              for k in TABLE["distributions"]}
    # Sample means within 4 standard errors of the exact means (a fixed seed: deterministic;
    # 4 SE keeps a correct sampler from failing for an unlucky seed, P ~ 6e-5).
    checks = {
        "icing.eta_final": sps.uniform(0.1, 0.2),
        "pilot.tau_s": sps.truncnorm(-1.0, 2.0, loc=0.2, scale=0.05),
        "pilot.tn_s": sps.norm(0.15, 0.01),
    }
    for key, dist in checks.items():
        error = abs(values[key].mean() - dist.mean())
        assert error < 4 * dist.std() / np.sqrt(n), f"{key}: mean error {error:.2e}"
    assert values["pilot.tau_s"].min() >= 0.15 and values["pilot.tau_s"].max() <= 0.3
    counts = np.array([np.sum(values["initial.altitude_m"] == v) for v in (2000, 3000, 4000)])
    # Binomial(4000, 1/3): standard deviation 29.8 runs; 4 SD = 119.
    assert np.all(np.abs(counts - n / 3) < 119), counts


@pytest.mark.parametrize("method, n", [("lhs", 40), ("sobol", 64)])
def test_space_filling_designs_are_stratified(method, n):
    u = sampling.uniforms(method, 5, n, 3)
    # Latin hypercube by construction, scrambled Sobol' for n = 2^m as a (0, m, 1)-net in each
    # coordinate: exactly one point in each of the n equal bins of every coordinate.
    for j in range(3):
        assert sorted(np.floor(u[:, j] * n).astype(int)) == list(range(n))
    assert np.array_equal(sampling.uniforms(method, 5, n, 3, [3, 1])[0], u[3])


def test_space_filling_draws_map_through_the_distributions():
    runs = sampling.draws(scenario("lhs"), 5, 20)
    eta = np.array([r.values["icing.eta_final"] for r in runs])
    assert sorted(np.floor((eta - 0.1) / 0.2 * 20).astype(int)) == list(range(20))


def test_bad_seed_or_run_count_is_refused():
    with pytest.raises(ValueError, match="root seed"):
        sampling.draws(scenario(), -1, 5)
    with pytest.raises(ValueError, match="number of runs"):
        sampling.draws(scenario(), 1, 0)
    with pytest.raises(ValueError, match="indices"):
        sampling.draws(scenario(), 1, 5, [5])


def test_resolved_runs_carry_draws_seed_and_index():
    runs = sampling.resolved_runs(scenario(), 3, 4)
    assert [r.run_index for r in runs] == [0, 1, 2, 3]
    assert runs[2].icing.eta_final == runs[2].draws["icing.eta_final"]
    assert runs[2].seed == sampling.run_seed(3, 2)
