"""The validated scenario handed to the runner: settings, plugin classes and their configs."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import BaseModel

from vortexhub.core.config.scenario import ConnectionSettings, RunSettings

__all__ = ["PluginEntry", "Scenario"]


def _dump(value: Any) -> Any:
    if isinstance(value, BaseModel):
        return value.model_dump(mode="json", by_alias=True)
    if isinstance(value, dict):
        return {k: _dump(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_dump(v) for v in value]
    if isinstance(value, Path):
        return str(value)
    return value


@dataclass
class PluginEntry:
    """One enabled plugin of a scenario, ready to instantiate as ``cls(name, config)``.

    Parameters
    ----------
    name : str
        Instance name (the key under ``plugins:``; ``aero`` for the ``engine:`` block).
    use : str
        What ``use:`` said (entry-point name or ``module:Class``).
    cls : type
        The plugin class.
    config : pydantic.BaseModel or dict
        The validated ``Config`` instance (a dict only for a class without a ``Config`` model).
    period : int or None
        Scenario override of the plugin's period [ticks]; None keeps ``PluginSpec.period``.
    on_error : {'abort', 'disable', 'ignore'}
        Failure policy, resolved from the role when the scenario did not say.
    role : {'participant', 'observer'}
        From the class (``Observer`` subclasses are observers).
    key_path : str
        Where the entry sits in the scenario (``plugins.fdm`` or ``engine``).
    """

    name: str
    use: str
    cls: type
    config: Any
    period: int | None
    on_error: str
    role: str
    key_path: str
    deadline_s: float | None = None  # per-tick call deadline [s] (PluginSettings.deadline_s)
    isolate: str = "none"  # "process": in a child process (PluginSettings.isolate)
    nonfinite: str = "warn"  # "fail": a NaN/inf output ends the run (PluginSettings.nonfinite)
    memory_gb: float | None = None  # isolate: process: the child's memory limit [GB]

    def resolved(self) -> dict:
        """JSON-ready entry with every default filled in."""
        return {"use": self.use, "period": self.period, "on_error": self.on_error,
                "deadline_s": self.deadline_s, "isolate": self.isolate,
                "nonfinite": self.nonfinite, "memory_gb": self.memory_gb, "enabled": True,
                "config": _dump(self.config)}


@dataclass
class Scenario:
    """A validated scenario.

    Attributes
    ----------
    case : str
        Case name (``case:``, default the file stem).
    run : RunSettings
        Time stepping; ``run.n_steps`` and ``run.dt_ns`` give the bus's numbers.
    engine : pydantic.BaseModel or dict or None
        Validated ``engine:`` block (also the config of plugin ``aero``).
    plugins : dict of str to PluginEntry
        Enabled plugins in scenario order (``aero`` first, the default logger last).
    disabled : list of str
        Plugins switched off with ``enabled: false``.
    connect : list of ConnectionSettings
        Explicit edges.
    file, path : str, pathlib.Path
        Display name and absolute path of the scenario file.
    overrides : list of str
        The ``--set`` strings applied.
    """

    case: str
    description: str
    run: RunSettings
    engine: Any
    plugins: dict[str, PluginEntry]
    disabled: list[str]
    connect: list[ConnectionSettings]
    file: str
    path: Path
    overrides: list[str] = field(default_factory=list)

    @property
    def name(self) -> str:
        """Run name: ``run.name`` or the case."""
        return self.run.name or self.case

    def resolved(self) -> dict:
        """The whole configuration as run, with defaults filled in (for ``summary.json``)."""
        plugins = {name: entry.resolved() for name, entry in self.plugins.items()}
        for entry in self.plugins.values():
            if entry.key_path == "engine":  # its config is the `engine:` block
                del plugins[entry.name]["config"]
        plugins.update({name: {"enabled": False} for name in self.disabled})
        run = self.run.model_dump(mode="json")
        run["name"] = self.name
        run["steps"] = self.run.n_steps
        return {
            "case": self.case,
            "description": self.description,
            "source": str(self.path),
            "overrides": list(self.overrides),
            "run": run,
            "engine": _dump(self.engine),
            "plugins": plugins,
            "connect": [_dump(c) for c in self.connect],
        }
