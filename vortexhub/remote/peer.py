"""Serve a bus plugin to a remote bus: the Python side of the remote-peer protocol.

A peer is an ordinary :class:`~vortexhub.core.bus.Plugin` (``spec``, ``setup``,
``initialize``, ``set_inputs``, ``get_outputs``, ``do_step``, ``summary``, ``finalize`` and
optionally ``checkpoint``/``restore``) run in its own process; :func:`serve` answers the
requests of a ``remote`` plugin on ``<key>/call`` and holds the liveliness token
``<key>/alive`` (protocol: :mod:`vortexhub.plugins.remote.protocol`, ``docs/remote.md``).

One run at a time: ``initialize`` from another run is refused while a run is active, unless
that run sent nothing for ``idle_takeover_s`` seconds (its bus died without ``finalize``).
Checkpoint states are pickled by this process and signed (HMAC-SHA256) with
``VORTEXHUB_REMOTE_STATE_KEY`` (else a key made at start): ``restore`` unpickles only a state
that carries a valid signature, so a state this peer (or one sharing the key) did not make is
refused without being read.
"""

from __future__ import annotations

import hashlib
import hmac
import logging
import os
import pickle
import signal
import threading
import time
from collections.abc import Sequence
from typing import Any

import numpy as np

from vortexhub.adapters.zenoh import RemoteError, SessionConfig, open_session, security_from_env
from vortexhub.adapters.zenoh_codec import decode, encode
from vortexhub.core.bus import Plugin, SetupContext, Status, Terminate
from vortexhub.plugins.remote.protocol import (
    alive_key,
    call_key,
    check_values,
    error_reply,
    spec_to_json,
)

__all__ = ["PeerServer", "serve"]

log = logging.getLogger("vortexhub.remote")


class PeerServer:
    """Answers one ``remote`` plugin's requests for ``plugin`` (see the module docstring).

    Parameters
    ----------
    plugin : Plugin
        The model; its ``spec()`` is what the bus sees.
    key : str
        Key expression the scenario names (``config.key`` of its ``remote`` plugin).
    session : SessionConfig, optional
        Default: peer mode listening on ``tcp/127.0.0.1:7447``; security from the environment.
    idle_takeover_s : float
        A run silent this long [s] may be replaced by another run's ``initialize``.
    """

    def __init__(self, plugin: Plugin, key: str, session: SessionConfig | None = None,
                 idle_takeover_s: float = 60.0):
        self.plugin = plugin
        self.key = key
        self.session_config = session or SessionConfig(listen=["tcp/127.0.0.1:7447"],
                                                       security=security_from_env())
        self.idle_takeover_s = idle_takeover_s
        self.spec = plugin.spec()
        self.can_checkpoint = type(plugin).checkpoint is not Plugin.checkpoint
        self._spec_json = spec_to_json(self.spec, self.can_checkpoint)
        env_key = os.environ.get("VORTEXHUB_REMOTE_STATE_KEY")
        self._state_key = env_key.encode() if env_key else os.urandom(32)
        self._run: str | None = None
        self._last = 0.0
        self._session = None
        self.calls = 0

    # ------------------------------------------------------------------ dispatch
    def handle(self, data: bytes) -> bytes:
        """One request's bytes -> the reply's bytes; failures raise RemoteError (error reply)."""
        op = ""
        try:
            msg = decode(data)
            op = str(msg.header.get("op", ""))
            run = str(msg.header.get("run", ""))
            header, values = self._dispatch(op, run, msg.header, msg.values)
            self.calls += 1
            return encode({"ok": True, **header}, values)
        except Exception as exc:  # noqa: BLE001 - every failure is an error reply
            log.warning("peer %s: %s failed: %s: %s", self.key, op or "request",
                        type(exc).__name__, exc)
            raise RemoteError(str(exc), error_reply(exc, op)) from None

    def _dispatch(self, op: str, run: str, h: dict, values: dict) -> tuple[dict, dict]:
        p = self.plugin
        if op == "spec":
            return {"spec": self._spec_json}, {}
        if op == "initialize":
            now = time.monotonic()
            if self._run not in (None, run) and now - self._last < self.idle_takeover_s:
                raise RuntimeError(f"peer {self.key} is busy with run {self._run}")
            self._run, self._last = run, now
            sigs = {s.name: s for s in self.spec.inputs + self.spec.outputs}
            ctx = SetupContext(int(h["dt_ns"]), int(h["steps"]), None, sigs,
                               logging.getLogger(f"vortexhub.remote.{self.key}"),
                               str(h.get("case", "")), int(h.get("period", self.spec.period)),
                               connected=frozenset(h.get("connected", [])))
            p.setup(ctx)
            p.initialize(int(h["t_ns"]))
            return {}, {}
        if run != self._run or self._run is None:
            raise RuntimeError(f"run {run!r} is not initialized on peer {self.key} "
                               f"(active: {self._run})")
        self._last = time.monotonic()
        if op == "outputs":
            p.set_inputs(check_values(values, self.spec.inputs, "inputs"))
            return {}, self._outputs()
        if op == "step":
            p.set_inputs(check_values(values, self.spec.inputs, "inputs"))
            status, message = "OK", ""
            try:
                st = p.do_step(int(h["t_ns"]), int(h["dt_ns"]))
                if st is not None and Status(st) >= Status.TERMINATE:
                    status, message = "TERMINATE", p.message
            except Terminate as exc:
                status, message = "TERMINATE", str(exc)
            outs = self._outputs() if h.get("next_outputs") else {}
            return {"status": status, "message": message}, outs
        if op == "summary":
            return {}, {k: float(v) for k, v in p.summary().items()
                        if isinstance(v, int | float | np.number) and not isinstance(v, bool)}
        if op == "checkpoint":
            blob = pickle.dumps(p.checkpoint(), protocol=pickle.HIGHEST_PROTOCOL)
            signed = hmac.new(self._state_key, blob, hashlib.sha256).digest() + blob
            return {}, {"state": np.frombuffer(signed, dtype=np.uint8)}
        if op == "restore":
            signed = np.asarray(values["state"], dtype=np.uint8).tobytes()
            mac, blob = signed[:32], signed[32:]
            if not hmac.compare_digest(mac, hmac.new(self._state_key, blob,
                                                     hashlib.sha256).digest()):
                raise ValueError("checkpoint state not signed by this peer's state key "
                                 "(set VORTEXHUB_REMOTE_STATE_KEY to restore across restarts)")
            p.restore(pickle.loads(blob))  # noqa: S301 - signed by this peer
            return {}, {}
        if op == "finalize":
            self._run = None
            p.finalize(str(h.get("reason", "")))
            return {}, {}
        raise ValueError(f"unknown operation {op!r}")

    def _outputs(self) -> dict[str, np.ndarray]:
        return check_values(dict(self.plugin.get_outputs()), self.spec.outputs, "outputs")

    # ------------------------------------------------------------------ lifetime
    def start(self) -> PeerServer:
        """Open the session, answer on ``<key>/call``, declare ``<key>/alive``."""
        self._session = open_session(self.session_config)
        self._session.serve(call_key(self.key), self.handle)
        self._session.token(alive_key(self.key))
        log.info("peer %s serving (%s)", self.key, ", ".join(self.session_config.listen))
        return self

    def close(self) -> None:
        """Drop the token and close the session (a bus still running sees the peer gone)."""
        if self._session is not None:
            self._session.close()
            self._session = None

    def serve_forever(self, stop: threading.Event | None = None) -> None:
        """Serve until ``stop`` is set, or SIGINT/SIGTERM (main thread), then close."""
        stop = stop or threading.Event()
        if threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGINT, signal.SIGTERM):
                signal.signal(sig, lambda *_: stop.set())
        try:
            while not stop.wait(0.2):
                pass
        finally:
            self.close()


def serve(plugin: Plugin, key: str, *, listen: Sequence[str] = ("tcp/127.0.0.1:7447",),
          connect: Sequence[str] = (), mode: str = "peer",
          stop: threading.Event | None = None, ready: Any = None) -> None:
    """Serve ``plugin`` at ``key`` until ``stop`` is set or the process is signalled.

    Parameters
    ----------
    plugin : Plugin
        The model (same protocol as a local plugin).
    key : str
        The key its scenario's ``remote`` plugin names.
    listen, connect : sequence of str
        Zenoh endpoints (loopback by default).
    mode : {"peer", "client"}
        Zenoh mode.
    stop : threading.Event, optional
        Set it to stop serving.
    ready : callable, optional
        Called with no argument once the peer is serving (e.g. to print a line a test waits
        for).
    """
    server = PeerServer(plugin, key, SessionConfig(mode, list(listen), list(connect),
                                                   security_from_env())).start()
    if ready is not None:
        ready()
    server.serve_forever(stop)
