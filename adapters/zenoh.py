"""Zenoh, thinly: a session from a config, request/reply with a deadline, liveliness, pub/sub.

This is the one place that imports ``zenoh`` (eclipse-zenoh 1.x, imported lazily by
:func:`open_session`). It knows nothing of the bus; the remote plugin
(``plugins/remote``), the peer SDK (``vortexhub.remote``) and ``vortexhub serve`` use it.
Values go through the binary encoding of :mod:`vortexhub.adapters.zenoh_codec`.

Sessions (:class:`SessionConfig`): ``mode`` peer or client, ``listen`` and ``connect``
endpoint lists. Nothing listens beyond loopback unless an endpoint says so: the default
``listen`` is ``tcp/127.0.0.1:0`` (an ephemeral loopback port) and multicast scouting is off,
so a session only meets the endpoints it is told about. Credentials and TLS files come from
the environment, never from a scenario (:func:`security_from_env`)::

    VORTEXHUB_ZENOH_USER, VORTEXHUB_ZENOH_PASSWORD    user/password authentication
    VORTEXHUB_ZENOH_PASSWORD_FILE                      file holding the password (one line)
    VORTEXHUB_ZENOH_USERS_FILE                         listening side: "user:password" lines
    VORTEXHUB_ZENOH_TLS_ROOT_CA                        CA certificate (PEM) for tls/ endpoints
    VORTEXHUB_ZENOH_TLS_CERT, VORTEXHUB_ZENOH_TLS_KEY  own certificate and key (mutual TLS)

Errors: every ``zenoh.ZError`` and every failure of a call surfaces as a :class:`ZenohError`
subclass: :class:`ZenohConfigError` (bad endpoint, unreadable file), :class:`ZenohTimeout`
(no reply within the deadline), :class:`PeerGone` (the liveliness token went away during a
call), :class:`RemoteError` (the other side answered with an error reply), and
:class:`~vortexhub.adapters.zenoh_codec.DecodeError` for malformed bytes.
"""

from __future__ import annotations

import os
import re
import threading
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

__all__ = ["LOOPBACK_LISTEN", "PeerGone", "RemoteError", "Session", "SessionConfig",
           "ZenohConfigError", "ZenohError", "ZenohTimeout", "check_endpoint", "check_key",
           "open_session", "security_from_env"]

LOOPBACK_LISTEN = "tcp/127.0.0.1:0"
_ENDPOINT = re.compile(r"^(tcp|udp|tls|quic|ws)/(\[[0-9a-fA-F:.]+\]|[A-Za-z0-9.\-]+):(\d{1,5})"
                       r"(#[A-Za-z0-9_=;.\-]*)?$")
_KEY_CHUNK = re.compile(r"^[A-Za-z0-9_.\-]+$")


class ZenohError(RuntimeError):
    """A Zenoh operation failed (the base of this module's errors)."""


class ZenohConfigError(ZenohError, ValueError):
    """A session config that cannot be used: endpoint, key or security file."""


class ZenohTimeout(ZenohError, TimeoutError):
    """No reply within the deadline."""


class PeerGone(ZenohError):
    """The other side's liveliness token disappeared (the process died or closed)."""


class RemoteError(ZenohError):
    """The other side answered with an error reply; ``payload`` holds its bytes."""

    def __init__(self, message: str, payload: bytes = b""):
        super().__init__(message)
        self.payload = payload


def check_endpoint(endpoint: str) -> str:
    """An endpoint ``proto/host:port`` as Zenoh takes it, or :class:`ZenohConfigError`."""
    if not isinstance(endpoint, str) or not _ENDPOINT.match(endpoint):
        raise ZenohConfigError(f"endpoint {endpoint!r}: expected proto/host:port with proto "
                               f"tcp|udp|tls|quic|ws, e.g. tcp/127.0.0.1:7447")
    port = int(endpoint.rsplit(":", 1)[1].split("#")[0])
    if port > 65535:
        raise ZenohConfigError(f"endpoint {endpoint!r}: port {port} > 65535")
    return endpoint


def check_key(key: str) -> str:
    """A concrete key expression (``a/b/c``, no wildcards), or :class:`ZenohConfigError`."""
    chunks = key.split("/") if isinstance(key, str) else [""]
    if not all(_KEY_CHUNK.match(c) for c in chunks):
        raise ZenohConfigError(f"key {key!r}: expected chunks of letters, digits, '_', '-', '.' "
                               f"separated by '/' (no wildcards, no leading or trailing '/')")
    return key


def security_from_env(environ: Mapping[str, str] | None = None) -> dict[str, Any]:
    """Zenoh ``transport`` settings from the environment (module docstring); ``{}`` if none.

    Raises
    ------
    ZenohConfigError
        If a named file does not exist or a user comes without a password.
    """
    env = os.environ if environ is None else environ
    out: dict[str, Any] = {}

    def path(var: str) -> str:
        p = Path(env[var]).expanduser()
        if not p.is_file():
            raise ZenohConfigError(f"{var}: no file {p}")
        return str(p)

    usrpwd: dict[str, str] = {}
    if env.get("VORTEXHUB_ZENOH_USER"):
        usrpwd["user"] = env["VORTEXHUB_ZENOH_USER"]
        if env.get("VORTEXHUB_ZENOH_PASSWORD_FILE"):
            usrpwd["password"] = Path(path("VORTEXHUB_ZENOH_PASSWORD_FILE")).read_text().strip()
        elif env.get("VORTEXHUB_ZENOH_PASSWORD"):
            usrpwd["password"] = env["VORTEXHUB_ZENOH_PASSWORD"]
        else:
            raise ZenohConfigError("VORTEXHUB_ZENOH_USER is set without VORTEXHUB_ZENOH_PASSWORD"
                                   " or VORTEXHUB_ZENOH_PASSWORD_FILE")
    if env.get("VORTEXHUB_ZENOH_USERS_FILE"):
        usrpwd["dictionary_file"] = path("VORTEXHUB_ZENOH_USERS_FILE")
    if usrpwd:
        out["auth"] = {"usrpwd": usrpwd}
    tls: dict[str, Any] = {}
    if env.get("VORTEXHUB_ZENOH_TLS_ROOT_CA"):
        tls["root_ca_certificate"] = path("VORTEXHUB_ZENOH_TLS_ROOT_CA")
    if env.get("VORTEXHUB_ZENOH_TLS_CERT") or env.get("VORTEXHUB_ZENOH_TLS_KEY"):
        cert, key = path("VORTEXHUB_ZENOH_TLS_CERT"), path("VORTEXHUB_ZENOH_TLS_KEY")
        tls.update(listen_certificate=cert, listen_private_key=key, connect_certificate=cert,
                   connect_private_key=key, enable_mtls=True)
    if tls:
        out["link"] = {"tls": tls}
    return out


@dataclass
class SessionConfig:
    """How to open a session.

    Parameters
    ----------
    mode : {"peer", "client"}
        Zenoh mode: a peer talks to the peers it connects to or that connect to it; a client
        goes through the router or peer it connects to.
    listen : list of str
        Endpoints to listen on; empty means ``tcp/127.0.0.1:0`` (peer mode only).
    connect : list of str
        Endpoints to connect to at start.
    security : dict
        Zenoh ``transport`` settings (:func:`security_from_env`; never from a scenario).
    """

    mode: str = "peer"
    listen: Sequence[str] = ()
    connect: Sequence[str] = ()
    security: dict = field(default_factory=dict, repr=False)  # holds secrets: never printed

    def to_json(self) -> dict[str, Any]:
        """The Zenoh config as a JSON-able dict (checked; includes the security settings)."""
        if self.mode not in ("peer", "client"):
            raise ZenohConfigError(f"mode {self.mode!r}: expected 'peer' or 'client'")
        listen = [check_endpoint(e) for e in self.listen]
        connect = [check_endpoint(e) for e in self.connect]
        if self.mode == "client" and not connect:
            raise ZenohConfigError("mode 'client' needs a connect endpoint")
        if self.mode == "peer" and not listen:
            listen = [LOOPBACK_LISTEN]
        conf: dict[str, Any] = {
            "mode": self.mode, "connect": {"endpoints": connect},
            "listen": {"endpoints": listen},
            "scouting": {"multicast": {"enabled": False}},
        }
        if self.security:
            conf["transport"] = self.security
        return conf


def _zerr(exc: BaseException, what: str) -> ZenohError:
    """Our error for a ``zenoh.ZError`` (its text, without credentials: Zenoh prints none)."""
    return ZenohError(f"{what}: {exc}")


class Session:
    """An open Zenoh session (use :func:`open_session`).

    Attributes
    ----------
    raw : zenoh.Session
        The Zenoh session, for what this wrapper does not cover.
    """

    def __init__(self, raw: Any, zenoh_module: Any):
        self.raw = raw
        self._z = zenoh_module
        self._keep: list[Any] = []  # declared entities live as long as the session

    # ------------------------------------------------------------------ request / reply
    def call(self, key: str, payload: bytes, timeout_s: float) -> bytes:
        """Send one query to ``key`` and wait for its reply, at most ``timeout_s`` [s].

        Raises
        ------
        ZenohTimeout
            No reply within ``timeout_s`` (Zenoh's query timeout).
        PeerGone
            The query ended without a reply: nothing answers on ``key``, or the peer's
            session closed (the process died) during the call.
        RemoteError
            The queryable answered with an error reply (its payload in ``payload``).
        """
        t0 = time.monotonic()
        try:
            replies = self.raw.get(key, payload=payload, timeout=timeout_s)
        except self._z.ZError as exc:
            raise _zerr(exc, f"query {key}") from None
        try:
            reply = replies.recv()
        except self._z.ZError:  # the channel closed without a reply
            raise PeerGone(f"no reply from {key}: nothing answers there (the peer is gone)") \
                from None
        ok = reply.ok
        if ok is not None:
            return ok.payload.to_bytes()
        data = reply.err.payload.to_bytes()
        # Zenoh's own error reply when the query times out ("Timeout" in 1.x); ours are
        # messages (magic VXHB)
        if data == b"Timeout" or (not data.startswith(b"VXHB")
                                  and time.monotonic() - t0 >= 0.9 * timeout_s):
            raise ZenohTimeout(f"no reply from {key} within {timeout_s:g} s")
        raise RemoteError(f"error reply from {key}", data)

    def serve(self, key: str, handler: Callable[[bytes], bytes]) -> Any:
        """Answer queries on ``key`` with ``handler(payload) -> reply bytes``.

        ``handler`` raising :class:`RemoteError` sends its ``payload`` as an error reply; any
        other exception sends its text as an error reply. Calls are serialised.
        """
        lock = threading.Lock()

        def on_query(query: Any) -> None:
            data = query.payload.to_bytes() if query.payload is not None else b""
            with lock:
                try:
                    out, err = handler(data), None
                except RemoteError as exc:
                    out, err = None, exc.payload or str(exc).encode()
                except Exception as exc:  # noqa: BLE001 - every failure becomes an error reply
                    out, err = None, f"{type(exc).__name__}: {exc}".encode()
            try:
                if err is None:
                    query.reply(key, out)
                else:
                    query.reply_err(err)
            except self._z.ZError:
                pass  # the querier went away; nothing to tell it

        try:
            q = self.raw.declare_queryable(key, on_query, complete=True)
        except self._z.ZError as exc:
            raise _zerr(exc, f"queryable {key}") from None
        self._keep.append(q)
        return q

    # ------------------------------------------------------------------ liveliness
    def token(self, key: str) -> Any:
        """Declare a liveliness token (alive as long as it or this session is)."""
        try:
            tok = self.raw.liveliness().declare_token(key)
        except self._z.ZError as exc:
            raise _zerr(exc, f"liveliness token {key}") from None
        self._keep.append(tok)
        return tok

    def watch(self, key: str, alive: threading.Event) -> Any:
        """Keep ``alive`` set while a liveliness token ``key`` exists (history included)."""
        kind = self._z.SampleKind

        def on_sample(sample: Any) -> None:
            if sample.kind == kind.PUT:
                alive.set()
            elif sample.kind == kind.DELETE:
                alive.clear()

        try:
            sub = self.raw.liveliness().declare_subscriber(key, on_sample, history=True)
        except self._z.ZError as exc:
            raise _zerr(exc, f"liveliness subscriber {key}") from None
        self._keep.append(sub)
        return sub

    def wait_alive(self, key: str, alive: threading.Event, timeout_s: float) -> None:
        """Wait until ``alive`` is set (see :meth:`watch`), at most ``timeout_s`` [s].

        Raises
        ------
        ZenohTimeout
        """
        if not alive.wait(timeout_s):
            raise ZenohTimeout(f"no peer announced itself at {key} within {timeout_s:g} s")

    # ------------------------------------------------------------------ pub / sub
    def publisher(self, key: str) -> Any:
        """A publisher on ``key`` (``.put(bytes)``; drops when congested); see :meth:`drop`."""
        z = self._z
        try:
            pub = self.raw.declare_publisher(key, congestion_control=z.CongestionControl.DROP)
        except z.ZError as exc:
            raise _zerr(exc, f"publisher {key}") from None
        self._keep.append(pub)
        return pub

    def drop(self, obj: Any) -> None:
        """Undeclare a publisher, subscriber, queryable or token of this session."""
        if obj in self._keep:
            self._keep.remove(obj)
        try:
            obj.undeclare()
        except Exception:  # noqa: BLE001, S110 - already gone
            pass

    def subscribe(self, key: str, callback: Callable[[str, bytes], None]) -> Any:
        """Call ``callback(key, payload)`` for every sample on ``key`` (wildcards allowed)."""
        sub = self.raw.declare_subscriber(
            key, lambda s: callback(str(s.key_expr), s.payload.to_bytes()))
        self._keep.append(sub)
        return sub

    def close(self) -> None:
        """Undeclare everything and close the session (idempotent)."""
        for obj in reversed(self._keep):
            try:
                obj.undeclare()
            except Exception:  # noqa: BLE001, S110 - closing anyway
                pass
        self._keep.clear()
        try:
            if not self.raw.is_closed():
                self.raw.close()
        except Exception:  # noqa: BLE001, S110 - the process may be exiting
            pass

    def __enter__(self) -> Session:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


def open_session(config: SessionConfig | None = None) -> Session:
    """Open a Zenoh session.

    Raises
    ------
    ZenohConfigError
        For a bad mode or endpoint.
    ZenohError
        If Zenoh cannot open it (a port in use, no route to a client's router).
    """
    import json

    import zenoh

    conf = (config or SessionConfig()).to_json()
    try:
        zconf = zenoh.Config.from_json5(json.dumps(conf))
        raw = zenoh.open(zconf)
    except zenoh.ZError as exc:
        where = ", ".join(conf["listen"]["endpoints"] + conf["connect"]["endpoints"])
        raise ZenohError(f"cannot open a Zenoh session ({conf['mode']}, {where}): {exc}") \
            from None
    return Session(raw, zenoh)
