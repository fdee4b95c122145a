"""One case as one task: ``vortexhub run`` in a child process of the dask worker.

Why a child process and not the worker itself: a case is then exactly what ``vortexhub run``
does (same entry point, same run folder, so "the figures equal single runs" holds by
construction); ``NUMBA_NUM_THREADS`` can be set per case (numba reads it once, when its
threading layer starts, so a long-lived worker could not change it); a case that crashes the
interpreter (a segfault in a native library, memory exhaustion) or hangs is contained and can
be stopped at ``timeout_s`` without losing the worker; and nothing of one run (numba's
compiled kernels aside, which come from the on-disk cache, JSBSim or FMU state, loggers) leaks
into the next. What it costs is the interpreter's start and the imports, about 1 s a case here,
small beside a VPM run.

The numba threads rule (:func:`local_plan`): ``workers x threads per case <= cores``, one case
at a time per worker (dask ``threads_per_worker=1``). By default there are as many workers as
cases, up to the cores, and each case gets ``cores // workers`` numba threads (2 cores, 5 cases:
2 workers of 1 thread; 16 cores, 5 cases: 5 workers of 3 threads). On an external cluster a case
gets ``--threads-per-case`` if given, else the worker's own ``NUMBA_NUM_THREADS`` if it was
started with one, else its machine's cores divided by the cases that worker runs at once (its
``--nthreads``), so ``dask worker --nworkers 1 --nthreads K`` on each machine is the natural
setup. ``OMP_NUM_THREADS``, ``OPENBLAS_NUM_THREADS`` and ``MKL_NUM_THREADS`` get the same count.

The run folder is written by the child, where the worker is: an external cluster needs the
study folder on a file system every worker and the client share (the usual cluster setup);
only the figures travel back through dask.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

__all__ = ["THREAD_VARS", "available_cores", "local_plan", "run_case", "worker_threads"]

THREAD_VARS = ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS",
               "MKL_NUM_THREADS")
LOG_FILE = "sweep.log"
_TAIL = 20  # lines of a failed run's stderr kept as its error


def available_cores() -> int:
    """The cores this process may run on (its CPU affinity), at least 1."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def local_plan(n_cases: int, cores: int | None = None, workers: int | None = None,
               threads: int | None = None) -> tuple[int, int]:
    """``(workers, numba threads per case)`` for a local cluster (the rule of the module doc).

    Parameters
    ----------
    n_cases : int
        Cases still to run.
    cores : int, optional
        Cores to use (default :func:`available_cores`).
    workers, threads : int, optional
        Fixed by the user; the other one then follows the rule.
    """
    cores = cores or available_cores()
    if workers is None:
        workers = max(1, min(max(n_cases, 1), cores // (threads or 1)))
    if threads is None:
        threads = max(1, cores // workers)
    return workers, threads


def worker_threads() -> int:
    """Numba threads for a case on this dask worker (external cluster; see the module doc)."""
    env = os.environ.get("NUMBA_NUM_THREADS", "")
    if env.isdigit() and int(env) > 0:
        return int(env)
    try:
        from distributed import get_worker

        per_worker = max(1, int(get_worker().state.nthreads))
    except (ImportError, ValueError, AttributeError):
        per_worker = 1
    return max(1, available_cores() // per_worker)


def _scalar_figures(figures: dict) -> dict[str, Any]:
    """The figures that fit a table cell: numbers, booleans, strings and nulls (NaN)."""
    return {k: v for k, v in figures.items() if v is None or isinstance(v, int | float | str)}


def _error_of(rc: int, stderr: str, summary: dict | None) -> str:
    """What went wrong, in a few lines: the run's errors, or the tail of its stderr."""
    if summary is not None and summary.get("status") == "FAILED":
        parts = [str(e) for e in summary.get("errors") or []]
        parts += [f"{n}: {p['status']} {p.get('message', '')}".strip()
                  for n, p in (summary.get("plugins") or {}).items()
                  if p.get("status") == "FAILED" and p.get("message")]
        if summary.get("reason"):
            parts.append(f"reason: {summary['reason']}")
        if parts:
            return "; ".join(dict.fromkeys(parts))
    lines = [ln for ln in stderr.strip().splitlines() if ln.strip()]
    tail = " | ".join(ln.strip() for ln in lines[-_TAIL:])
    return f"vortexhub run exited {rc}" + (f": {tail}" if tail else "")


def _write_log(run_dir: Path, cmd: list[str], threads: int, out: str, err: str) -> None:
    if not run_dir.is_dir():
        return
    text = (f"$ {' '.join(cmd)}\n# NUMBA_NUM_THREADS={threads} host={socket.gethostname()}\n"
            f"--- stdout\n{out}\n--- stderr\n{err}\n")
    (run_dir / LOG_FILE).write_text(text, encoding="utf-8")


def run_case(task: dict) -> dict:
    """Run one case (a dask task) and return its outcome; never raises for a failed run.

    Parameters
    ----------
    task : dict
        ``id``, ``scenario`` (a file path or a packaged name), ``overrides`` (list of
        ``KEY=VALUE``), ``run_dir`` (absolute; removed first if a previous attempt left it),
        ``timeout_s`` (or None) and ``threads`` (numba threads, or None: :func:`worker_threads`).

    Returns
    -------
    dict
        ``id``, ``status`` (``ok`` or ``failed``), ``run_status`` (summary.json's status, or
        ``""``), ``error``, ``figures`` (the scalar ones), ``run_wall_s`` (the run's own wall
        time [s]), ``wall_s`` (the child process's, start and imports included [s]),
        ``threads``, ``host`` and ``run_dir``.
    """
    run_dir = Path(task["run_dir"])
    threads = int(task.get("threads") or worker_threads())
    if run_dir.exists():  # what a failed or interrupted attempt left: the run starts afresh
        shutil.rmtree(run_dir)
    run_dir.parent.mkdir(parents=True, exist_ok=True)
    cmd = [sys.executable, "-m", "vortexhub.cli", "run", str(task["scenario"]),
           "--out", str(run_dir), "--quiet"]
    for text in task.get("overrides") or []:
        cmd += ["--set", text]
    env = {**os.environ, **{v: str(threads) for v in THREAD_VARS}}
    env.setdefault("PYTHONUNBUFFERED", "1")
    outcome: dict[str, Any] = {"id": task["id"], "status": "failed", "run_status": "",
                               "error": "", "figures": {}, "run_wall_s": None,
                               "threads": threads, "host": socket.gethostname(),
                               "run_dir": str(run_dir)}
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=env, cwd=run_dir.parent, start_new_session=True)
    try:
        out, err = proc.communicate(timeout=task.get("timeout_s"))
        timed_out = False
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)  # its own session: the run and anything it started
        out, err = proc.communicate()
        timed_out = True
    outcome["wall_s"] = time.perf_counter() - t0
    _write_log(run_dir, cmd, threads, out, err)
    summary = None
    path = run_dir / "summary.json"
    if path.is_file():
        try:
            summary = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            summary = None
    if summary is not None:
        outcome["run_status"] = str(summary.get("status", ""))
        outcome["figures"] = _scalar_figures(summary.get("figures") or {})
        outcome["run_wall_s"] = summary.get("wall_s")
    if timed_out:
        outcome["error"] = f"timed out after {task['timeout_s']:g} s (timeout_s); stopped"
    elif proc.returncode == 0 and summary is not None:
        outcome["status"] = "ok"
    else:
        outcome["error"] = _error_of(proc.returncode, err, summary)
    return outcome
