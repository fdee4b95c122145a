"""Plugin protocol: what a bus participant or observer declares, implements and may rely on.

The rules of the protocol (the scheduler, :mod:`vortexhub.core.bus.scheduler`, enforces them;
``tests/contract/test_protocol.py`` breaks when a plugin reaches around them)::

    declare, before anything runs (pure: no files, no SDK sessions, no side effects):
        spec()       -> PluginSpec: inputs and outputs (Signal), feedthrough per output,
                        period, role, observe_all, provides and requires (Resource)
        resources()  -> {name: value} for every resource in spec().provides

    a plugin may READ only
        its own typed config (self.config, validated from its Config model before the run),
        the values of its declared inputs (set_inputs; observers: Snapshot.values holds their
            inputs only, or every signal with observe_all),
        the SetupContext: clock (dt_ns, steps, period), run folder, case name, its logger,
            the signal catalogue of the run, which of its optional inputs are connected, and
            ctx.resources = exactly the resources it declared in requires;
        never another plugin object, the scenario file or dict, or module-level shared state.
    a plugin may WRITE only
        its declared outputs, returned by get_outputs() (anything else is an error),
        files under ctx.run_dir (when it is not None),
        log records through ctx.log.
    a plugin may ASSUME this order (one run):
        spec() and resources() of every plugin (build; `vortexhub check` stops here)
        setup(ctx) for all, in execution order, then initialize(t_0) for all
        per tick k, for participants in order of the feedthrough graph:
            set_inputs(values at t_k) -> get_outputs()       (no time advance)
        observers: observe(read-only snapshot of t_k)
        per tick k, for participants: [set_inputs(final values at t_k)] -> do_step(t_k, dt)
        after the last tick: summary() of every plugin -> on_summary(summary.json contents)
        finalize(reason) for every plugin that was set up, in reverse order, always.
    checkpoint()/restore(state) are optional; a plugin that has them returns/accepts a deep,
        picklable copy of its evolving state.
"""

from __future__ import annotations

import logging
import shutil
from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import StrEnum
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from vortexhub.core.bus.resource import Resource
from vortexhub.core.bus.signal import Signal
from vortexhub.core.bus.status import Status

SCRATCH_DIR = ".tmp"
"""A run folder's scratch folder (:func:`scratch_dir`), removed when the run ends."""


def scratch_dir(run_dir: Path | None, owner: str) -> Path | None:
    """A fresh temporary folder for ``owner`` (a plugin name): ``<run_dir>/.tmp/<owner>``, as
    an absolute path (``ctx.run_dir`` of the plugin's :class:`SetupContext`).

    Extracted FMUs and other scratch files go here instead of the system's temporary folder:
    the run removes ``<run_dir>/.tmp`` when it ends, and what a killed run left stays inside
    its own folder (``vortexhub resume`` removes it). None without a run folder (then use
    :mod:`tempfile` and clean up in ``finalize``).
    """
    if run_dir is None:
        return None
    path = Path(run_dir).absolute() / SCRATCH_DIR / owner  # absolute: fmpy may chdir
    if path.exists():
        shutil.rmtree(path, ignore_errors=True)
    path.mkdir(parents=True)
    return path


class Role(StrEnum):
    """A participant computes outputs and advances time; an observer only watches."""

    PARTICIPANT = "participant"
    OBSERVER = "observer"


@dataclass
class PluginSpec:
    """What a plugin reads and writes, declared before anything runs.

    Parameters
    ----------
    inputs, outputs : list of Signal
        Signals read and written.
    feedthrough : bool or dict
        Per output name: True if the output at t_k depends on the inputs at t_k. A single bool
        applies to every output. Outputs missing from the dict count as feedthrough (the
        conservative choice).
    period : int
        Run every ``period`` base ticks (zero-order hold in between); the scenario may override.
    role : Role
        Participant or observer.
    observe_all : bool
        Observers only: see every signal on the bus (the logger), not just ``inputs``.
    doc : str
        One line saying what the plugin does.
    provides : list of Resource
        Setup-time objects this plugin makes available (values from ``Plugin.resources()``).
    requires : list of Resource
        Setup-time objects this plugin needs (``ctx.resources``); a required one without a
        provider is a build error.
    """

    inputs: list[Signal] = field(default_factory=list)
    outputs: list[Signal] = field(default_factory=list)
    feedthrough: bool | dict[str, bool] = True
    period: int = 1
    role: Role = Role.PARTICIPANT
    observe_all: bool = False
    doc: str = ""
    provides: list[Resource] = field(default_factory=list)
    requires: list[Resource] = field(default_factory=list)

    def is_feedthrough(self, output: str) -> bool:
        """Whether ``output`` depends on the inputs at the same instant."""
        if isinstance(self.feedthrough, bool):
            return self.feedthrough
        return self.feedthrough.get(output, True)

    @property
    def any_feedthrough(self) -> bool:
        """Whether any output depends on the inputs at the same instant."""
        return any(self.is_feedthrough(s.name) for s in self.outputs)


@dataclass(frozen=True)
class SetupContext:
    """What a plugin gets at setup: the run's clock and folder, the signal catalogue, and the
    resources it declared. Nothing else of the run reaches a plugin.

    Attributes
    ----------
    dt_ns : int
        Base time step [ns].
    steps : int
        Number of base steps of the run.
    run_dir : Path or None
        Run folder (None in tests that write nothing).
    signals : Mapping[str, Signal]
        Every output on the bus, by name (plus ``bus/health/<plugin>``).
    log : logging.Logger
        Logger of this plugin.
    case : str
        Case name of the run.
    period : int
        This plugin's effective period [base ticks].
    connected : frozenset of str
        This plugin's inputs that are fed by an output (the others hold their start values).
    resources : Mapping[str, Any]
        The resources this plugin declared in ``spec().requires`` that some plugin provides
        (a :class:`~vortexhub.core.bus.resource.DeclaredView`: any other name is an error).
    """

    dt_ns: int
    steps: int
    run_dir: Path | None = None
    signals: Mapping[str, Signal] = field(default_factory=dict)
    log: logging.Logger = field(default_factory=lambda: logging.getLogger("vortexhub"))
    case: str = ""
    period: int = 1
    connected: frozenset[str] = frozenset()
    resources: Mapping[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class Snapshot:
    """Read-only view of the bus after every output of a tick has been computed.

    Attributes
    ----------
    tick : int
        Base tick k.
    t_ns : int
        Simulation time t_k [ns].
    values : Mapping[str, np.ndarray]
        Every signal's current value (read-only arrays).
    signals : Mapping[str, Signal]
        Signal declarations by name.
    health : Mapping[str, Status]
        Status of every plugin at this tick.
    """

    tick: int
    t_ns: int
    values: Mapping[str, np.ndarray]
    signals: Mapping[str, Signal]
    health: Mapping[str, Status]

    @property
    def t_s(self) -> float:
        """Simulation time [s]."""
        return self.t_ns / 1e9


class Plugin:
    """Base class of every bus participant.

    Subclasses set ``Config`` (a pydantic model of their ``config:`` block) and implement
    ``spec`` and the lifecycle methods they need; the defaults do nothing.

    Parameters
    ----------
    name : str
        Instance name (the key under ``plugins:`` in the scenario).
    config : pydantic.BaseModel or None
        Validated config; ``None`` gives the defaults of ``Config``.
    """

    Config: ClassVar[Any] = None

    def __init__(self, name: str, config: Any = None):
        self.name = name
        if config is None and self.Config is not None:
            config = self.Config()
        elif isinstance(config, Mapping) and self.Config is not None:
            config = self.Config.model_validate(dict(config))
        self.config = config
        self.message = ""

    def spec(self) -> PluginSpec:
        """Declare inputs, outputs, feedthrough, role and resources (pure)."""
        raise NotImplementedError

    def resources(self) -> Mapping[str, Any]:
        """Values of the resources declared in ``spec().provides`` (pure, called at build)."""
        return {}

    def setup(self, ctx: SetupContext) -> None:
        """Allocate resources; ``ctx`` gives the clock, run folder and signal catalogue."""

    def initialize(self, t_ns: int) -> None:
        """Set the state at the start time."""

    def set_inputs(self, inputs: Mapping[str, np.ndarray]) -> None:
        """Receive input values for the current tick (may be called twice; idempotent)."""

    def get_outputs(self) -> Mapping[str, Any]:
        """Return output values at the current time, without advancing time."""
        return {}

    def do_step(self, t_ns: int, dt_ns: int) -> Status | None:
        """Advance from ``t_ns`` to ``t_ns + dt_ns``; may return ``Status.TERMINATE``."""
        return None

    def finalize(self, reason: str) -> None:
        """Release resources; always called, in reverse order, whatever happened."""

    def summary(self) -> dict[str, float]:
        """Figures of the case for ``summary.json`` (flat dict)."""
        return {}

    def on_summary(self, summary: Mapping[str, Any]) -> None:
        """Receive the run's summary (the contents of ``summary.json``) before ``finalize``.

        Called once, after every plugin's :meth:`summary`, for every plugin that was set up
        (the logger stores it in the log). The mapping must not be changed.
        """

    def checkpoint(self) -> Any:
        """Return a copy of the evolving state (optional)."""
        raise NotImplementedError(f"{type(self).__name__} does not support checkpoints")

    def restore(self, state: Any) -> None:
        """Restore a state returned by ``checkpoint`` (optional)."""
        raise NotImplementedError(f"{type(self).__name__} does not support checkpoints")

    @classmethod
    def doc_line(cls) -> str:
        """First paragraph of the class docstring, joined into one line."""
        paragraph = (cls.__doc__ or "").strip().split("\n\n")[0]
        return " ".join(line.strip() for line in paragraph.splitlines())


class Observer(Plugin):
    """Base class of observers: they see a read-only snapshot of every tick."""

    def observe(self, snap: Snapshot) -> None:
        """Look at the bus after all outputs of a tick (must not change anything)."""
