"""``remote``: an external solver in another process joins the bus over Zenoh.

The peer (any language; in Python :func:`vortexhub.remote.serve`) announces itself with the
liveliness token ``<key>/alive`` and answers requests on ``<key>/call``
(:mod:`vortexhub.plugins.remote.protocol`, ``docs/remote.md``). This plugin is its stand-in
on the bus:

    spec()        waits for the token (``startup_timeout_s``), asks the peer for its spec
                  (once; cached) and returns it, so the bus checks units, shapes and cycles of
                  a remote peer exactly as of a local plugin, before the run; with
                  ``config.spec`` (the spec declared in the scenario) it returns that one
                  without the peer, and ``setup`` refuses a peer that announces another
    initialize    ``initialize`` over the wire (the peer runs its setup and initialize)
    get_outputs   ``outputs`` with the inputs of t_k; a peer whose outputs are all
                  non-feedthrough answers them with the previous ``step`` instead
    do_step       ``step`` with the inputs of t_k (and the outputs of t_k+1 back, as above)
    summary, checkpoint/restore (when the peer's spec says it can), finalize: over the wire

Every call has a deadline (``deadline_s``). A missed deadline, a peer that is gone (its
liveliness token dropped or nothing answers), an error reply, or a reply that is malformed or
has missing, extra or wrongly shaped outputs raises :class:`RemoteCallError` naming the peer's
key, the operation and the tick; the bus turns it into ``PluginError`` and the run ends FAILED
with its log and summary written. After such a failure ``finalize`` does not wait for the peer
again. Credentials and TLS files come from the environment only
(:func:`vortexhub.adapters.zenoh.security_from_env`).
"""

from __future__ import annotations

import dataclasses
import threading
import uuid
import weakref
from typing import Literal

import numpy as np
from pydantic import Field, field_validator

from vortexhub.adapters.zenoh import (
    PeerGone,
    RemoteError,
    SessionConfig,
    ZenohError,
    ZenohTimeout,
    check_endpoint,
    check_key,
)
from vortexhub.adapters.zenoh_codec import PROTOCOL_VERSION
from vortexhub.core.bus import Plugin, PluginSpec, SetupContext, Status
from vortexhub.core.config.base import StrictModel
from vortexhub.plugins.remote.protocol import (
    ProtocolError,
    alive_key,
    call_key,
    check_values,
    describe_error,
    parse_reply,
    request,
    spec_differences,
    spec_from_json,
)

DEFAULT_ENDPOINT = "tcp/127.0.0.1:7447"


class RemoteConfig(StrictModel):
    """The ``config:`` block of a ``remote`` plugin (no credentials here: see the env vars).

    Attributes
    ----------
    key : str
        Key expression of the peer (``vortexhub/peers/gust``): it serves ``<key>/call``.
    deadline_s : float
        Deadline of every call [s].
    startup_timeout_s : float
        How long to wait for the peer to appear before the run [s].
    mode : {"peer", "client"}
        Zenoh mode of this side.
    connect : list of str
        Endpoints to connect to (the peer's listen endpoint; loopback by default).
    listen : list of str
        Endpoints to listen on (default: an ephemeral loopback port).
    spec : dict, optional
        The spec the peer must announce, in the protocol's JSON form (``protocol`` may be
        left out). Given, the bus is built from it without asking the peer (``vortexhub
        check`` needs no peer) and ``setup`` refuses a peer that announces another.
    """

    key: str
    deadline_s: float = Field(5.0, gt=0.0, le=3600.0)
    startup_timeout_s: float = Field(30.0, gt=0.0, le=3600.0)
    mode: Literal["peer", "client"] = "peer"
    connect: list[str] = Field(default_factory=lambda: [DEFAULT_ENDPOINT])
    listen: list[str] = Field(default_factory=list)
    spec: dict | None = None

    @field_validator("spec")
    @classmethod
    def _spec(cls, v: dict | None) -> dict | None:
        if v is not None:
            spec_from_json({"protocol": PROTOCOL_VERSION, **v})  # ProtocolError: a ValueError
        return v

    @field_validator("key")
    @classmethod
    def _key(cls, v: str) -> str:
        return check_key(v)

    @field_validator("connect", "listen")
    @classmethod
    def _endpoints(cls, v: list[str]) -> list[str]:
        return [check_endpoint(e) for e in v]


class RemoteCallError(RuntimeError):
    """A call to a remote peer failed: deadline, peer gone, error or malformed reply."""


class RemotePlugin(Plugin):
    """External solver over Zenoh: request/reply per tick with a deadline (docs/remote.md)."""

    Config = RemoteConfig

    def __init__(self, name: str, config=None):
        super().__init__(name, config)
        self._session = None
        self._alive = threading.Event()
        self._spec: PluginSpec | None = None
        self._can_checkpoint = False
        self._run = uuid.uuid4().hex[:16]
        self._broken = False
        self._t_ns = 0
        self._inputs: dict[str, np.ndarray] = {}
        self._next: tuple[int, dict] | None = None
        self._checked = False
        self.ctx: SetupContext | None = None

    # ------------------------------------------------------------------ wire
    @property
    def peer(self) -> str:
        """The peer's key."""
        return self.config.key

    def _connect(self) -> None:
        if self._session is not None:
            return
        from vortexhub.adapters.zenoh import open_session, security_from_env

        c = self.config
        self._session = open_session(SessionConfig(c.mode, c.listen, c.connect,
                                                   security_from_env()))
        # a bus that is built but never run (check, a wiring error) closes it when dropped
        weakref.finalize(self, self._session.close)
        self._session.watch(alive_key(c.key), self._alive)
        try:
            self._session.wait_alive(alive_key(c.key), self._alive, c.startup_timeout_s)
        except ZenohTimeout:
            self._close()
            raise RemoteCallError(
                f"peer '{c.key}' did not appear within startup_timeout_s = "
                f"{c.startup_timeout_s:g} s (no liveliness token {alive_key(c.key)} via "
                f"{', '.join(c.connect) or 'no connect endpoint'}): start the peer first") \
                from None

    def _call(self, op: str, tick: int, values=None, **header):
        """One request/reply; every failure is a RemoteCallError naming peer, op and tick."""
        where = f"peer '{self.peer}' in {op} at tick {tick}"
        if self._broken:
            raise RemoteCallError(f"{where}: not called, the peer failed earlier")
        if not self._alive.is_set():
            self._broken = True
            raise RemoteCallError(f"{where}: the peer is gone (liveliness token "
                                  f"{alive_key(self.peer)} dropped)")
        payload = request(op, self._run, values, tick=tick, **header)
        try:
            data = self._session.call(call_key(self.peer), payload, self.config.deadline_s)
        except ZenohTimeout:
            self._broken = True
            raise RemoteCallError(f"{where}: no reply within the deadline "
                                  f"deadline_s = {self.config.deadline_s:g} s") from None
        except PeerGone as exc:
            self._broken = True
            raise RemoteCallError(f"{where}: the peer is gone ({exc})") from None
        except RemoteError as exc:
            raise RemoteCallError(f"{where}: the peer failed: "
                                  f"{describe_error(exc.payload)}") from None
        except ZenohError as exc:
            self._broken = True
            raise RemoteCallError(f"{where}: {exc}") from None
        try:
            return parse_reply(data)
        except ProtocolError as exc:
            self._broken = True  # it speaks something else: do not wait for it again
            raise RemoteCallError(f"{where}: {exc}") from None

    def _outputs(self, msg, op: str, tick: int) -> dict[str, np.ndarray]:
        try:
            return check_values(msg.values, self._spec.outputs, "outputs")
        except ProtocolError as exc:
            self._broken = True
            raise RemoteCallError(f"peer '{self.peer}' in {op} at tick {tick}: malformed "
                                  f"reply: {exc}") from None

    def _tick(self, t_ns: int) -> int:
        return t_ns // self.ctx.dt_ns if self.ctx is not None else 0

    # ------------------------------------------------------------------ protocol
    def _announced(self) -> tuple[PluginSpec, bool]:
        """The peer's spec, asked over the wire (connects first)."""
        self._connect()
        msg = self._call("spec", -1)
        try:
            return spec_from_json(msg.header.get("spec"))
        except ProtocolError as exc:
            self._broken = True
            raise RemoteCallError(f"peer '{self.peer}': {exc}") from None

    def spec(self) -> PluginSpec:
        """The declared spec (``config.spec``), else the peer's, asked once and cached."""
        if self._spec is None:
            if self.config.spec is not None:
                self._spec, _ = spec_from_json({"protocol": PROTOCOL_VERSION,
                                                **self.config.spec})
            else:
                self._spec, self._can_checkpoint = self._announced()
                self._checked = True
            if not self._spec.doc:
                self._spec.doc = f"remote peer {self.peer}"
        return dataclasses.replace(self._spec, inputs=list(self._spec.inputs),
                                   outputs=list(self._spec.outputs))

    def setup(self, ctx: SetupContext) -> None:
        self.ctx = ctx
        self.spec()
        if not self._checked:  # a declared spec: the peer must announce the same
            announced, self._can_checkpoint = self._announced()
            diff = spec_differences(self._spec, announced)
            if diff:
                self._broken = True
                raise RemoteCallError(f"peer '{self.peer}' announced a spec that differs from "
                                      f"config.spec: {'; '.join(diff)}")
            self._checked = True

    def initialize(self, t_ns: int) -> None:
        c = self.ctx
        self._t_ns, self._next = int(t_ns), None
        self._call("initialize", -1, t_ns=int(t_ns), dt_ns=c.dt_ns, period=c.period,
                   steps=c.steps, case=c.case, connected=sorted(c.connected))

    def set_inputs(self, inputs) -> None:
        self._inputs = dict(inputs)

    def get_outputs(self):
        tick = self._tick(self._t_ns)
        if self._next is not None and self._next[0] == tick:
            return self._next[1]
        msg = self._call("outputs", tick, self._inputs, t_ns=self._t_ns)
        return self._outputs(msg, "outputs", tick)

    def do_step(self, t_ns: int, dt_ns: int) -> Status | None:
        tick = self._tick(t_ns)
        fused = not self._spec.any_feedthrough and bool(self._spec.outputs)
        msg = self._call("step", tick, self._inputs, t_ns=int(t_ns), dt_ns=int(dt_ns),
                         next_outputs=fused)
        status = msg.header.get("status", "OK")
        if status not in ("OK", "TERMINATE"):
            raise RemoteCallError(f"peer '{self.peer}' in step at tick {tick}: malformed "
                                  f"reply: status {status!r} (expected 'OK' or 'TERMINATE')")
        self._t_ns = int(t_ns) + int(dt_ns)
        self._next = (self._tick(self._t_ns), self._outputs(msg, "step", tick)) if fused \
            else None
        if status == "TERMINATE":
            self.message = str(msg.header.get("message") or f"peer '{self.peer}' terminated")
            return Status.TERMINATE
        return None

    def summary(self) -> dict[str, float]:
        if self._session is None or self._broken:
            return {}
        msg = self._call("summary", self._tick(self._t_ns))
        return {k: float(v) for k, v in msg.values.items()
                if not isinstance(v, str) and np.ndim(v) == 0 and np.isrealobj(v)}

    def checkpoint(self):
        if not self._can_checkpoint:
            raise NotImplementedError(f"peer '{self.peer}' does not support checkpoints "
                                      f"(its spec says checkpoint: false)")
        msg = self._call("checkpoint", self._tick(self._t_ns))
        state = msg.values.get("state")
        if not isinstance(state, np.ndarray) or state.dtype != np.uint8 or state.ndim != 1:
            raise RemoteCallError(f"peer '{self.peer}' in checkpoint: 'state' must be a 1-d "
                                  f"uint8 array")
        return {"state": state.tobytes(), "t_ns": self._t_ns, "next": self._next}

    def restore(self, state) -> None:
        if not self._can_checkpoint:
            raise NotImplementedError(f"peer '{self.peer}' does not support checkpoints")
        self._t_ns, self._next = int(state["t_ns"]), state["next"]
        self._call("restore", self._tick(self._t_ns),
                   {"state": np.frombuffer(state["state"], dtype=np.uint8)})

    def finalize(self, reason: str) -> None:
        try:
            if self._session is not None and not self._broken and self._alive.is_set() \
                    and self.ctx is not None:
                self._call("finalize", self._tick(self._t_ns), reason=str(reason))
        finally:
            self._close()

    def _close(self) -> None:
        if self._session is not None:
            self._session.close()
            self._session = None
