"""``vortexhub serve``: the scenario runner as a long-lived Zenoh service.

Queryables (``P`` = ``--prefix``, default ``vortexhub``); every request and reply is a message
of :mod:`vortexhub.adapters.zenoh_codec` (JSON header), failures are error replies with
``{"ok": false, "error", "message"}`` (``docs/remote.md``)::

    P/service/scenarios  -                                   -> scenarios: {name: description}
    P/service/validate   yaml, set (list of KEY=VALUE)       -> valid (bool), problems (list)
    P/service/start      yaml | scenario (packaged name),     -> run (id), token (the driver's)
                         set, paused (bool)
    P/service/control    run, token, action (step | pause |   -> state, tick
                         resume | stop), n (for step)
    P/service/status     run (or none: every run)            -> state, tick, t_s, steps, status
    P/service/summary    run                                 -> summary (summary.json), or an
                                                                error while it runs
    P/<run>/<signal>     published while a run runs: one value per message, header tick and
                         t_s, at most publish_hz times a second per run (values over
                         publish_max_bytes skipped)

Security by default: the session listens on ``tcp/127.0.0.1:7447`` only unless ``--listen``
names an endpoint; requests over ``max_request_bytes`` are refused; a scenario may use
installed plugins only and paths inside the allowed root (:mod:`vortexhub.serve_vet`);
``remote`` peers only with ``--allow-remote``; ``control`` needs the token that ``start``
returned, so one client drives a run; a malformed request gets an error reply and the service
keeps serving; credentials (environment, :func:`vortexhub.adapters.zenoh.security_from_env`)
are never logged. Runs execute in their own threads, at most ``max_runs`` at once.
"""

from __future__ import annotations

import logging
import secrets
import threading
import time
from pathlib import Path
from typing import Any

from vortexhub.adapters.zenoh import (
    RemoteError,
    SessionConfig,
    check_key,
    open_session,
    security_from_env,
)
from vortexhub.adapters.zenoh_codec import decode, encode
from vortexhub.core.config import ConfigError
from vortexhub.core.config.loader import configs_root, packaged_scenarios
from vortexhub.core.config.overrides import parse_override
from vortexhub.core.config.yamlio import load_yaml_file
from vortexhub.rundir import json_safe
from vortexhub.serve_vet import vet, vet_mapping

__all__ = ["Service", "ServiceError"]

log = logging.getLogger("vortexhub.serve")
OPS = ("scenarios", "validate", "start", "control", "status", "summary")


class ServiceError(ValueError):
    """A request the service refuses (sent back as an error reply)."""


def _error(exc: BaseException, op: str) -> RemoteError:
    head = {"ok": False, "op": op, "error": type(exc).__name__, "message": str(exc)}
    if isinstance(exc, ConfigError):
        head["problems"] = [str(p) for p in exc.problems]
    return RemoteError(str(exc), encode(head))


class Run:
    """One scenario run of the service, stepped in its own thread."""

    def __init__(self, run_id: str, sim: Any, paused: bool, publish, unpublish):
        self.id, self.sim, self.token = run_id, sim, secrets.token_hex(16)
        self.state = "paused" if paused else "running"
        self.pending = 0
        self.stop_requested = False
        self.summary: dict | None = None
        self.error = ""
        self.cond = threading.Condition()
        self._publish, self._unpublish = publish, unpublish
        self.thread = threading.Thread(target=self._loop, name=f"run-{run_id}", daemon=True)

    def _loop(self) -> None:
        sim = self.sim
        try:
            sim.start()
            while not sim.done:
                with self.cond:
                    while (self.state == "paused" and not self.pending
                           and not self.stop_requested):
                        self.cond.wait(0.5)
                    if self.stop_requested:
                        break
                    self.pending = max(self.pending - 1, 0)
                sim.step()
                self._publish(self, sim)
                with self.cond:
                    self.cond.notify_all()
        except Exception as exc:  # noqa: BLE001 - the run ends FAILED, the service goes on
            self.error = f"{type(exc).__name__}: {exc}"
            log.error("run %s: %s", self.id, self.error)
        finally:
            try:
                self.summary = json_safe(sim.finish().summary)
            except Exception as exc:  # noqa: BLE001
                self.error = self.error or f"{type(exc).__name__}: {exc}"
            self._unpublish(self)
            with self.cond:
                self.state = "finished"
                self.cond.notify_all()

    def status(self) -> dict:
        sim = self.sim
        worst = max((int(s) for s in sim.bus.status.values()), default=0)
        names = ("OK", "WARNING", "TERMINATE", "FAILED")
        return {"run": self.id, "state": self.state, "tick": sim.tick, "t_s": sim.t,
                "steps": sim.bus.steps, "status": (self.summary or {}).get("status",
                                                                         names[worst]),
                "error": self.error}


class Service:
    """The service (module docstring); :meth:`start` opens the session, :meth:`close` ends it.

    Parameters
    ----------
    listen : list of str
        Endpoints (default loopback ``tcp/127.0.0.1:7447``).
    prefix : str
        Key prefix of the queryables and the published signals.
    runs_root : path
        Folder of the run folders.
    allowed_root : path, optional
        Folder that includes and file paths of client scenarios must stay in (default: the
        packaged configs folder).
    publish_hz : float
        Most publications of a run's signals per second (0: none).
    publish_max_bytes : int
        Values larger than this are not published [bytes].
    max_request_bytes : int
        Largest request accepted [bytes].
    max_runs : int
        Most runs executing at once.
    allow_remote : bool
        Accept scenarios with ``remote`` peers.
    """

    def __init__(self, listen=("tcp/127.0.0.1:7447",), prefix: str = "vortexhub",
                 runs_root: str | Path = "runs", allowed_root: str | Path | None = None,
                 publish_hz: float = 10.0, publish_max_bytes: int = 1 << 20,
                 max_request_bytes: int = 1 << 20, max_runs: int = 2,
                 allow_remote: bool = False, connect=()):
        self.prefix = check_key(prefix)
        self.session_config = SessionConfig("peer", list(listen), list(connect),
                                            security_from_env())
        self.runs_root = Path(runs_root)
        self.root = Path(allowed_root or configs_root()).resolve()
        self.publish_hz, self.publish_max_bytes = publish_hz, publish_max_bytes
        self.max_request_bytes, self.max_runs = max_request_bytes, max_runs
        self.allow_remote = allow_remote
        self.runs: dict[str, Run] = {}
        self._lock = threading.Lock()
        self._count = 0
        self._session = None
        self._pubs: dict[str, dict[str, Any]] = {}
        self._last_pub: dict[str, float] = {}

    # ------------------------------------------------------------------ lifetime
    def start(self) -> Service:
        self._session = open_session(self.session_config)
        for op in OPS:
            self._session.serve(f"{self.prefix}/service/{op}", self._handler(op))
        self._session.token(f"{self.prefix}/service/alive")
        log.info("serving on %s (prefix %s)", ", ".join(self.session_config.listen),
                 self.prefix)
        return self

    def close(self) -> None:
        for run in list(self.runs.values()):
            with run.cond:
                run.stop_requested = True
                run.cond.notify_all()
        for run in list(self.runs.values()):
            run.thread.join(30)
        if self._session is not None:
            self._session.close()
            self._session = None

    def _handler(self, op: str):
        method = getattr(self, f"op_{op}")

        def handle(data: bytes) -> bytes:
            try:
                if len(data) > self.max_request_bytes:
                    raise ServiceError(f"request of {len(data):,} bytes; the service takes at "
                                       f"most {self.max_request_bytes:,}")
                try:
                    header = decode(data).header
                except ValueError as exc:
                    raise ServiceError(f"malformed request: {exc}") from None
                return encode({"ok": True, **json_safe(method(header))})
            except Exception as exc:  # noqa: BLE001 - every failure is an error reply
                log.warning("%s refused: %s: %s", op, type(exc).__name__, exc)
                raise _error(exc, op) from None

        return handle

    # ------------------------------------------------------------------ scenarios
    def _overrides(self, header: dict) -> list[str]:
        sets = header.get("set", [])
        if not isinstance(sets, list) or not all(isinstance(s, str) for s in sets):
            raise ServiceError("'set' must be a list of KEY=VALUE strings")
        problems = []
        for text in sets:
            try:
                path, value = parse_override(text)
            except (ValueError, TypeError) as exc:
                raise ServiceError(f"override {text!r}: {exc}") from None
            node: Any = value
            for part in reversed(path):
                node = {str(part): node}
            problems += vet_mapping(node, self.root, self.allow_remote) \
                if isinstance(node, dict) else []
        if problems:
            raise ConfigError(problems)
        return sets

    def _scenario(self, header: dict) -> dict:
        """The vetted scenario mapping of a request (``yaml`` text or packaged ``scenario``)."""
        if "scenario" in header:
            name = header["scenario"]
            files = packaged_scenarios()
            if not isinstance(name, str) or name not in files:
                raise ServiceError(f"no packaged scenario {name!r} (see scenarios)")
            data, problems = load_yaml_file(files[name], f"{name}.yaml")
            problems = problems or vet_mapping(data, self.root, self.allow_remote)
        elif isinstance(header.get("yaml"), str):
            data, problems = vet(header["yaml"], self.root, self.max_request_bytes,
                                 self.allow_remote)
        else:
            raise ServiceError("give 'yaml' (scenario text) or 'scenario' (a packaged name)")
        if problems:
            raise ConfigError(problems)
        return data

    def _simulation(self, header: dict):
        from vortexhub.simulation import Simulation

        data, sets = self._scenario(header), self._overrides(header)
        return Simulation(data, sets, runs_root=self.runs_root, base_dir=self.root)

    # ------------------------------------------------------------------ operations
    def op_scenarios(self, header: dict) -> dict:
        out = {}
        for name, path in packaged_scenarios().items():
            data, _ = load_yaml_file(path, path.name)
            out[name] = str((data or {}).get("description", "")) if isinstance(data, dict) \
                else ""
        return {"scenarios": out}

    def op_validate(self, header: dict) -> dict:
        try:
            sim = self._simulation(header)
        except ConfigError as exc:
            return {"valid": False, "problems": [str(p) for p in exc.problems]}
        del sim
        return {"valid": True, "problems": []}

    def op_start(self, header: dict) -> dict:
        with self._lock:
            active = sum(r.state != "finished" for r in self.runs.values())
            if active >= self.max_runs:
                raise ServiceError(f"{active} runs are executing (max_runs = {self.max_runs})")
        sim = self._simulation(header)
        with self._lock:
            self._count += 1
            stem = "".join(c if c.isalnum() or c in "_-" else "_"
                           for c in sim.scenario.name)[:40] or "run"
            run = Run(f"{stem}-{self._count:03d}", sim, bool(header.get("paused")),
                      self._publish, self._unpublish)
            self.runs[run.id] = run
        run.thread.start()
        log.info("run %s started (%s)", run.id, sim.scenario.case)
        return {"run": run.id, "token": run.token}

    def _run(self, header: dict) -> Run:
        run = self.runs.get(header.get("run")) if isinstance(header.get("run"), str) else None
        if run is None:
            raise ServiceError(f"no run {header.get('run')!r} (runs: {sorted(self.runs)})")
        return run

    def op_control(self, header: dict) -> dict:
        run = self._run(header)
        if not secrets.compare_digest(str(header.get("token", "")), run.token):
            raise ServiceError(f"run {run.id} is driven by another client (wrong token)")
        action = header.get("action")
        with run.cond:
            if run.state == "finished":
                raise ServiceError(f"run {run.id} has finished")
            if action == "step":
                n = header.get("n", 1)
                if not isinstance(n, int) or isinstance(n, bool) or not 1 <= n <= 10**9:
                    raise ServiceError("'n' must be an integer >= 1")
                run.state, run.pending = "paused", run.pending + n
            elif action == "pause":
                run.state, run.pending = "paused", 0
            elif action == "resume":
                run.state = "running"
            elif action == "stop":
                run.stop_requested = True
            else:
                raise ServiceError(f"action {action!r}: expected step, pause, resume or stop")
            run.cond.notify_all()
            return {"state": run.state, "tick": run.sim.tick}

    def op_status(self, header: dict) -> dict:
        if header.get("run") is None:
            return {"runs": {k: r.status() for k, r in self.runs.items()}}
        return self._run(header).status()

    def op_summary(self, header: dict) -> dict:
        run = self._run(header)
        if run.summary is None:
            raise ServiceError(f"run {run.id} is {run.state}; its summary comes at the end")
        return {"summary": run.summary}

    # ------------------------------------------------------------------ live signals
    def _publish(self, run: Run, sim: Any) -> None:
        if self.publish_hz <= 0 or self._session is None:
            return
        now = time.monotonic()
        if now - self._last_pub.get(run.id, -1e9) < 1.0 / self.publish_hz and not sim.done:
            return
        self._last_pub[run.id] = now
        head = {"tick": sim.tick - 1, "t_s": sim.t}
        pubs = self._pubs.setdefault(run.id, {})
        for name, value in sim.bus.values.items():
            if value.nbytes > self.publish_max_bytes:
                continue
            if name not in pubs:
                try:
                    pubs[name] = self._session.publisher(f"{self.prefix}/{run.id}/{name}")
                except Exception:  # noqa: BLE001 - a signal name Zenoh refuses is not published
                    pubs[name] = None
            if pubs[name] is not None:
                try:
                    pubs[name].put(encode(head, {name: value}))
                except Exception as exc:  # noqa: BLE001 - publishing never stops a run
                    log.debug("publish %s: %s", name, exc)

    def _unpublish(self, run: Run) -> None:
        """Undeclare the publishers of a finished run."""
        for pub in self._pubs.pop(run.id, {}).values():
            if pub is not None and self._session is not None:
                self._session.drop(pub)

