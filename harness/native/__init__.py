"""Independent native model of the aircraft: numpy, batched over Monte-Carlo draws.

It reads the same XML as JSBSim (aircraft, engines, systems) and flies many draws at once:
:mod:`~icerisk.native.airframe` (geometry, mass, engines, aerodynamic functions),
:mod:`~icerisk.native.fcs` (control-system components), :mod:`~icerisk.native.model` (RK4
rigid body, engines, trim), :mod:`~icerisk.native.simulation` (a batch of scenarios with the
pilot), and :class:`NativeBackend`, the ``--backend native`` of the harness.
"""

from __future__ import annotations

from collections.abc import Sequence

from icerisk.flight.backend import FlightResult
from icerisk.scenario import ResolvedScenario

#: Largest number of draws flown as one batch.
MAX_BATCH = 1500
#: Recorded values (float32, all channels and frames) allowed in one batch: 400e6 = 1.6 GB,
#: e.g. 1500 draws of the paper's 420 s flight (11 channels), 1000 with the 19 time-series ones.
MAX_RECORDED_VALUES = 400_000_000
CORE_CHANNELS = 11
TIMESERIES_CHANNELS = 19


def batch_size(duration_s: float, dt_s: float, timeseries: bool = False) -> int:
    """Draws per batch: :data:`MAX_BATCH`, fewer when the recording would exceed the budget."""
    frames = int(round(duration_s / dt_s)) + 1
    channels = TIMESERIES_CHANNELS if timeseries else CORE_CHANNELS
    return max(1, min(MAX_BATCH, MAX_RECORDED_VALUES // (channels * frames)))


class NativeBackend:
    """The native backend: groups scenarios of one configuration and flies each group batched."""

    name = "native"
    #: Most runs per ``fly`` call a campaign sends (``icerisk.campaign.runner``; it sends fewer
    #: when an even share per worker is smaller): the per-operation cost of numpy is amortised
    #: over the batch (aircraft-steps per second at B = 500 / 1000 / 1500 / 3000: about 53k /
    #: 75k / 91k / 122k, ``scripts/bench_native.py``), and a paper-size campaign (3000 runs) is
    #: one batch per worker on a 2-core machine.
    preferred_batch_size = 1500

    def __init__(self, simulator=None):
        if simulator is None:
            from icerisk.native.simulation import NativeSimulator

            simulator = NativeSimulator()
        self.simulator = simulator

    def fly(self, scenarios: Sequence[ResolvedScenario], *,
            timeseries: bool = False) -> list[FlightResult]:  # fmt: skip
        """Fly ``scenarios``; return one :class:`FlightResult` each, in order."""
        groups: dict[tuple, list[int]] = {}
        for index, s in enumerate(scenarios):
            key = (s.duration_s, s.dt_s, s.initial.weight_lbf, s.initial.cg_mac,
                   s.initial.flaps_deg, s.initial.gear_down, s.icing.shape,
                   s.icing.k_alpha_stall_deg)  # fmt: skip
            groups.setdefault(key, []).append(index)
        results: list[FlightResult | None] = [None] * len(scenarios)
        for key, indices in groups.items():
            size = batch_size(key[0], key[1], timeseries)
            for start in range(0, len(indices), size):
                chunk = indices[start : start + size]
                flown = self.simulator.fly([scenarios[i] for i in chunk], timeseries=timeseries)
                for i, result in zip(chunk, flown, strict=True):
                    results[i] = result
        return results
