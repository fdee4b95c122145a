"""Run a study on dask.distributed: a local cluster by default, or an existing scheduler.

What :func:`sweep` does, in order::

    study = load_study(file)                 # ConfigError: every problem, file and key
    cases = expand(study)                    # deterministic ids, keys
    folder = studies/<name>/                 # or out; results.json of a previous sweep read
    to run = cases not finished with the same key (all with rerun=True)
    check each: load_scenario(scenario, overrides); a case whose values are refused is
             recorded failed with the problems (all refused: ConfigError, nothing run)
    cluster: LocalCluster(127.0.0.1, workers x 1 thread, numba threads per case: execute.py)
             or Client(tcp://host:port) / Client(scheduler_file=...)
    submit one task per case (vortexhub run in a child process of the worker)
    as each ends: record it, rewrite results.json/.csv/.parquet atomically
             (the folder is locked meanwhile: .sweep.lock holds the pid)
    plots/<figure>_vs_<parameter>.png; the local cluster is closed

A task that raises (its worker died, say) is recorded failed with the exception and the
others go on; so is a case whose run fails or whose wanted figures are missing.
"""

from __future__ import annotations

import datetime as _dt
import logging
import os
import time
import uuid
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from vortexhub.core.config import ConfigError, ConfigProblem, load_scenario
from vortexhub.study.cases import Case, expand
from vortexhub.study.execute import local_plan, run_case
from vortexhub.study.plots import plot_study, reference_points
from vortexhub.study.results import load_record, write_all
from vortexhub.study.schema import Study, load_study, resolve_scenario

__all__ = ["SweepReport", "sweep"]

#: seconds to wait for an external scheduler to answer
CONNECT_TIMEOUT_S = 30


@dataclass
class SweepReport:
    """What a sweep did: the study folder, the table rows and which cases ran.

    ``ran``: the cases that finished this time; ``failed``: those that failed this time;
    ``skipped``: those that had finished before; ``where``: the cluster (empty if nothing ran).
    """

    folder: Path
    study: Study
    rows: list[dict[str, Any]]
    ran: list[str] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)
    failed: list[str] = field(default_factory=list)
    plots: list[Path] = field(default_factory=list)
    wall_s: float = 0.0
    where: str = ""

    @property
    def ok(self) -> bool:
        """Whether every case of the study has finished (status ``ok``)."""
        return all(r["status"] == "ok" for r in self.rows)


def _now() -> str:
    return _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")


def _precheck(scenario: str, cases: list[Case]) -> dict[str, ConfigError]:
    """``{case id: error}`` of the cases whose scenario and overrides are refused."""
    refused = {}
    for case in cases:
        try:
            load_scenario(scenario, case.overrides)
        except ConfigError as exc:
            refused[case.id] = exc
    return refused


LOCK = ".sweep.lock"


def _lock(folder: Path) -> Path:
    """Take the study folder for this process (``.sweep.lock`` holds its pid).

    Raises
    ------
    ConfigError
        If another live process holds it (two sweeps would run the same cases twice).
    """
    path = folder / LOCK
    for _ in range(2):
        try:
            fd = os.open(path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
        except FileExistsError:
            try:
                pid = int(path.read_text().strip() or 0)
            except (OSError, ValueError):
                pid = 0
            if pid and pid != os.getpid() and _alive(pid):
                raise ConfigError([ConfigProblem(str(folder), "", f"another sweep (pid {pid}) "
                                                 f"is running this study folder; wait for it "
                                                 f"or stop it (its lock: {path})")]) from None
            path.unlink(missing_ok=True)  # left by a process that has ended
            continue
        with os.fdopen(fd, "w") as fh:
            fh.write(f"{os.getpid()}\n")
        return path
    raise ConfigError([ConfigProblem(str(folder), "", f"cannot take the lock {path}")])


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _connect(scheduler: str | None, scheduler_file: str | Path | None, n_cases: int,
             workers: int | None, threads: int | None):
    """``(client, cluster or None, threads per case or None, description)``."""
    from distributed import Client, LocalCluster

    if scheduler or scheduler_file:
        if scheduler_file:
            client = Client(scheduler_file=str(scheduler_file), timeout=CONNECT_TIMEOUT_S)
        else:
            client = Client(scheduler, timeout=CONNECT_TIMEOUT_S)
        n = len(client.scheduler_info().get("workers", {}))
        return client, None, threads, f"{scheduler or scheduler_file} ({n} workers)"
    n_workers, per_case = local_plan(n_cases, workers=workers, threads=threads)
    env = {v: str(per_case) for v in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS")}
    cluster = LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True,
                           host="127.0.0.1", dashboard_address=None, scheduler_port=0,
                           # no dashboard; the scheduler's HTTP routes (health, metrics) on a
                           # free loopback port instead of 8787
                           scheduler_kwargs={"dashboard_address": "127.0.0.1:0"},
                           silence_logs=logging.ERROR, env=env)
    client = Client(cluster)
    return client, cluster, per_case, (f"local cluster on 127.0.0.1: {n_workers} workers x "
                                       f"{per_case} numba threads")


def _outcome_of_future(future, case: Case) -> dict[str, Any]:
    try:
        return future.result()
    except Exception as exc:  # noqa: BLE001 - a lost worker fails one case, not the study
        return {"id": case.id, "status": "failed", "run_status": "", "figures": {},
                "error": f"the task failed: {type(exc).__name__}: {exc}"}


def _check_figures(study: Study, outcome: dict[str, Any]) -> None:
    if outcome["status"] != "ok" or study.figures is None:
        return
    have = outcome.get("figures") or {}
    missing = [f for f in study.figures if f not in have]
    if missing:
        outcome["status"] = "failed"
        outcome["error"] = (f"figures {missing} are not in summary.json (it has: "
                            f"{', '.join(sorted(have)) or 'none'})")


def sweep(study: str | Path | Study, *, out: str | Path | None = None,
          root: str | Path = "studies", scheduler: str | None = None,
          scheduler_file: str | Path | None = None, workers: int | None = None,
          threads: int | None = None, client=None, rerun: bool = False,
          on_start: Callable[[int, int, str], None] | None = None,
          on_case: Callable[[Case, dict], None] | None = None) -> SweepReport:
    """Run (or finish) a study; see the module doc.

    Parameters
    ----------
    study : str, pathlib.Path or Study
        A study file, a packaged study's name, or a loaded study.
    out : path, optional
        The study folder (default ``<root>/<name>/``).
    root : path
        Parent of the default study folder.
    scheduler : str, optional
        Address of a running dask scheduler (``tcp://127.0.0.1:8786``).
    scheduler_file : path, optional
        A dask scheduler file (``dask scheduler --scheduler-file``).
    workers, threads : int, optional
        Local cluster: workers, and numba threads per case (the rule of
        :mod:`vortexhub.study.execute` fills in the other). ``threads`` also applies to an
        external cluster.
    client : distributed.Client, optional
        Use this client (and its cluster) instead of making one; it is not closed.
    rerun : bool
        Run every case again, finished or not.
    on_start : callable, optional
        ``on_start(cases to run, cases already finished, where)`` before the first task.
    on_case : callable, optional
        ``on_case(case, outcome)`` as each case ends (also for a case refused at the check).

    Returns
    -------
    SweepReport

    Raises
    ------
    ConfigError
        If the study file is wrong, or every case to run is refused by the scenario check.
    """
    t0 = time.perf_counter()
    study = study if isinstance(study, Study) else load_study(study)
    cases = expand(study)
    scenario = resolve_scenario(study)
    if isinstance(scenario, Exception):  # pragma: no cover - load_study checked it
        raise ConfigError([scenario])
    folder = Path(out) if out is not None else Path(root) / study.folder_name
    made_folder = not folder.exists()
    folder.mkdir(parents=True, exist_ok=True)
    lock = _lock(folder)
    try:
        record = load_record(folder)
        done = {c.id for c in cases if not rerun and record.get(c.id, {}).get("status") == "ok"
                and record[c.id].get("key") == c.key}
        todo = [c for c in cases if c.id not in done]
        refused = _precheck(scenario, todo)
        if todo and len(refused) == len(todo):  # a study mistake, not a case's: nothing run
            raise refused[todo[0].id]
        return _sweep_in(folder, study, cases, scenario, record, done, todo, refused, t0,
                         client=client, scheduler=scheduler, scheduler_file=scheduler_file,
                         workers=workers, threads=threads, on_start=on_start, on_case=on_case)
    finally:
        lock.unlink(missing_ok=True)
        if made_folder and not any(folder.iterdir()):
            folder.rmdir()


def _sweep_in(folder: Path, study: Study, cases: list[Case], scenario: str,
              record: dict[str, dict], done: set[str], todo: list[Case],
              refused: dict[str, ConfigError], t0: float, *, client, scheduler, scheduler_file,
              workers, threads, on_start, on_case) -> SweepReport:
    """The part of :func:`sweep` that runs with the study folder locked."""
    if study.path is not None:
        (folder / "study.yaml").write_text(study.path.read_text(encoding="utf-8"),
                                           encoding="utf-8")
    reference = reference_points(study)
    report = SweepReport(folder.resolve(), study, [], skipped=sorted(done, key=_order(cases)))

    def finish(case: Case, outcome: dict[str, Any]) -> None:
        _check_figures(study, outcome)
        record[case.id] = {**outcome, "key": case.key, "params": case.params,
                           "finished_utc": _now()}
        report.rows = write_all(folder, study, cases, record, reference)
        (report.ran if outcome["status"] == "ok" else report.failed).append(case.id)
        if on_case is not None:
            on_case(case, outcome)

    runnable = [c for c in todo if c.id not in refused]
    report.rows = write_all(folder, study, cases, record, reference)
    own = False  # a client (and local cluster) made here is closed here
    cluster = None
    if runnable:
        if client is None:
            own = True
            client, cluster, per_case, report.where = _connect(scheduler, scheduler_file,
                                                               len(runnable), workers, threads)
        else:
            per_case, report.where = threads, f"client {client.scheduler.address}"
    if on_start is not None:
        on_start(len(todo), len(done), report.where)
    for case in todo:
        if case.id in refused:
            finish(case, {"id": case.id, "status": "failed", "run_status": "", "figures": {},
                          "error": "refused by the scenario check: " + "; ".join(
                              str(p) for p in refused[case.id].problems)})
    try:
        if runnable:
            _run_all(client, runnable, study, scenario, folder, per_case, finish)
    finally:
        if own:
            client.close()
            if cluster is not None:
                cluster.close()
    figures = [k for k in (report.rows[0] if report.rows else {})
               if k not in ("case_id", "repeat", *study.parameters) and not k.endswith(
                   ("_ref", "_err")) and k not in _BOOKKEEPING]
    report.plots = plot_study(folder, study, report.rows, figures)
    report.wall_s = time.perf_counter() - t0
    return report


_BOOKKEEPING = ("status", "run_status", "error", "wall_s", "run_wall_s", "threads", "host",
                "run_dir", "case_key")


def _order(cases: list[Case]):
    index = {c.id: c.index for c in cases}
    return lambda cid: index.get(cid, 0)


def _run_all(client, cases: list[Case], study: Study, scenario: str, folder: Path,
             threads: int | None, finish: Callable[[Case, dict], None]) -> None:
    """Submit one task per case and record each as it ends (first come, first recorded)."""
    from distributed import as_completed

    tag = uuid.uuid4().hex[:8]
    futures = {}
    for case in cases:
        task = {"id": case.id, "scenario": scenario, "overrides": case.overrides,
                "run_dir": str((folder / case.id).resolve()), "timeout_s": study.timeout_s,
                "threads": threads}
        future = client.submit(run_case, task, key=f"vortexhub-{study.folder_name}-{case.id}"
                                                   f"-{tag}", pure=False, retries=0)
        futures[future] = case
    try:
        for future in as_completed(list(futures)):
            finish(futures[future], _outcome_of_future(future, futures[future]))
    except BaseException:
        client.cancel(list(futures))
        raise
