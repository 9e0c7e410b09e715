"""Independent native model of the aircraft: numpy, batched over Monte-Carlo draws.

It reads the same XML as JSBSim (aircraft, engines, systems) and flies many draws at once:
:mod:`~harness.native.airframe` (geometry, mass, engines, aerodynamic functions),
:mod:`~harness.native.fcs` (control-system components), :mod:`~harness.native.model` (RK4
rigid body, engines, trim), :mod:`~harness.native.simulation` (a batch of scenarios with the
pilot), and :class:`NativeBackend`, the ``--backend native`` of the harness.
"""

from __future__ import annotations

from collections.abc import Sequence

from harness.backend import FlightResult
from harness.scenario import ResolvedScenario

#: Largest number of draws flown as one batch (memory: about 1 MB per draw for a 420 s run).
MAX_BATCH = 1000


class NativeBackend:
    """The native backend: groups scenarios of one configuration and flies each group batched."""

    name = "native"

    def __init__(self, simulator=None):
        if simulator is None:
            from harness.native.simulation import NativeSimulator

            simulator = NativeSimulator()
        self.simulator = simulator

    def fly(self, scenarios: Sequence[ResolvedScenario], *,
            timeseries: bool = False) -> list[FlightResult]:  # fmt: skip
        """Fly ``scenarios``; return one :class:`FlightResult` each, in order."""
        groups: dict[tuple, list[int]] = {}
        for index, s in enumerate(scenarios):
            key = (s.duration_s, s.dt_s, s.initial.weight_lbf, s.initial.cg_mac,
                   s.initial.flaps_deg, s.initial.gear_down, s.icing.shape)  # fmt: skip
            groups.setdefault(key, []).append(index)
        results: list[FlightResult | None] = [None] * len(scenarios)
        for indices in groups.values():
            for start in range(0, len(indices), MAX_BATCH):
                chunk = indices[start : start + MAX_BATCH]
                flown = self.simulator.fly([scenarios[i] for i in chunk], timeseries=timeseries)
                for i, result in zip(chunk, flown, strict=True):
                    results[i] = result
        return results
