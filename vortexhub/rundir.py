"""The run folder: its name, its log file, and the ``summary.json`` written at the end.

``summary.json`` holds ``case``, ``config`` (the resolved scenario), ``figures`` (one flat dict
merged from every plugin's ``summary()``), ``steps``, ``t_end_s``, ``wall_s``, ``status``,
``reason``, ``plugins`` (status and message of each), ``errors``, ``run_dir``, ``started_utc``
and ``vortexhub_version``. A figure key given by two plugins keeps the first plugin's value
under the bare key and the later one as ``<plugin>/<key>``. Values are made JSON-safe (numpy
scalars to numbers, arrays to lists, NaN and infinities to null). ``.tmp/`` is the run's
scratch folder (unzipped FMUs, an isolated plugin's temporary files), removed when the run
ends; what a killed run left there stays inside its folder until ``vortexhub resume`` (or a
``--force`` run into the folder) removes it.
"""

from __future__ import annotations

import datetime as _dt
import json
import logging
import math
import os
import shutil
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

import vortexhub
from vortexhub.core.bus import Bus, RunReport, Status
from vortexhub.core.bus.plugin import SCRATCH_DIR
from vortexhub.core.config import ConfigError, ConfigProblem, Scenario

__all__ = ["RunResult", "RunLog", "check_out_dir", "collect_figures", "json_safe", "make_run_dir",
           "remove_scratch", "summary_of", "write_summary"]


@dataclass
class RunResult:
    """What a run leaves: its folder, the bus report and the summary written."""

    run_dir: Path
    report: RunReport
    summary: dict

    @property
    def exit_code(self) -> int:
        """0 for OK, WARNING and TERMINATE; 1 for FAILED; 143 (128 + 15) after SIGTERM."""
        if self.report.reason == "terminated by SIGTERM":
            return 143
        return 1 if self.report.status >= Status.FAILED else 0

    @property
    def status(self) -> str:
        """``OK``, ``WARNING``, ``TERMINATE`` or ``FAILED``."""
        return self.summary["status"]

    @property
    def figures(self) -> dict:
        """The case's figures (``summary["figures"]``)."""
        return self.summary["figures"]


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


def _folder_problem(path: Path, why: str, label: str = "--out") -> ConfigError:
    return ConfigError([ConfigProblem(label, "", f"{path}: {why}")])


def check_out_dir(out: str | Path, force: bool = False) -> None:
    """Refuse ``out`` as a run folder (``ConfigError``) if it is a file, or a folder that holds
    anything and ``force`` is false; nothing is created (``vortexhub run`` asks before its
    progress bar starts)."""
    path = Path(out)
    if path.exists() and not path.is_dir():
        raise _folder_problem(path, "is a file, not a folder")
    if path.is_dir() and not force and any(path.iterdir()):
        raise _folder_problem(path, "is not empty (an old run's files would mix with this "
                                    "run's); give a new folder, or --force to write into it "
                                    "anyway")
    if force and (path / "run.mcap").exists():  # the logger would refuse it: no run unlogged
        raise _folder_problem(path, "holds an old run's log run.mcap, which no run overwrites "
                                    "(not even with --force); remove it or give a new folder")
    parent = path.absolute()
    while not parent.exists() and parent != parent.parent:
        parent = parent.parent
    if parent.is_dir() and not os.access(parent, os.W_OK | os.X_OK):
        raise _folder_problem(path, f"cannot be written: {parent} is read-only or not "
                                    "writable by this user")
    if parent.exists() and not parent.is_dir():
        raise _folder_problem(path, f"cannot be created: {parent} is a file, not a folder")


def remove_scratch(run_dir: str | Path | None) -> None:
    """Remove the run folder's scratch folder ``.tmp/`` (``core.bus.plugin.scratch_dir``: the
    unzipped FMUs, an isolated plugin's temporary files), if there is one; errors ignored."""
    if run_dir is not None:
        shutil.rmtree(Path(run_dir) / SCRATCH_DIR, ignore_errors=True)


def make_run_dir(name: str, out: str | Path | None = None, root: str | Path = "runs",
                 now: _dt.datetime | None = None, *, force: bool = False) -> Path:
    """Create and return the run folder: ``out``, or ``<root>/<name>-<UTC stamp>/``.

    A second run within the same second gets ``-2``, ``-3`` ... appended. ``out`` may be a new
    or an empty folder; a folder that holds anything (an old run's files) is refused unless
    ``force`` (then files of the same names are overwritten, except the MCAP log, which never
    overwrites a file: a folder holding ``run.mcap`` is refused even with ``force``, so that no
    run goes unlogged).

    Raises
    ------
    ConfigError
        If ``out`` is a file, a non-empty folder without ``force``, or cannot be created
        (one problem for ``--out``).
    """
    if out is not None:
        path = Path(out)
        check_out_dir(path, force)
        try:
            path.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise _folder_problem(path, f"cannot create the run folder: "
                                        f"{exc.strerror or exc}") from None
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
        except OSError as exc:
            raise _folder_problem(path, f"cannot create the run folder: "
                                        f"{exc.strerror or exc}", "run folder") from None


class RunLog:
    """``run.log`` in the run folder: warnings and errors of the plugins while it is open."""

    def __init__(self, run_dir: Path):
        self.handler = logging.FileHandler(run_dir / "run.log", encoding="utf-8")
        self.handler.setFormatter(
            logging.Formatter("%(asctime)s %(levelname)s %(name)s: %(message)s"))
        self.log = logging.getLogger("vortexhub")
        self.log.addHandler(self.handler)
        if self.log.level == logging.NOTSET or self.log.level > logging.INFO:
            self.log.setLevel(logging.INFO)

    def close(self) -> None:
        """Detach and close the file handler (idempotent)."""
        if self.handler is not None:
            self.log.removeHandler(self.handler)
            self.handler.close()
            self.handler = None


def collect_figures(bus: Bus) -> tuple[dict, dict[str, str]]:
    """Every plugin's ``summary()`` merged into one dict; failures by plugin name."""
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


def summary_of(scenario: Scenario, report: RunReport, figures: dict, failures: dict,
               run_dir: Path, started: str) -> dict:
    """The contents of ``summary.json`` (JSON-safe)."""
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


def write_summary(run_dir: Path, summary: dict) -> Path:
    """Write ``summary.json`` (strict JSON, indented) atomically and return its path.

    The text goes to ``summary.json.tmp`` first and replaces ``summary.json`` in one rename, so
    a failure while writing (disk full) never leaves a truncated summary.
    """
    path = run_dir / "summary.json"
    tmp = path.with_name(path.name + ".tmp")
    text = json.dumps(summary, indent=2, allow_nan=False) + "\n"
    try:
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return path
