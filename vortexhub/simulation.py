"""A scenario run from Python, step by step: the same bus and run folder as ``vortexhub run``.

```python
import vortexhub

sim = vortexhub.Simulation("swept_wing", ["run.steps=20"])   # every config problem at once
sim.run_until(0.02)                      # compute every tick up to t = 0.02 s
print(sim.t, sim["aero/CL"])             # time of the latest outputs [s], a signal's value
result = sim.finish()                    # summary.json, run.mcap closed; a RunResult
```

What a run does, in order::

    scenario = load_scenario(source, overrides)        # ConfigError: every problem at once
    bus      = build_bus(scenario)                     # plugins created, wiring and resources
                                                       #   checked (ConfigError), no folder yet
    start:   run folder (out, or runs/<name>-<UTC stamp>/), run.log, bus.start()
             [restart: bus.restore(load_checkpoint(file))]
    step:    bus.step() per base tick (outputs at t_k, observers, do_step to t_k+1)
             [every checkpoint_every ticks: checkpoint.pkl in the run folder]
    finish:  summary() of every plugin -> figures; on_summary(summary) of every plugin;
             finalize every plugin (reverse order); summary.json

A ``KeyboardInterrupt`` during :meth:`Simulation.run` still finalizes every plugin and writes
``summary.json`` with status ``FAILED`` and reason ``interrupted``; SIGTERM (``kill``,
``timeout``, batch schedulers) does the same with reason ``terminated by SIGTERM`` (exit code
143). With ``checkpoint_every``, the first SIGINT/SIGTERM lets the tick in progress complete
(up to :data:`STOP_GRACE_S` of wall time) and writes a final ``checkpoint.pkl`` of the next
tick before stopping, so ``vortexhub resume`` continues from the last completed tick; a second
signal, or a call still running after the grace, stops at once as without checkpoints (the
checkpoint on disk is then the latest periodic one). Whatever the signal lands in (setup, a
first numba compile, an FMU call, a step), the run ends with the signal's reason and exit code:
the bus is interrupted before the handler raises, so an exception swallowed on the way (Python
code run as a ctypes callback: llvmlite's object cache, an FMU's logger) still stops the run
after the call, and one that a library turns into its own error is recorded without becoming
the run's reason. A signal during :meth:`finish` (the run's end already decided) changes
nothing: finalize, ``summary.json`` and the cleanup complete. ``run.log`` exists from the
start. A plugin call past its deadline ends the run FAILED naming plugin, method and tick; one
stuck in native code past the deadline and the grace gets a FAILED ``summary.json`` and a
closed log from the watchdog, which then ends the process (exit 1; 143 if a SIGTERM came
first). A write failure (disk full, permissions) ends the run FAILED; ``summary.json`` is
written through a temporary file and a rename, never truncated. The CLI's ``vortexhub run``
is ``Simulation(...).run(progress)``.
"""

from __future__ import annotations

import datetime as _dt
import logging
import os
import signal
import threading
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from vortexhub.core.bus import Bus, BusBuildError, Connection, Plugin, RunReport, Signal, Status
from vortexhub.core.bus.checkpoint import load_checkpoint, save_checkpoint
from vortexhub.core.bus.isolate import ProcessPlugin
from vortexhub.core.config import ConfigError, ConfigProblem, Scenario, load_scenario
from vortexhub.core.config.warnings import scenario_warnings
from vortexhub.core.signals import RUN_CONFIG
from vortexhub.rundir import (
    RunLog,
    RunResult,
    check_out_dir,
    collect_figures,
    make_run_dir,
    remove_scratch,
    summary_of,
    write_summary,
)

__all__ = ["CHECKPOINT_FILE", "STOP_GRACE_S", "Simulation", "build_bus"]

Progress = Callable[[int, int, Mapping[str, np.ndarray]], None]
CHECKPOINT_FILE = "checkpoint.pkl"
SIGTERM_REASON = "terminated by SIGTERM"
STOP_GRACE_S = 5.0
"""[s] wall time a signalled run with checkpoints waits for the tick in progress to complete
(then a final checkpoint); past it the signal is delivered again and stops the call."""


class _Terminated(BaseException):  # noqa: N818 - like KeyboardInterrupt, not an Exception
    """Raised by the SIGTERM handler: unwinds the tick loop as Ctrl-C does."""


def _in_the_jit_compiler(frame) -> bool:
    """Whether ``frame`` (where a signal landed) or a caller of it is in llvmlite or numba's
    compiler (``numba.core``): a numba compile or cache load, whose LLVM callbacks (ctypes)
    must not be unwound by an exception (ctypes swallows it, and LLVM goes on with what the
    callback did not return: the likely way a SIGTERM'd CI run once ended in a segfault,
    -11, instead of 143)."""
    while frame is not None:
        top, _, rest = frame.f_globals.get("__name__", "").partition(".")
        if top == "llvmlite" or (top == "numba" and rest.partition(".")[0] == "core"):
            return True
        frame = frame.f_back
    return False


def build_bus(scenario: Scenario, run_dir: Path | None = None) -> Bus:
    """Instantiate the scenario's plugins and build (wire and check) the bus.

    Raises
    ------
    ConfigError
        If a plugin cannot be created, the wiring is wrong or a required resource has no
        provider (every problem at once).
    """
    plugins: list[Plugin] = []
    problems: list[ConfigProblem] = []
    for name, entry in scenario.plugins.items():
        try:
            plugins.append(ProcessPlugin(name, entry.cls, entry.config, entry.deadline_s,
                                         entry.memory_gb)
                           if entry.isolate == "process" else entry.cls(name, entry.config))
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
              run_dir=run_dir, case=scenario.case,
              resources={RUN_CONFIG.name: scenario.resolved()},
              deadlines={n: None if e.isolate == "process" else e.deadline_s  # its own
                         for n, e in scenario.plugins.items()},
              nonfinite={n: e.nonfinite for n, e in scenario.plugins.items()})
    try:
        bus.build()
    except BusBuildError as exc:
        raise ConfigError([ConfigProblem(scenario.file, _key_of(scenario, p), p)
                           for p in exc.problems]) from exc
    return bus


def _key_of(scenario: Scenario, problem: str) -> str:
    """The scenario key of the plugin a wiring problem starts with (``plugin 'fdm' ...``)."""
    for name, entry in scenario.plugins.items():
        if problem.startswith(f"plugin '{name}'"):
            return entry.key_path
    return ""


class Simulation:
    """One run of a scenario, driven from Python.

    Parameters
    ----------
    source : str, pathlib.Path, Mapping or Scenario
        A scenario file, a packaged scenario's name, a mapping with a scenario file's keys, or
        a scenario from :func:`vortexhub.load_scenario`.
    overrides : sequence of str
        ``KEY=VALUE`` overrides (``run.steps=20``), as ``--set`` on the command line.
    out : path, optional
        Run folder (default ``<runs_root>/<name>-<UTC stamp>/``), made at :meth:`start`.
    runs_root : path
        Parent of the default run folders.
    base_dir : path, optional
        For a mapping: the folder its relative file names resolve against.
    checkpoint_every : int, optional
        Write ``checkpoint.pkl`` in the run folder every this many ticks (replaced each time).
    restart : path, optional
        A checkpoint file of the same scenario: the run continues from its tick.
    force : bool
        Write into ``out`` even when it is not empty (refused otherwise, before anything runs).

    Raises
    ------
    ConfigError
        Every problem of the scenario, its plugins' configs and its wiring, before anything
        runs (the same report as ``vortexhub check``).
    """

    def __init__(self, source: str | Path | Mapping | Scenario, overrides: Sequence[str] = (),
                 *, out: str | Path | None = None, runs_root: str | Path = "runs",
                 base_dir: str | Path | None = None, checkpoint_every: int | None = None,
                 restart: str | Path | None = None, force: bool = False):
        if isinstance(source, Scenario):
            if overrides:
                raise ValueError("overrides apply when loading; pass the file or mapping")
            self.scenario = source
        else:
            self.scenario = load_scenario(source, overrides, base_dir=base_dir)
        if checkpoint_every is not None and checkpoint_every < 1:
            raise ValueError(f"checkpoint_every must be >= 1 (got {checkpoint_every})")
        self._restart_state = None
        if restart is not None:  # read and checked before anything is made
            self._restart_state = load_checkpoint(restart, config=self.scenario.resolved())
        self.bus = build_bus(self.scenario)
        if checkpoint_every is not None or restart is not None:
            cannot = self.bus.checkpoint_problems()
            if cannot:
                raise ConfigError([ConfigProblem(self.scenario.file, "checkpoints", p)
                                   for p in cannot])
        if out is not None:
            check_out_dir(out, force)  # refused now, before anything is set up
        self.out, self.runs_root, self.force = out, runs_root, force
        self.checkpoint_every = checkpoint_every
        self.run_dir: Path | None = None
        self.result: RunResult | None = None
        self._log: RunLog | None = None
        self._wall0 = 0.0
        self._started = ""
        self._stop_asked: str | None = None  # a signal's reason, while the tick completes
        self._grace: threading.Timer | None = None
        self._finishing = False  # in finish(): signals change nothing any more

    # ------------------------------------------------------------------ clock and values
    @property
    def dt(self) -> float:
        """Base time step [s]."""
        return self.bus.dt_ns / 1e9

    @property
    def tick(self) -> int:
        """The next tick to compute (0 before the first step)."""
        return self.bus.tick

    @property
    def t(self) -> float | None:
        """Time of the latest computed outputs, :attr:`values` [s]; None before the first."""
        return None if self.bus.tick == 0 else (self.bus.tick - 1) * self.dt

    @property
    def t_end(self) -> float:
        """Time of the last tick of the run [s]."""
        return self.bus.steps * self.dt

    @property
    def done(self) -> bool:
        """Whether the run has ended (last tick computed, or a plugin stopped it)."""
        return self.bus.done

    @property
    def signals(self) -> dict[str, Signal]:
        """Every signal on the bus, by name (unit, shape, frame, doc)."""
        return self.bus.signals

    @property
    def values(self) -> Mapping[str, np.ndarray]:
        """Every signal's value at :attr:`t` (read-only arrays)."""
        return dict(self.bus.values)

    def __getitem__(self, name: str) -> np.ndarray:
        """The value of signal ``name`` at :attr:`t`."""
        if name not in self.bus.signals:
            known = ", ".join(sorted(self.bus.signals)[:12])
            raise KeyError(f"no signal '{name}' on this bus (some of them: {known}, ...)")
        return self.bus.values[name]

    # ------------------------------------------------------------------ running
    def start(self) -> Path:
        """Make the run folder and set up every plugin (done by the first step if needed)."""
        if self.run_dir is not None:
            return self.run_dir
        self._wall0 = time.perf_counter()
        self._started = _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")
        self.run_dir = make_run_dir(self.scenario.name, self.out, self.runs_root,
                                    force=self.force)
        self.bus.run_dir = self.run_dir
        remove_scratch(self.run_dir)  # what a killed run left here (--force)
        self._log = RunLog(self.run_dir)
        logging.getLogger("vortexhub").info("run started: case %s, %d steps of %g s, plugins "
                                            "%s", self.scenario.case, self.bus.steps, self.dt,
                                            ", ".join(self.bus.plugins))
        self.bus.watchdog.on_stuck = self._stuck
        for line in scenario_warnings(self.scenario):
            logging.getLogger("vortexhub").warning("%s", line)
        self.bus.start()
        if self._restart_state is not None and not self.bus.done:
            self.bus.restore(self._restart_state)
        return self.run_dir

    def step(self, n: int = 1) -> float | None:
        """Compute ``n`` base ticks (fewer if the run ends); return :attr:`t` [s]."""
        self._check_open()
        self.start()
        for _ in range(n):
            if self.bus.done:
                break
            self.bus.step()
            if self._stop_asked is not None:
                self._final_checkpoint()
            elif self.checkpoint_every and self.bus.tick % self.checkpoint_every == 0 \
                    and not self.bus.done:
                self.save_checkpoint()
        return self.t

    def run_until(self, t_s: float) -> float | None:
        """Compute every tick up to time ``t_s`` [s] (within half a step); return :attr:`t`."""
        self._check_open()
        self.start()
        last = int(np.floor(t_s / self.dt + 0.5))
        while not self.bus.done and self.bus.tick <= last:
            self.step()
        return self.t

    def run(self, progress: Progress | None = None) -> RunResult:
        """Run to the end and :meth:`finish`; ``progress(tick, t_ns, values)`` after each tick."""
        self._check_open()
        try:
            self._catch_signals()
            self.start()
            while not self.bus.done:
                self.step()
                if progress is not None:
                    k = self.bus.tick - 1
                    progress(k, k * self.bus.dt_ns, self.bus.values)
        except KeyboardInterrupt:  # Ctrl-C: still summarise and finalize, report FAILED
            self._interrupted_in("interrupted")
        except _Terminated:  # SIGTERM: the same, with its own reason (exit code 143)
            self._interrupted_in(SIGTERM_REASON)
        return self.finish()

    def _interrupted_in(self, reason: str) -> None:
        """Stop the run (the handler named the plugin whose call was running)."""
        self.bus.watchdog.disarm()  # an exception that landed in disarm() left the call armed
        if self.bus.interrupted is None:  # a KeyboardInterrupt not from the handler
            self.bus.interrupt(reason)

    def _catch_signals(self) -> None:
        """SIGINT and SIGTERM until :meth:`finish` is done. Each interrupts the bus first (the
        run stops after the call in progress, with the signal's reason, whatever happens to
        the exception below); inside a participant's call it then raises
        (``KeyboardInterrupt``, :class:`_Terminated`: a hung plugin is stopped there), unless
        the call is in numba's compiler or llvmlite (:func:`_in_the_jit_compiler`: the run
        stops when that call returns; a second signal there raises); anywhere
        else (the logger writing a chunk, the bus between calls) the run stops after the tick,
        so that no file is left torn. Once the run has ended (completed, failed) or
        :meth:`finish` has begun, a signal changes nothing."""
        if threading.current_thread() is not threading.main_thread():
            return

        deferred: list[int] = []  # the signal not raised in numba's compiler, if one was

        def handler(signum, frame):
            reason = SIGTERM_REASON if signum == signal.SIGTERM else "interrupted"
            if self._finishing or (self.bus.done and self.bus.interrupted is None):
                return  # the run's end is decided: finish() completes undisturbed
            if self.checkpoint_every and self._stop_asked is None and not self.bus.done:
                self._stop_asked = reason  # let the tick complete: a final checkpoint
                self._arm_grace(signum)
                return
            self.bus.interrupt(reason)  # before the raise, which may never arrive
            where = self.bus.watchdog.current()
            if where is not None and self.bus.specs[where[0]].role.value == "participant":
                plugin, method, tick = where
                self.bus.messages[plugin] = f"{reason} while in {method} at tick {tick}"
                if _in_the_jit_compiler(frame) and not deferred:
                    deferred.append(signum)  # a second signal there raises (a user insists)
                    return  # the run stops after this call (the bus is interrupted)
                raise _Terminated() if signum == signal.SIGTERM else KeyboardInterrupt()

        self._old_handlers = {s: signal.signal(s, handler)
                              for s in (signal.SIGINT, signal.SIGTERM)}

    def _arm_grace(self, signum: int) -> None:
        """Deliver ``signum`` again after :data:`STOP_GRACE_S` if the run is still going (a
        call that does not return: the handler then stops it as without checkpoints)."""
        def again() -> None:
            if self._old_handlers is not None and self.result is None:
                os.kill(os.getpid(), signum)

        self._grace = threading.Timer(STOP_GRACE_S, again)
        self._grace.daemon = True
        self._grace.start()

    def _final_checkpoint(self) -> None:
        """After a signal: the tick completed, so checkpoint the next one and stop the run."""
        if self._grace is not None:
            self._grace.cancel()
        if self.bus.done:  # the run ended with this tick anyway, or the grace ran out
            if self.bus.interrupted is None and self.bus.status and \
                    max(self.bus.status.values()) >= Status.FAILED:
                self.bus.interrupt(self._stop_asked)  # failed after the signal: still its end
            return
        log = logging.getLogger("vortexhub")
        try:
            path = self.save_checkpoint()
            log.warning("%s: stopped after tick %d; final checkpoint %s (vortexhub resume "
                        "%s continues from tick %d)", self._stop_asked, self.bus.tick - 1,
                        path, self.run_dir, self.bus.tick)
        except Exception as exc:  # noqa: BLE001 - the stop matters more; the old file stays
            log.error("%s: final checkpoint not written: %s: %s", self._stop_asked,
                      type(exc).__name__, exc)
        self.bus.interrupt(self._stop_asked)

    def _restore_signals(self) -> None:
        if self._grace is not None:
            self._grace.cancel()
        for s, old in (getattr(self, "_old_handlers", None) or {}).items():
            signal.signal(s, old)
        self._old_handlers = None

    def _stuck(self, plugin: str, method: str, tick: int, seconds: float) -> None:
        """The watchdog's last resort (a native hang): FAILED summary, log closed, exit 1."""
        reason = (f"failed: plugin '{plugin}' did not return from {method} at tick {tick} "
                  f"within {seconds:g} s (deadline and grace; a hang in native code)")
        logging.getLogger("vortexhub").error("%s", reason)
        bus = self.bus
        bus.status[plugin], bus.messages[plugin] = Status.FAILED, reason[len("failed: "):]
        signalled = bus.interrupted  # a signal came first: the run's end stays its own
        reason = signalled or reason
        bus.interrupt(reason)
        report = bus._report(time.perf_counter() - self._wall0, reason)
        figures, failures = collect_figures(bus)
        summary = summary_of(self.scenario, report, figures, failures, self.run_dir,
                             self._started)
        for name, p in bus.plugins.items():  # the observers (the log) are not running now
            if bus.specs[name].role.value == "observer" and name in bus._set_up:
                try:
                    p.on_summary(summary)
                    p.finalize(reason)
                except Exception:  # noqa: BLE001, S110 - the summary matters more
                    pass
        try:
            write_summary(self.run_dir, summary)
        finally:
            if self._log is not None:
                self._log.close()
            remove_scratch(self.run_dir)  # no participant is finalized: unzipped FMUs too
            os._exit(143 if reason == SIGTERM_REASON else 1)

    def save_checkpoint(self, path: str | Path | None = None) -> Path:
        """Write the run's state between ticks (default ``<run folder>/checkpoint.pkl``)."""
        self._check_open()
        self.start()
        path = Path(path) if path is not None else self.run_dir / CHECKPOINT_FILE
        return save_checkpoint(path, self.bus.checkpoint(), config=self.scenario.resolved())

    def finish(self) -> RunResult:
        """End the run: figures, ``on_summary``, finalize every plugin, ``summary.json``."""
        if self.result is not None:
            return self.result
        self._finishing = True
        self.start()
        if not self.bus.done:
            self.bus.stop(f"finished by the caller after tick {self.bus.tick - 1}")
        collected: dict[str, Any] = {"figures": {}, "failures": {}}

        def before_finalize(report: RunReport) -> None:
            figures, failures = collect_figures(self.bus)
            collected.update(figures=figures, failures=failures)
            summary = summary_of(self.scenario, report, figures, failures, self.run_dir,
                                 self._started)
            for name, plugin in self.bus.plugins.items():
                try:
                    plugin.on_summary(summary)
                except Exception as exc:  # noqa: BLE001 - one hook must not lose the run
                    failures[name] = f"on_summary() failed: {type(exc).__name__}: {exc}"

        try:
            report = self.bus.close(self._wall0, before_finalize)
            summary = summary_of(self.scenario, report, collected["figures"],
                                 collected["failures"], self.run_dir, self._started)
            try:
                write_summary(self.run_dir, summary)
            except OSError as exc:  # disk full, permissions: said, and the run is FAILED
                why = (f"summary.json not written in {self.run_dir}: "
                       f"{exc.strerror or exc}")
                logging.getLogger("vortexhub").error("%s", why)
                report.status = Status.FAILED
                summary.update(status="FAILED", errors=[*summary["errors"], why])
        finally:
            self._restore_signals()
            remove_scratch(self.run_dir)
            self._log.close()
        self.result = RunResult(self.run_dir, report, summary)
        return self.result

    def __enter__(self) -> Simulation:
        return self

    def __exit__(self, *exc_info) -> None:
        if self.result is None and self.run_dir is not None:
            self.finish()

    def _check_open(self) -> None:
        if self.result is not None:
            raise RuntimeError("this simulation has finished; make a new Simulation")
