"""Whole-run checkpoints: the bus state of :meth:`Bus.checkpoint` in a file, and its checks.

A checkpoint is taken between ticks (after ``Bus.step()`` returned, before the next) and holds
the next tick, every value on the bus, the delay lines, the plugins' statuses, the state of
every participant (``Plugin.checkpoint()``, all of them or the checkpoint is refused) and of
every observer that has one, the case name and the base step.

Save and restart::

    save_checkpoint(path, bus.checkpoint(), config=scenario.resolved())
    state = load_checkpoint(path, config=scenario.resolved())   # format and config checked
    bus = build_bus(scenario)              # a fresh bus of the same scenario
    bus.start(); bus.restore(state)        # then step() to the end, finalize()

``load_checkpoint`` refuses a file of another config (only ``run.steps`` / ``run.t_end`` may
differ, so a restart may run longer); ``Bus.restore`` refuses a state of another case, base
step, set of participants or wiring (``CheckpointError``, every problem at once). Observers
without a checkpoint (the MCAP logger, the VTK writer) start afresh in the new run and record
from the restart tick on.

The file is a pickle (``{"format": "vortexhub-checkpoint", "version": FORMAT_VERSION,
"case", "config", "state"}``) written atomically (temporary file in the same folder, then
``os.replace``). Unpickling runs code named in the file: load only checkpoints you wrote.
"""

from __future__ import annotations

import json
import os
import pickle
import tempfile
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from vortexhub.core.bus.plugin import Plugin, PluginSpec, Role

__all__ = ["FORMAT_VERSION", "CheckpointError", "load_checkpoint", "mismatch", "plugin_states",
           "restore_plugins", "save_checkpoint", "unsupported"]

FORMAT_VERSION = 1
_MAGIC = "vortexhub-checkpoint"
_RUN_LENGTH = ("steps", "t_end")
_NOT_COMPARED = ("source", "overrides", "description")  # how the config was given, not what


class CheckpointError(RuntimeError):
    """A run cannot be checkpointed, or a checkpoint does not fit the bus it is restored into.

    Parameters
    ----------
    problems : list of str
        One line per problem (each names the plugin or the setting).
    """

    def __init__(self, problems: Iterable[str], what: str = "checkpoint"):
        self.problems = list(problems)
        super().__init__(f"{what}: " + "; ".join(self.problems))


def save_checkpoint(path: str | Path, state: Mapping[str, Any],
                    config: Mapping[str, Any] | None = None) -> Path:
    """Write a state of ``Bus.checkpoint()`` to ``path`` atomically; return the path.

    Parameters
    ----------
    path : path
        The file (its folder is created).
    state : dict
        From ``Bus.checkpoint()``.
    config : dict, optional
        The scenario's resolved config (``Scenario.resolved()``), checked on load.

    Raises
    ------
    CheckpointError
        If part of the state cannot be written (e.g. an FMU state handle that only lives in
        this process); the file at ``path`` is then left as it was.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            pickle.dump({"format": _MAGIC, "version": FORMAT_VERSION,
                         "case": state.get("case"), "config": config, "state": dict(state)},
                        fh, protocol=pickle.HIGHEST_PROTOCOL)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException as exc:
        Path(tmp).unlink(missing_ok=True)
        if isinstance(exc, NotImplementedError | TypeError | pickle.PicklingError):
            raise CheckpointError([str(exc)], f"cannot write {path}") from exc
        raise
    return path


def load_checkpoint(path: str | Path, config: Mapping[str, Any] | None = None) -> dict:
    """Read a checkpoint file written by :func:`save_checkpoint`; return the bus state.

    Parameters
    ----------
    path : path
    config : dict, optional
        The resolved config of the scenario to restart; compared with the file's, leaving out
        the run length (``run.steps``, ``run.t_end``) and how the config was given (``source``
        file, ``overrides``, ``description``).

    Raises
    ------
    CheckpointError
        If the file is not a vortexhub checkpoint, has another format version, or was written
        for another config.
    """
    path = Path(path)
    try:
        with open(path, "rb") as fh:
            data = pickle.load(fh)
    except OSError as exc:
        raise CheckpointError([f"cannot read the file ({exc.strerror or exc})"],
                              str(path)) from exc
    except (pickle.UnpicklingError, EOFError, AttributeError, ImportError) as exc:
        raise CheckpointError([f"not a readable checkpoint ({type(exc).__name__}: {exc})"],
                              str(path)) from exc
    if not isinstance(data, dict) or data.get("format") != _MAGIC:
        raise CheckpointError(["not a vortexhub checkpoint file"], str(path))
    if data.get("version") != FORMAT_VERSION:
        raise CheckpointError([f"checkpoint format version {data.get('version')}, this "
                               f"vortexhub reads version {FORMAT_VERSION}"], str(path))
    if config is not None:
        diff = _config_diff(_comparable(data.get("config") or {}), _comparable(config))
        if diff:
            raise CheckpointError(["written for another scenario config; it differs at "
                                   + ", ".join(diff[:8]) + (" ..." if len(diff) > 8 else "")],
                                  str(path))
    return data["state"]


def mismatch(state: Mapping[str, Any], *, case: str, dt_ns: int,
             participants: Iterable[str]) -> list[str]:
    """Why a ``Bus.checkpoint()`` state does not belong to a bus of this case, base step and
    participants (empty list: it does)."""
    problems = []
    if state.get("format") != FORMAT_VERSION:
        problems.append(f"checkpoint format {state.get('format')}, expected {FORMAT_VERSION}")
    if state.get("case") != case:
        problems.append(f"the checkpoint is of case '{state.get('case')}', this run is '{case}'")
    if state.get("dt_ns") != dt_ns:
        problems.append(f"base step {state.get('dt_ns')} ns in the checkpoint, {dt_ns} ns here")
    have, want = set(state.get("plugins", {})), set(participants)
    if have != want:
        problems.append(f"participants differ: checkpoint {sorted(have)}, this run "
                        f"{sorted(want)}")
    return problems


def unsupported(plugins: Mapping[str, Plugin], specs: Mapping[str, PluginSpec]) -> list[str]:
    """One line per participant whose class does not implement ``checkpoint()``."""
    return [f"plugin '{n}' ({type(p).__name__}) does not support checkpoints"
            for n, p in plugins.items() if specs[n].role == Role.PARTICIPANT
            and type(p).checkpoint is Plugin.checkpoint]


def plugin_states(plugins: Mapping[str, Plugin], specs: Mapping[str, PluginSpec],
                  order: Iterable[str]) -> tuple[dict, dict, list[str]]:
    """``checkpoint()`` of every plugin, in order: (participants, observers, skipped observers).

    Raises
    ------
    CheckpointError
        Naming every participant without a checkpoint (nothing in the plugins is changed).
    """
    problems = unsupported(plugins, specs)
    parts: dict[str, Any] = {}
    obs: dict[str, Any] = {}
    skipped: list[str] = []
    for name in order:
        participant = specs[name].role == Role.PARTICIPANT
        if participant and type(plugins[name]).checkpoint is Plugin.checkpoint:
            continue
        try:
            state = plugins[name].checkpoint()
        except NotImplementedError as exc:
            if participant:
                problems.append(f"plugin '{name}' ({type(plugins[name]).__name__}): {exc}")
            else:
                skipped.append(name)
            continue
        (parts if participant else obs)[name] = state
    if problems:
        raise CheckpointError(problems, "this run cannot be checkpointed")
    return parts, obs, skipped


def restore_plugins(plugins: Mapping[str, Plugin], order: Iterable[str],
                    states: Mapping[str, Any]) -> None:
    """``restore()`` every plugin of ``order`` that has a state; a failure is a CheckpointError."""
    for name in order:
        if name in states:
            try:
                plugins[name].restore(states[name])
            except Exception as exc:
                raise CheckpointError([f"plugin '{name}': restore() raised "
                                       f"{type(exc).__name__}: {exc}"], "restore failed") from exc


def _comparable(config: Mapping[str, Any]) -> dict:
    out = {k: v for k, v in config.items() if k not in _NOT_COMPARED}
    if isinstance(out.get("run"), Mapping):
        out["run"] = {k: v for k, v in out["run"].items() if k not in _RUN_LENGTH}
    return out


def _config_diff(a: Any, b: Any, where: str = "") -> list[str]:
    """Key paths at which two JSON-like configs differ (values compared as JSON text)."""
    if isinstance(a, Mapping) and isinstance(b, Mapping):
        out = []
        for k in sorted(set(a) | set(b), key=str):
            path = f"{where}.{k}" if where else str(k)
            if k not in a or k not in b:
                out.append(path)
            else:
                out += _config_diff(a[k], b[k], path)
        return out
    same = json.dumps(a, sort_keys=True, default=str) == json.dumps(b, sort_keys=True, default=str)
    return [] if same else [where or "(top)"]
