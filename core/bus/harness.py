"""A small harness for tests: drive one plugin with fixed inputs and record what happens."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from vortexhub.core.bus.plugin import Plugin, PluginSpec, Role
from vortexhub.core.bus.resource import Resource
from vortexhub.core.bus.scheduler import Bus, RunReport
from vortexhub.core.bus.signal import Signal
from vortexhub.core.bus.time import to_ns

InputSource = Mapping[str, Any] | Callable[[int, float], Mapping[str, Any]]


class FixedInputs(Plugin):
    """Publishes given values (constant, or a function of tick and time) as outputs."""

    def __init__(self, name: str, signals: list[Signal], source: InputSource, dt_s: float):
        super().__init__(name)
        self.signals = signals
        self.source = source
        self.dt_s = dt_s
        self.tick = 0

    def spec(self) -> PluginSpec:
        return PluginSpec(outputs=list(self.signals), feedthrough=False,
                          doc="fixed inputs of the test harness")

    def initialize(self, t_ns: int) -> None:
        self.tick = 0

    def get_outputs(self):
        vals = self.source(self.tick, self.tick * self.dt_s) if callable(self.source) \
            else self.source
        return {s.name: vals[s.name] for s in self.signals if s.name in vals}

    def do_step(self, t_ns: int, dt_ns: int):
        self.tick += 1


class Recorder(Plugin):
    """Records every output of the plugin under test (a participant so that it sees all)."""

    def __init__(self, name: str, signals: list[Signal]):
        super().__init__(name)
        self.signals = [Signal(s.name, s.unit, s.shape, s.dtype, s.frame, s.start)
                        for s in signals]
        self.records: dict[str, list[np.ndarray]] = {s.name: [] for s in signals}
        self.ticks: list[int] = []
        self._tick = 0

    def spec(self) -> PluginSpec:
        return PluginSpec(inputs=self.signals, feedthrough=True, role=Role.PARTICIPANT,
                          doc="records the outputs of the plugin under test")

    def set_inputs(self, inputs):
        self._last = {k: np.array(v) for k, v in inputs.items()}

    def get_outputs(self):
        for k, v in self._last.items():
            self.records[k].append(v)
        self.ticks.append(self._tick)
        return {}

    def do_step(self, t_ns, dt_ns):
        self._tick += 1

    @property
    def rows(self) -> list[dict[str, np.ndarray]]:
        """The records by tick: one ``{signal: value}`` per recorded tick."""
        return [{k: v[i] for k, v in self.records.items()} for i in range(len(self.ticks))]

    def checkpoint(self):
        """Its tick; what it recorded stays with this run (a restored run records afresh)."""
        return self._tick

    def restore(self, state) -> None:
        self._tick = int(state)


@dataclass
class HarnessResult:
    """What a harness run produced.

    Attributes
    ----------
    outputs : dict
        Output name -> array over ticks (first axis = tick 0 .. steps); a list of arrays for
        outputs whose shape changes from tick to tick (variable-length signals).
    trace : list
        (plugin, method, tick) of every call, in order.
    report : RunReport
    """

    outputs: dict[str, np.ndarray]
    trace: list[tuple[str, str, int]]
    report: RunReport
    times_s: np.ndarray = field(default_factory=lambda: np.zeros(0))


class FixedResources(Plugin):
    """Provides given setup-time resources (those the plugin under test requires)."""

    def __init__(self, name: str, declared: list[Resource], values: Mapping[str, Any]):
        super().__init__(name)
        self.declared = declared
        self.values = dict(values)

    def spec(self) -> PluginSpec:
        return PluginSpec(provides=list(self.declared), doc="fixed resources of the harness")

    def resources(self) -> Mapping[str, Any]:
        return self.values


def drive(plugin: Plugin, inputs: InputSource | None = None, steps: int = 10,
          dt: float = 0.01, resources: Mapping[str, Any] | None = None,
          run_dir=None) -> HarnessResult:
    """Run ``plugin`` alone against fixed inputs for ``steps`` ticks of ``dt`` [s].

    Inputs the source does not provide stay unconnected (allowed only if optional);
    ``resources`` provides the setup-time resources the plugin requires, by name.
    """
    spec = plugin.spec()
    provided = inputs(0, 0.0) if callable(inputs) else (inputs or {})
    in_signals = [s for s in spec.inputs if s.name in provided]
    others: list[Plugin] = []
    if in_signals:
        others.append(FixedInputs("harness_inputs", in_signals, inputs, dt))
    given = [r for r in spec.requires if r.name in (resources or {})]
    if given:
        others.append(FixedResources("harness_resources", given, resources or {}))
    recorder = Recorder("harness_recorder", spec.outputs)
    bus = Bus(others + [plugin, recorder], to_ns(dt), steps, run_dir=run_dir,
              record_trace=True)
    report = bus.run()
    outputs = {k: _stack(v) for k, v in recorder.records.items()}
    trace = [t for t in report.trace if not t[0].startswith("harness_")]
    return HarnessResult(outputs, trace, report, np.array(recorder.ticks) * dt)


def _stack(values: list[np.ndarray]) -> np.ndarray | list[np.ndarray]:
    """Stack per-tick values into one array, or keep the list when their shapes differ."""
    if len({np.shape(v) for v in values}) <= 1:
        return np.array(values)
    return list(values)
