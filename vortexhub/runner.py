"""Scenario -> plugins -> bus -> run folder with ``summary.json``: the functions behind the CLI.

``run`` and ``run_scenario`` are :class:`vortexhub.simulation.Simulation` run to the end;
``check`` is what ``vortexhub check`` does (load and build, nothing run, no folder made). The
run folder and ``summary.json`` are described in :mod:`vortexhub.rundir`.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from pathlib import Path

import numpy as np

from vortexhub.core.config import Scenario, load_scenario
from vortexhub.rundir import RunResult, json_safe, make_run_dir
from vortexhub.simulation import Simulation, build_bus

__all__ = ["RunResult", "build_bus", "check", "json_safe", "make_run_dir", "run", "run_scenario"]

Progress = Callable[[int, int, Mapping[str, np.ndarray]], None]


def check(source: str | Path | Mapping, overrides: Sequence[str] = (), *,
          base_dir: str | Path | None = None) -> Scenario:
    """Validate a scenario and its wiring without running it; raise ``ConfigError`` if wrong.

    Parameters
    ----------
    source : str, pathlib.Path or Mapping
        A scenario file, a packaged scenario's name, or a mapping with a scenario's keys.
    overrides : sequence of str
        ``KEY=VALUE`` overrides.
    base_dir : path, optional
        For a mapping: the folder its relative file names resolve against.
    """
    scenario = load_scenario(source, overrides, base_dir=base_dir)
    build_bus(scenario)
    return scenario


def run_scenario(scenario: Scenario, out: str | Path | None = None,
                 progress: Progress | None = None, runs_root: str | Path = "runs", *,
                 checkpoint_every: int | None = None,
                 restart: str | Path | None = None, force: bool = False) -> RunResult:
    """Run a validated scenario and write its run folder.

    Parameters
    ----------
    scenario : Scenario
        From :func:`vortexhub.load_scenario`.
    out : path, optional
        Run folder (default ``<runs_root>/<name>-<UTC stamp>/``).
    progress : callable, optional
        ``progress(tick, t_ns, values)`` after every tick.
    runs_root : path
        Parent of the default run folders.
    checkpoint_every : int, optional
        Write ``checkpoint.pkl`` in the run folder every this many ticks.
    restart : path, optional
        Continue from this checkpoint file (of the same scenario).
    force : bool
        Write into a non-empty ``out`` (refused otherwise).

    Returns
    -------
    RunResult
    """
    sim = Simulation(scenario, out=out, runs_root=runs_root,
                     checkpoint_every=checkpoint_every, restart=restart, force=force)
    return sim.run(progress)


def run(source: str | Path | Mapping, overrides: Sequence[str] = (),
        out: str | Path | None = None, progress: Progress | None = None, *,
        base_dir: str | Path | None = None, force: bool = False) -> RunResult:
    """Load, validate and run a scenario (the Python form of ``vortexhub run``).

    ``source``, ``overrides`` and ``base_dir`` are those of :func:`check`; ``out``,
    ``progress`` and ``force`` those of :func:`run_scenario`. Raises ``ConfigError`` with
    every problem of the scenario at once, before anything runs.
    """
    return run_scenario(load_scenario(source, overrides, base_dir=base_dir), out, progress,
                        force=force)
