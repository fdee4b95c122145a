"""The remote-peer protocol (version 1): keys, operations, the spec as JSON, error replies.

Shared by the bus side (:class:`vortexhub.plugins.remote.plugin.RemotePlugin`) and the
Python peer SDK (``vortexhub.remote``); ``docs/remote.md`` is the reference for a peer in
another language. A peer at key ``K`` (a scenario's ``config.key``):

- declares the liveliness token ``K/alive`` while it serves;
- answers queries on ``K/call``; the query's payload is one message of
  :mod:`vortexhub.adapters.zenoh_codec` whose header names the operation (``op``) and the run
  (``run``, an id chosen by the bus side), the reply is one message with header ``ok: true``,
  a failure an error reply (Zenoh's error channel) holding a message with header
  ``{"ok": false, "error": <exception type>, "message": <text>}``.

Operations (header fields besides ``op`` and ``run``; values; reply)::

    spec        -                                      -> header "spec": SPEC (below)
    initialize  t_ns, dt_ns, period, steps, case,      -> {} ; peer: setup(ctx), initialize(t_ns)
                connected (list of input names)
    outputs     tick, t_ns ; values: inputs at t_k     -> values: every output at t_k
    step        tick, t_ns, dt_ns, next_outputs (bool) -> header status ("OK" | "TERMINATE"),
                ; values: inputs at t_k                    message; values: the outputs at
                                                           t_k + dt when next_outputs
    summary     -                                      -> values: figures (0-d float64, str)
    checkpoint  tick                                   -> values: "state" (uint8 array, opaque)
    restore     tick ; values: "state"                 -> {}
    finalize    reason                                 -> {}

SPEC (JSON)::

    {"protocol": 1, "doc": "...", "period": 1, "checkpoint": false,
     "feedthrough": true | false | {"<output>": bool, ...},
     "inputs":  [SIGNAL, ...], "outputs": [SIGNAL, ...]}
    SIGNAL = {"name": "gust/u_N", "unit": "m/s", "shape": [3], "dtype": "float64",
              "frame": "N" | null, "start": 0.0 | [..] | null, "optional": false, "doc": ""}

``step`` with ``next_outputs`` is sent only to a peer whose outputs are all non-feedthrough:
their values at t_k+1 do not depend on the inputs at t_k+1, so one round trip a tick
suffices (``outputs`` is then sent only at the first tick).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from vortexhub.adapters.zenoh_codec import DTYPES, PROTOCOL_VERSION, Message, decode, encode
from vortexhub.core.bus import PluginSpec, Signal

__all__ = ["OPS", "ProtocolError", "alive_key", "call_key", "error_reply", "parse_reply",
           "request", "spec_from_json", "spec_to_json"]

OPS = ("spec", "initialize", "outputs", "step", "summary", "checkpoint", "restore", "finalize")
STATUSES = ("OK", "TERMINATE")
_DTYPE_NAMES = {dt.name for dt in DTYPES.values()}


class ProtocolError(ValueError):
    """A message that breaks the protocol: malformed, wrong fields, wrong names or shapes."""


def call_key(key: str) -> str:
    """The queryable a peer at ``key`` answers on."""
    return f"{key}/call"


def alive_key(key: str) -> str:
    """The liveliness token a peer at ``key`` declares while it serves."""
    return f"{key}/alive"


def request(op: str, run: str, values: Mapping[str, Any] | None = None, **header: Any) -> bytes:
    """Encode a request of operation ``op`` for run ``run``."""
    return encode({"op": op, "run": run, **header}, values)


def error_reply(exc: BaseException, op: str = "") -> bytes:
    """The payload of an error reply for an exception raised while serving ``op``."""
    return encode({"ok": False, "op": op, "error": type(exc).__name__, "message": str(exc)})


def parse_reply(data: bytes) -> Message:
    """Decode a success reply (header ``ok: true``).

    Raises
    ------
    ProtocolError
        If it is not a message of this protocol, or its header does not say ``ok``.
    """
    try:
        msg = decode(data)
    except ValueError as exc:
        raise ProtocolError(f"malformed reply: {exc}") from None
    if msg.header.get("ok") is not True:
        raise ProtocolError(f"reply without 'ok': true (header {msg.header!r})")
    return msg


def describe_error(data: bytes) -> str:
    """The text of an error reply's payload (a message, or whatever bytes came)."""
    try:
        head = decode(data).header
        return f"{head.get('error', 'Error')}: {head.get('message', '')}"
    except ValueError:
        return data[:500].decode("utf-8", "replace")


# ---------------------------------------------------------------------- the spec as JSON
def _start_json(sig: Signal) -> Any:
    if sig.start is None:
        return None
    arr = np.asarray(sig.start)
    return arr.item() if arr.ndim == 0 else arr.tolist()


def spec_to_json(spec: PluginSpec, checkpoint: bool = False) -> dict[str, Any]:
    """The JSON form of a peer's spec (module docstring)."""
    def sig(s: Signal) -> dict[str, Any]:
        return {"name": s.name, "unit": s.unit, "shape": list(s.shape), "dtype": s.dtype,
                "frame": s.frame, "start": _start_json(s), "optional": s.optional,
                "doc": s.doc}

    if spec.provides or spec.requires:
        raise ProtocolError("a remote peer cannot provide or require setup-time resources")
    if spec.role != "participant":
        raise ProtocolError("a remote peer is a participant (observers are not served)")
    return {"protocol": PROTOCOL_VERSION, "doc": spec.doc, "period": int(spec.period),
            "checkpoint": bool(checkpoint), "feedthrough": spec.feedthrough,
            "inputs": [sig(s) for s in spec.inputs], "outputs": [sig(s) for s in spec.outputs]}


def _signal_from_json(d: Any, where: str) -> Signal:
    if not isinstance(d, dict):
        raise ProtocolError(f"{where}: expected an object")
    unknown = set(d) - {"name", "unit", "shape", "dtype", "frame", "start", "optional", "doc"}
    if unknown:
        raise ProtocolError(f"{where}: unknown fields {sorted(unknown)}")
    name = d.get("name")
    if not isinstance(name, str):
        raise ProtocolError(f"{where}: 'name' must be a string")
    where = f"{where} ('{name}')"
    shape = d.get("shape", [])
    if not (isinstance(shape, list) and all(isinstance(n, int) and not isinstance(n, bool)
                                            and n >= -1 for n in shape)):
        raise ProtocolError(f"{where}: 'shape' must be a list of integers >= -1")
    dtype = d.get("dtype", "float64")
    if dtype not in _DTYPE_NAMES:
        raise ProtocolError(f"{where}: dtype {dtype!r} is not one of {sorted(_DTYPE_NAMES)}")
    for text in ("unit", "doc"):
        if not isinstance(d.get(text, ""), str):
            raise ProtocolError(f"{where}: '{text}' must be a string")
    frame = d.get("frame")
    if frame is not None and not isinstance(frame, str):
        raise ProtocolError(f"{where}: 'frame' must be a string or null")
    start = d.get("start", 0.0)
    if start is not None and not all(isinstance(x, int | float) and math.isfinite(x)
                                     for x in np.ravel(np.asarray(start, dtype=object))):
        raise ProtocolError(f"{where}: 'start' must be finite numbers")
    try:
        s = Signal(name, d.get("unit", "1"), tuple(shape), dtype, frame, start,
                   optional=bool(d.get("optional", False)), doc=d.get("doc", ""))
        s.start_value()
    except (ValueError, TypeError) as exc:
        raise ProtocolError(f"{where}: {exc}") from None
    return s


def spec_from_json(d: Any) -> tuple[PluginSpec, bool]:
    """A peer's spec and whether it supports checkpoints, from its JSON form.

    Raises
    ------
    ProtocolError
        Naming the field that is wrong.
    """
    if not isinstance(d, dict):
        raise ProtocolError("spec: expected a JSON object")
    if d.get("protocol") != PROTOCOL_VERSION:
        raise ProtocolError(f"spec: protocol {d.get('protocol')!r}, this side speaks "
                            f"{PROTOCOL_VERSION}")
    unknown = set(d) - {"protocol", "doc", "period", "checkpoint", "feedthrough", "inputs",
                        "outputs"}
    if unknown:
        raise ProtocolError(f"spec: unknown fields {sorted(unknown)}")
    sides = {}
    for side in ("inputs", "outputs"):
        items = d.get(side, [])
        if not isinstance(items, list):
            raise ProtocolError(f"spec: '{side}' must be a list")
        sides[side] = [_signal_from_json(x, f"spec: {side}[{i}]") for i, x in enumerate(items)]
        names = [s.name for s in sides[side]]
        dupes = sorted({n for n in names if names.count(n) > 1})
        if dupes:
            raise ProtocolError(f"spec: {side} {dupes} declared twice")
    feed = d.get("feedthrough", True)
    outs = {s.name for s in sides["outputs"]}
    if isinstance(feed, dict):
        if not all(isinstance(v, bool) for v in feed.values()) or set(feed) - outs:
            raise ProtocolError(f"spec: 'feedthrough' must map declared outputs to booleans "
                                f"(unknown: {sorted(set(feed) - outs)})")
    elif not isinstance(feed, bool):
        raise ProtocolError("spec: 'feedthrough' must be a boolean or an object")
    period = d.get("period", 1)
    if not isinstance(period, int) or isinstance(period, bool) or period < 1:
        raise ProtocolError(f"spec: 'period' must be an integer >= 1 (got {period!r})")
    if not isinstance(d.get("doc", ""), str):
        raise ProtocolError("spec: 'doc' must be a string")
    spec = PluginSpec(inputs=sides["inputs"], outputs=sides["outputs"], feedthrough=feed,
                      period=period, doc=d.get("doc", ""))
    return spec, bool(d.get("checkpoint", False))


def check_values(values: Mapping[str, Any], declared: list[Signal], what: str) -> dict:
    """Exactly the declared signals, each of its shape, finite, as arrays of its dtype.

    Raises
    ------
    ProtocolError
        Naming a missing, unknown, wrongly shaped or non-finite value.
    """
    if len(values) != len(declared) or any(s.name not in values for s in declared):
        names = {s.name for s in declared}
        raise ProtocolError(f"{what}: missing {sorted(names - set(values))}, not declared "
                            f"{sorted(set(values) - names)}")
    out = {}
    for s in declared:
        v = values[s.name]
        if isinstance(v, str):
            raise ProtocolError(f"{what}: '{s.name}' is a string, declared {s.dtype}")
        try:
            arr = np.asarray(v, dtype=s.dtype)
        except (ValueError, TypeError) as exc:
            raise ProtocolError(f"{what}: '{s.name}': {exc}") from None
        if arr.shape != s.shape and not s.shape_matches(arr.shape):
            raise ProtocolError(f"{what}: '{s.name}' has shape {arr.shape}, "
                                f"declared {s.shape}")
        if arr.dtype.kind in "fc" and not (math.isfinite(arr) if arr.ndim == 0 and
                                           arr.dtype.kind == "f" else np.isfinite(arr).all()):
            raise ProtocolError(f"{what}: '{s.name}' is not finite")
        out[s.name] = arr
    return out


def spec_differences(declared: PluginSpec, announced: PluginSpec) -> list[str]:
    """How a peer's announced spec differs from the one a scenario declared (empty: none).

    Compared: the signals' names, units, shapes, dtypes and frames, which inputs are optional,
    feedthrough per output and the period (start values and docs are the scenario's).
    """
    out = []

    def key(s: Signal) -> tuple:
        return s.unit, s.shape, s.dtype, s.frame

    for side in ("inputs", "outputs"):
        mine = {s.name: s for s in getattr(declared, side)}
        theirs = {s.name: s for s in getattr(announced, side)}
        for name in sorted(set(mine) | set(theirs)):
            a, b = mine.get(name), theirs.get(name)
            if a is None:
                out.append(f"{side} '{name}' announced, not declared")
            elif b is None:
                out.append(f"{side} '{name}' declared, not announced")
            elif key(a) != key(b) or (side == "inputs" and a.optional != b.optional):
                out.append(f"{side} '{name}': declared {a.describe()}"
                           f"{' optional' if a.optional else ''}, announced {b.describe()}"
                           f"{' optional' if b.optional else ''}")
            elif side == "outputs" and declared.is_feedthrough(name) != \
                    announced.is_feedthrough(name):
                out.append(f"output '{name}': declared feedthrough "
                           f"{declared.is_feedthrough(name)}, announced "
                           f"{announced.is_feedthrough(name)}")
    if declared.period != announced.period:
        out.append(f"period: declared {declared.period}, announced {announced.period}")
    return out
