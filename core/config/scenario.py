"""Typed models of a scenario file (``docs/design.md`` §6).

```yaml
case: swept_wing                 # written to summary.json (default: the file name)
description: Weber & Brebner 45 deg swept wing
run: {name: swept_wing, dt: 0.002, steps: 200}
engine: {...}                    # the aero engine's settings -> plugin "aero" (use: engine)
plugins:
  fdm: {use: jsbsim, period: 1, on_error: abort, enabled: true, config: {...}}
  log: {use: mcap}               # added by default; `log: {enabled: false}` turns it off
connect:
  - {from: ctrl/elevator_cmd, to: vehicle/tilt/elevator, delay: 1, start: 0.0}
```

Every model forbids unknown keys (:class:`vortexhub.core.config.base.StrictModel`). The plugin
``config:`` blocks and the ``engine:`` block are validated by the models their owners declare
(``Plugin.Config``, ``EngineSettings``) in :mod:`vortexhub.core.config.loader`, not here.
"""

from __future__ import annotations

import math
import re
from typing import Annotated, Any, Literal

from pydantic import AfterValidator, Field, field_validator, model_validator

from vortexhub.core.config.base import StrictModel, check_finite

__all__ = [
    "MAX_DELAY",
    "MAX_NAME",
    "MAX_TIME_NS",
    "ConnectionSettings",
    "PluginSettings",
    "RunSettings",
    "ScenarioSettings",
    "StrictModel",
    "folder_stem_problem",
]

OnError = Literal["abort", "disable", "ignore"]

_PLUGIN_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_\-]*$")

#: Longest run name (the run folder is ``<name>-<UTC stamp>``, 20 characters more).
MAX_NAME = 100
_STEM = re.compile(r"^\w[\w.+\-]*$")  # letters and digits of any script, _ . + -

#: Longest delay of a connection [ticks] (the bus keeps a line of that many values).
MAX_DELAY = 1_000_000

#: Longest run [ns]: the bus counts time in int64 nanoseconds (about 292 years).
MAX_TIME_NS = 2**63 - 1


def folder_stem_problem(name: str) -> str | None:
    """Why ``name`` cannot be the stem of a run folder (``runs/<name>-<UTC stamp>/``), or
    ``None``: a plain folder name of at most :data:`MAX_NAME` characters, letters, digits and
    ``_ . + -``, starting with a letter, a digit or ``_`` (so never ``..``, a path or hidden)."""
    if "/" in name or "\\" in name or name in (".", "..") or name.startswith("~"):
        return (f"must be a plain folder name, not a path (got {name[:60]!r}): the run folder "
                "is runs/<name>-<UTC stamp>/; give --out DIR to put it elsewhere")
    if len(name) > MAX_NAME:
        return (f"must be at most {MAX_NAME} characters, the stem of the run folder "
                f"(got {len(name)})")
    if not _STEM.match(name):
        return ("must be a folder name of letters, digits and _ . + - (no spaces), starting "
                f"with a letter, a digit or _ (got {name[:60]!r})")
    return None


#: Where the output rates that ``run.output`` used to hold live now.
OUTPUT_MOVED = ("run.output was removed: the particle field's rate is engine.particles_every "
                "(the logger records every field the engine publishes), the VTK rate is the "
                "vtk plugin's config.every (plugins.<name>: {use: vtk, config: {every: N}})")


def _plugin_name(name: str) -> str:
    if not _PLUGIN_NAME.match(name):
        raise ValueError(f"plugin name {name!r} must start with a letter or '_' and contain only "
                         "letters, digits, '_' and '-'")
    return name


#: A key of ``plugins:`` (each bad one is its own problem, at ``plugins.<name>``).
PluginName = Annotated[str, AfterValidator(_plugin_name)]


class RunSettings(StrictModel):
    """Time stepping of the run.

    Parameters
    ----------
    name : str, optional
        Run name, the stem of the run folder ``runs/<name>-<UTC stamp>/`` (default: the case):
        a plain folder name (:func:`folder_stem_problem`), never a path.
    dt : float
        Base time step [s], >= 1 ns and finite.
    t_end : float, optional
        Simulated duration [s], > 0; give exactly one of ``t_end`` and ``steps``.
    steps : int, optional
        Number of base ticks, >= 1; the run's duration ``steps * dt`` fits the bus's int64
        nanoseconds (:data:`MAX_TIME_NS`, about 292 years).

    Output rates are not run settings: the particle field's is ``engine.particles_every``, the
    VTK files' the ``vtk`` plugin's ``config.every`` (a leftover ``output:`` key is refused
    with that message).
    """

    name: str | None = None
    dt: float = Field(gt=0)
    t_end: float | None = Field(None, gt=0)
    steps: int | None = Field(None, ge=1)

    @model_validator(mode="before")
    @classmethod
    def _no_output(cls, data: Any) -> Any:
        if isinstance(data, dict) and "output" in data:
            raise ValueError(OUTPUT_MOVED)
        return data

    @field_validator("name")
    @classmethod
    def _folder_stem(cls, value: str | None) -> str | None:
        why = None if value is None else folder_stem_problem(value)
        if why:
            raise ValueError(why)
        return value

    @field_validator("dt", "t_end")
    @classmethod
    def _finite(cls, value: float | None) -> float | None:
        if value is not None and not math.isfinite(value):
            raise ValueError(f"must be a finite number (got {value})")
        if value is not None and value * 1e9 > MAX_TIME_NS:
            raise ValueError(f"must be at most {MAX_TIME_NS / 1e9:.3g} s, the bus's time range "
                             f"(int64 ns, about 292 years; got {value:g})")
        return value

    @field_validator("steps")
    @classmethod
    def _countable(cls, value: int | None) -> int | None:
        if value is not None and value > MAX_TIME_NS:
            raise ValueError(f"must be at most {MAX_TIME_NS:.3g}, the bus's time range in 1 ns "
                             f"ticks (int64 ns, about 292 years; got {value:.3g})")
        return value

    @field_validator("dt")
    @classmethod
    def _resolvable(cls, value: float) -> float:
        if round(value * 1e9) < 1:
            raise ValueError(f"must be at least 1 ns, the bus's time resolution (got {value})")
        return value

    @model_validator(mode="after")
    def _one_duration(self) -> RunSettings:
        if (self.t_end is None) == (self.steps is None):
            given = "both" if self.steps is not None else "neither"
            raise ValueError(f"give exactly one of t_end [s] or steps (got {given})")
        if self.n_steps * self.dt_ns > MAX_TIME_NS:
            raise ValueError(f"{self.n_steps:g} steps of {self.dt:g} s last longer than the bus's "
                             f"time range ({MAX_TIME_NS / 1e9:.3g} s: int64 ns, about 292 years)")
        return self

    @property
    def n_steps(self) -> int:
        """Number of base ticks: ``steps``, or ``t_end / dt`` rounded up (1e-9 tolerance)."""
        if self.steps is not None:
            return self.steps
        return max(1, math.ceil(self.t_end / self.dt - 1e-9))

    @property
    def dt_ns(self) -> int:
        """Base time step [ns]."""
        return round(self.dt * 1e9)


#: Default per-tick call deadline by ``use`` [s]: far above a healthy call, so that only a hang
#: reaches it (the engine's first step compiles its kernels; a VPM step with 10^6 particles
#: takes minutes on a laptop core).
DEADLINES_S = {"engine": 3600.0, "jsbsim": 120.0, "fmu": 120.0, "prescribed": 60.0,
               "mcap": 600.0, "vtk": 1200.0, "remote": 600.0, "default": 600.0}


class PluginSettings(StrictModel):
    """One entry of ``plugins:``.

    Parameters
    ----------
    use : str
        Installed plugin name (entry point in group ``vortexhub.plugins``) or ``module:Class``.
        Required unless ``enabled`` is false.
    period : int, optional
        Run every ``period`` base ticks (zero-order hold in between), >= 1; default: the
        plugin's own ``PluginSpec.period``.
    on_error : {'abort', 'disable', 'ignore'}, optional
        What an exception does; default by role: participants ``abort``, observers ``disable``.
    enabled : bool
        ``false`` leaves the plugin out of the run.
    deadline_s : float, optional
        Longest per-tick call (``set_inputs``, ``get_outputs``, ``do_step``, ``observe``) [s];
        past it the run ends FAILED naming the plugin, the method and the tick. Default by
        kind: :data:`DEADLINES_S` (``default`` for a plugin it does not name).
    isolate : {'none', 'process'}
        ``process`` runs a participant in its own child process
        (:mod:`vortexhub.core.bus.isolate`): a segfault, ``os._exit`` or native hang costs
        the plugin (the run ends FAILED naming it), not the run's summary and log.
    memory_gb : float, optional
        With ``isolate: process``: the child's address-space limit [GB]; past it the plugin
        gets a ``MemoryError`` (the run ends FAILED naming it) instead of the machine's
        out-of-memory killer taking the run.
    nonfinite : {'warn', 'fail'}
        A NaN or infinite output: warned once per signal (``warn``), or the run ends FAILED
        naming plugin, tick and signal (``fail``; :mod:`vortexhub.core.bus.guard`).
    config : dict
        The plugin's own settings, validated by its ``Config`` model.
    """

    use: str | None = None
    period: int | None = Field(None, ge=1)
    on_error: OnError | None = None
    deadline_s: float | None = Field(None, gt=0.0, le=7 * 86400.0, allow_inf_nan=False)
    isolate: Literal["none", "process"] = "none"
    nonfinite: Literal["warn", "fail"] = "warn"
    memory_gb: float | None = Field(None, gt=0.0, le=1e6, allow_inf_nan=False)
    enabled: bool = True
    config: dict[str, Any] = Field(default_factory=dict)

    @model_validator(mode="after")
    def _use_given(self) -> PluginSettings:
        if self.enabled and not self.use:
            raise ValueError("'use' is required: an installed plugin name or module:Class")
        if self.memory_gb is not None and self.isolate != "process":
            raise ValueError("memory_gb limits the child process of isolate: process; give "
                             "isolate: process too")
        return self


class ConnectionSettings(StrictModel):
    """One entry of ``connect:``: feed output ``from`` into input ``to``.

    Parameters
    ----------
    from : str
        Output signal name (``ctrl/elevator_cmd``).
    to : str
        Input signal name (``vehicle/tilt/elevator``).
    delay : int
        Delay in base ticks, >= 0 and at most :data:`MAX_DELAY` (the bus holds one value per
        tick of delay) and the run's steps; a delay of 1 or more breaks a feedthrough cycle.
    start : float or list, optional
        Value seen by ``to`` during the first ``delay`` ticks (default: the output's start).
    """

    source: str = Field(alias="from", min_length=1)
    to: str = Field(min_length=1)
    delay: int = Field(0, ge=0, le=MAX_DELAY)
    start: float | list[Any] | None = None

    @field_validator("start")
    @classmethod
    def _finite_start(cls, value: Any) -> Any:
        return check_finite(value, "start")


class ScenarioSettings(StrictModel):
    """The top level of a scenario file (plugin configs still raw)."""

    case: str | None = None
    description: str = ""
    run: RunSettings
    engine: dict[str, Any] | None = None
    plugins: dict[PluginName, dict[str, Any]] = Field(default_factory=dict)
    connect: list[ConnectionSettings] = Field(default_factory=list)

    @field_validator("plugins", "connect", mode="before")
    @classmethod
    def _empty_is_none(cls, value: Any, info: Any) -> Any:
        """``plugins:`` or ``connect:`` with nothing under it means none."""
        if value is None:
            return {} if info.field_name == "plugins" else []
        return value
