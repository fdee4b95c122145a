"""The ``replay`` participant: recorded signals from a run's MCAP log put back on the bus.

It has no inputs; each chosen recorded signal becomes an output of the same unit, shape, dtype
and frame (optionally renamed), whose value at bus time t_k is the last recorded value at or
before ``t_k + offset`` (zero-order hold; before the first record, the first record). A
controller FMU, an external solver or any downstream plugin can so be re-run against recorded
loads or states without the aero engine::

    plugins:
      loads: {use: replay, config: {file: runs/hover-20261213T101500Z/run.mcap,
                                    signals: ["aero/force_B", "aero/moment_B"]}}

Config errors (missing file, a signal not in the log, a rename clash) are reported when the
config is validated, before the run.
"""

from __future__ import annotations

import fnmatch
import json
from pathlib import Path
from typing import Any, Literal

import numpy as np
from pydantic import Field, model_validator

from vortexhub.core.bus.plugin import Plugin, PluginSpec, SetupContext
from vortexhub.core.bus.signal import Signal
from vortexhub.core.bus.status import Status
from vortexhub.core.bus.time import to_ns
from vortexhub.core.config.base import StrictModel
from vortexhub.core.config.scenario import MAX_TIME_NS

_BUS_OWNED = "bus/health/"


class ReplayConfig(StrictModel):
    """``config:`` of a ``replay`` plugin."""

    file: Path = Field(description="the run.mcap to read (or its run folder)")
    signals: list[str] = Field(min_length=1, description="recorded signal names or globs")
    rename: dict[str, str] = Field(default_factory=dict,
                                   description="recorded name -> name on the bus")
    offset: float = Field(0.0, ge=-MAX_TIME_NS / 1e9, le=MAX_TIME_NS / 1e9,
                          description="bus time t reads the record at t + offset [s] (within "
                                      "the bus's int64 ns)")
    at_end: Literal["hold", "terminate"] = Field(
        "hold", description="past the last record: hold the last values, or end the run")

    @model_validator(mode="after")
    def _check_against_log(self) -> ReplayConfig:
        from vortexhub.adapters.mcap_recording import ReplayError, open

        try:
            rec = open(self.file)
        except (ReplayError, OSError) as exc:
            raise ValueError(f"file: {exc}") from None
        except Exception as exc:  # noqa: BLE001 - a crafted log is a config problem, not a crash
            raise ValueError(f"file: {self.file}: cannot read this log: "
                             f"{type(exc).__name__}: {exc}") from None
        recorded = [s for s in rec.signals if not s.startswith(_BUS_OWNED)]
        problems, chosen = [], []
        for pat in self.signals:
            hits = [s for s in recorded if fnmatch.fnmatchcase(s, pat)]
            if not hits:
                problems.append(f"signals: '{pat}' matches no signal recorded in {rec.path}")
            chosen += [h for h in hits if h not in chosen]
        for src in self.rename:
            if src not in chosen:
                problems.append(f"rename: '{src}' is not among the replayed signals")
        outs = [self.rename.get(s, s) for s in chosen]
        for dup in sorted({o for o in outs if outs.count(o) > 1}):
            problems.append(f"rename: two replayed signals would both be named '{dup}'")
        if problems:
            raise ValueError("\n    ".join(problems))  # one problem per key
        return self


class ReplayPlugin(Plugin):
    """Publish recorded signals from an MCAP log at their recorded times (zero-order hold)."""

    Config = ReplayConfig

    def __init__(self, name: str = "replay", config: Any = None):
        super().__init__(name, config)
        from vortexhub.adapters.mcap_recording import open

        self._rec = open(self.config.file)
        recorded = [s for s in self._rec.signals if not s.startswith(_BUS_OWNED)]
        self._sources = []
        for pat in self.config.signals:
            self._sources += [s for s in recorded if fnmatch.fnmatchcase(s, pat)
                              and s not in self._sources]
        self._offset_ns = to_ns(self.config.offset)
        self._tracks: dict[str, tuple[np.ndarray, Any]] = {}
        self._t_ns = 0
        self._t_last_ns = 0

    def _out(self, src: str) -> str:
        return self.config.rename.get(src, src)

    def spec(self) -> PluginSpec:
        outputs = []
        for src in self._sources:
            ch = self._rec.info(src).metadata
            shape = tuple(json.loads(ch["shape"]))
            outputs.append(Signal(self._out(src), ch.get("unit", "1"), shape, ch["dtype"],
                                  ch.get("frame") or None,
                                  start=None if any(s < 0 for s in shape) else 0.0,
                                  doc=f"replayed from {self._rec.path.name}: {src}"))
        return PluginSpec(outputs=outputs, feedthrough=False,
                          doc=f"replay of {len(outputs)} signals from {self._rec.path}")

    def setup(self, ctx: SetupContext) -> None:
        for src in self._sources:
            sig = self._rec.signal(src)
            if len(sig) == 0:
                raise ValueError(f"replay '{self.name}': '{src}' has no messages in "
                                 f"{self._rec.path}")
            self._tracks[self._out(src)] = (sig.t_ns, sig.values)
        self._t_last_ns = max(int(t[-1]) for t, _ in self._tracks.values())

    def initialize(self, t_ns: int) -> None:
        self._t_ns = int(t_ns)

    def get_outputs(self) -> dict[str, Any]:
        t = self._t_ns + self._offset_ns
        out = {}
        for name, (times, values) in self._tracks.items():
            i = max(int(np.searchsorted(times, t, side="right")) - 1, 0)
            out[name] = values[i]
        return out

    def do_step(self, t_ns: int, dt_ns: int) -> Status | None:
        self._t_ns = int(t_ns) + int(dt_ns)
        if self.config.at_end == "terminate" and self._t_ns + self._offset_ns >= self._t_last_ns:
            self.message = f"end of the recording ({self._t_last_ns / 1e9:g} s)"
            return Status.TERMINATE
        return None

    def checkpoint(self) -> int:
        return self._t_ns

    def restore(self, state: int) -> None:
        self._t_ns = int(state)
