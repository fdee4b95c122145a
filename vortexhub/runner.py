"""Scenario -> plugins -> bus -> run folder with ``summary.json``.

What a run does, in order::

    scenario = load_scenario(ref, overrides)          # every config problem at once (ConfigError)
    plugins  = [entry.cls(name, entry.config) ...]    # enabled plugins, scenario order
    bus      = Bus(plugins, dt_ns, steps, connections, periods, on_error, run_dir, config, case)
    bus.build()                                       # wiring problems at once (ConfigError)
    run_dir  = --out DIR, or runs/<name>-<UTC stamp>/ (created; a log file run.log inside)
    report   = bus.run(progress, before_finalize=...)
        before_finalize: figures = merge(plugin.summary() for every plugin)
                         plugin.attach_summary(summary) for plugins that have it (the logger)
    summary.json = {case, config, figures, steps, t_end_s, wall_s, status, reason, plugins, ...}

``figures`` is one flat dict: a key given by two plugins keeps the first plugin's value under the
bare key and the later one as ``<plugin>/<key>``. Values are made JSON-safe (numpy scalars to
numbers, arrays to lists, NaN and infinities to null). A ``KeyboardInterrupt`` still finalizes
every plugin and writes ``summary.json`` with status ``FAILED`` and reason ``interrupted``.
"""

from __future__ import annotations

import datetime as _dt
import json
import logging
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

import vortexhub
from vortexhub.core.bus import Bus, BusBuildError, Connection, Plugin, RunReport, Status
from vortexhub.core.config import ConfigError, ConfigProblem, Scenario, load_scenario

__all__ = ["RunResult", "build_bus", "check", "json_safe", "make_run_dir", "run", "run_scenario"]

Progress = Callable[[int, int, Mapping[str, np.ndarray]], None]


@dataclass
class RunResult:
    """What a run leaves: its folder, the bus report and the summary written."""

    run_dir: Path
    report: RunReport
    summary: dict

    @property
    def exit_code(self) -> int:
        """0 for OK, WARNING and TERMINATE; 1 for FAILED."""
        return 1 if self.report.status >= Status.FAILED else 0


def json_safe(value: Any) -> Any:
    """Convert numpy values, tuples and non-finite floats into strict-JSON values."""
    if isinstance(value, Mapping):
        return {str(k): json_safe(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [json_safe(v) for v in value]
    if isinstance(value, np.ndarray):
        return json_safe(value.tolist())
    if isinstance(value, np.generic):
        return json_safe(value.item())
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, Path):
        return str(value)
    if value is None or isinstance(value, bool | int | float | str):
        return value
    return str(value)


def make_run_dir(name: str, out: str | Path | None = None, root: str | Path = "runs",
                 now: _dt.datetime | None = None) -> Path:
    """Create and return the run folder: ``out``, or ``<root>/<name>-<UTC stamp>/``.

    A second run within the same second gets ``-2``, ``-3`` ... appended.
    """
    if out is not None:
        path = Path(out)
        path.mkdir(parents=True, exist_ok=True)
        return path
    now = now or _dt.datetime.now(_dt.UTC)
    stem = f"{name}-{now.strftime('%Y%m%dT%H%M%SZ')}"
    path = Path(root) / stem
    n = 1
    while True:
        try:
            path.mkdir(parents=True, exist_ok=False)
            return path
        except FileExistsError:
            n += 1
            path = Path(root) / f"{stem}-{n}"


def build_bus(scenario: Scenario, run_dir: Path | None = None) -> Bus:
    """Instantiate the scenario's plugins and build (wire and check) the bus.

    Raises
    ------
    ConfigError
        If a plugin cannot be created or the wiring is wrong (every problem at once).
    """
    plugins: list[Plugin] = []
    problems: list[ConfigProblem] = []
    for name, entry in scenario.plugins.items():
        try:
            plugins.append(entry.cls(name, entry.config))
        except Exception as exc:  # noqa: BLE001 - reported with the scenario's other problems
            problems.append(ConfigProblem(scenario.file, entry.key_path,
                                          f"cannot create plugin '{entry.use}': "
                                          f"{type(exc).__name__}: {exc}"))
    if problems:
        raise ConfigError(problems)
    connections = [Connection(c.source, c.to, c.delay, c.start) for c in scenario.connect]
    bus = Bus(plugins, scenario.run.dt_ns, scenario.run.n_steps, connections,
              periods={n: e.period for n, e in scenario.plugins.items() if e.period},
              on_error={n: e.on_error for n, e in scenario.plugins.items()},
              run_dir=run_dir, scenario=scenario.resolved(), case=scenario.case)
    try:
        bus.build()
    except BusBuildError as exc:
        raise ConfigError([ConfigProblem(scenario.file, "", p) for p in exc.problems]) from exc
    return bus


def check(ref: str | Path, overrides: Sequence[str] = ()) -> Scenario:
    """Validate a scenario and its wiring without running it; raise ``ConfigError`` if wrong."""
    scenario = load_scenario(ref, overrides)
    build_bus(scenario)
    return scenario


def _figures(bus: Bus) -> tuple[dict, dict[str, str]]:
    figures: dict[str, Any] = {}
    failures: dict[str, str] = {}
    for name, plugin in bus.plugins.items():
        try:
            found = plugin.summary() or {}
        except Exception as exc:  # noqa: BLE001 - one plugin's summary must not lose the run
            failures[name] = f"summary() failed: {type(exc).__name__}: {exc}"
            continue
        for key, value in dict(found).items():
            key = str(key)
            figures[key if key not in figures else f"{name}/{key}"] = json_safe(value)
    return figures, failures


def _summary(scenario: Scenario, report: RunReport, figures: dict, failures: dict,
             run_dir: Path, started: str) -> dict:
    plugins = {name: r.to_dict() for name, r in report.plugins.items()}
    for name, why in failures.items():
        plugins[name]["message"] = "; ".join(m for m in (plugins[name]["message"], why) if m)
    return json_safe({
        "case": scenario.case,
        "config": scenario.resolved(),
        "figures": figures,
        "steps": report.steps,
        "t_end_s": report.t_end_s,
        "wall_s": report.wall_s,
        "status": report.status.name,
        "reason": report.reason,
        "plugins": plugins,
        "errors": [str(e) for e in report.errors],
        "run_dir": str(run_dir.resolve()),
        "started_utc": started,
        "vortexhub_version": vortexhub.__version__,
    })


def run_scenario(scenario: Scenario, out: str | Path | None = None,
                 progress: Progress | None = None, runs_root: str | Path = "runs") -> RunResult:
    """Run a validated scenario and write its run folder.

    Parameters
    ----------
    scenario : Scenario
        From :func:`vortexhub.core.config.load_scenario`.
    out : path, optional
        Run folder (default ``<runs_root>/<name>-<UTC stamp>/``).
    progress : callable, optional
        ``progress(tick, t_ns, values)`` after every tick.
    runs_root : path
        Parent of the default run folders.

    Returns
    -------
    RunResult
    """
    started = _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")
    bus = build_bus(scenario)  # every problem is found before a folder is made
    run_dir = make_run_dir(scenario.name, out, runs_root)
    bus.run_dir = run_dir
    handler = logging.FileHandler(run_dir / "run.log", encoding="utf-8", delay=True)
    handler.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(name)s: %(message)s"))
    log = logging.getLogger("vortexhub")
    log.addHandler(handler)
    if log.level == logging.NOTSET or log.level > logging.INFO:
        log.setLevel(logging.INFO)
    collected: dict = {}

    def before_finalize(report: RunReport) -> None:
        figures, failures = _figures(bus)
        collected.update(figures=figures, failures=failures)
        summary = _summary(scenario, report, figures, failures, run_dir, started)
        for name, plugin in bus.plugins.items():
            attach = getattr(plugin, "attach_summary", None)
            if callable(attach):
                try:
                    attach(summary)
                except Exception as exc:  # noqa: BLE001
                    failures[name] = f"attach_summary() failed: {type(exc).__name__}: {exc}"

    try:
        report = bus.run(progress=progress, before_finalize=before_finalize)
        summary = _summary(scenario, report, collected.get("figures", {}),
                           collected.get("failures", {}), run_dir, started)
        text = json.dumps(summary, indent=2, allow_nan=False)
        (run_dir / "summary.json").write_text(text + "\n", encoding="utf-8")
    finally:
        log.removeHandler(handler)
        handler.close()
    return RunResult(run_dir, report, summary)


def run(ref: str | Path, overrides: Sequence[str] = (), out: str | Path | None = None,
        progress: Progress | None = None) -> RunResult:
    """Load, validate and run a scenario (the Python form of ``vortexhub run``)."""
    return run_scenario(load_scenario(ref, overrides), out, progress)
