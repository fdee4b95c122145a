"""A peer written from docs/remote.md alone: raw zenoh, struct and json, no vortexhub import.

It plays what a peer in another language would: it decodes and encodes messages by the
documented layout, answers spec/initialize/outputs/step/summary/finalize on ``K/call`` and
holds ``K/alive``. Reference: the bus runs against it to the end (status OK) and its figure
``peer/x_end`` is the explicit-Euler integral of u = 2 over 5 steps of 0.01 s, 0.1 (exact to
round-off, 1e-12).
"""

from __future__ import annotations

import json
import socket
import struct

import pytest
import zenoh

DTYPE_CODES = {12: ("d", 8)}  # float64 is all this peer speaks (the doc's code 12)
SPEC = {"protocol": 1, "doc": "raw integrator", "period": 1, "checkpoint": False,
        "feedthrough": False,
        "inputs": [{"name": "ctrl/u", "unit": "1", "shape": [], "dtype": "float64",
                    "frame": None, "start": 0.0, "optional": False, "doc": ""}],
        "outputs": [{"name": "peer/x", "unit": "1", "shape": [], "dtype": "float64",
                     "frame": None, "start": 0.0, "optional": False, "doc": ""}]}


def encode(header: dict, values: dict[str, float]) -> bytes:
    head = json.dumps(header).encode()
    out = b"VXHB" + struct.pack("<HI", 1, len(head)) + head + struct.pack("<I", len(values))
    for name, v in values.items():
        raw = name.encode()
        out += struct.pack("<H", len(raw)) + raw + struct.pack("<BBB", 1, 12, 0)
        out += struct.pack("<d", v)
    return out


def decode(data: bytes) -> tuple[dict, dict[str, float]]:
    assert data[:4] == b"VXHB"
    version, n = struct.unpack_from("<HI", data, 4)
    assert version == 1
    header = json.loads(data[10:10 + n])
    pos = 10 + n
    (count,) = struct.unpack_from("<I", data, pos)
    pos += 4
    values = {}
    for _ in range(count):
        (ln,) = struct.unpack_from("<H", data, pos)
        name = data[pos + 2:pos + 2 + ln].decode()
        pos += 2 + ln
        tag, code, ndim = struct.unpack_from("<BBB", data, pos)
        pos += 3
        assert tag == 1 and code in DTYPE_CODES and ndim == 0
        (values[name],) = struct.unpack_from("<d", data, pos)
        pos += 8
    return header, values


class RawPeer:
    """x' = u, answered by hand."""

    def __init__(self):
        self.x = self.u = 0.0

    def answer(self, header: dict, values: dict) -> dict | tuple:
        op = header["op"]
        if "ctrl/u" in values:
            self.u = values["ctrl/u"]
        if op == "spec":
            return {"ok": True, "spec": SPEC}, {}
        if op == "initialize":
            self.x = 0.0
            return {"ok": True}, {}
        if op == "outputs":
            return {"ok": True}, {"peer/x": self.x}
        if op == "step":
            self.x += self.u * header["dt_ns"] / 1e9
            return ({"ok": True, "status": "OK", "message": ""},
                    {"peer/x": self.x} if header["next_outputs"] else {})
        if op == "summary":
            return {"ok": True}, {"peer/x_end": self.x}
        if op == "finalize":
            return {"ok": True}, {}
        raise ValueError(op)

    def on_query(self, query) -> None:
        try:
            header, values = decode(query.payload.to_bytes())
            reply_head, reply_values = self.answer(header, values)
            query.reply("test/raw/call", encode(reply_head, reply_values))
        except Exception as exc:  # noqa: BLE001 - the documented error reply
            query.reply_err(encode({"ok": False, "error": type(exc).__name__,
                                    "message": str(exc)}, {}))


def test_bus_runs_against_a_peer_written_from_the_doc(tmp_path):
    from vortexhub.simulation import Simulation

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    conf = zenoh.Config.from_json5(json.dumps({
        "mode": "peer", "listen": {"endpoints": [f"tcp/127.0.0.1:{port}"]},
        "scouting": {"multicast": {"enabled": False}}}))
    session = zenoh.open(conf)
    try:
        peer = RawPeer()
        queryable = session.declare_queryable("test/raw/call", peer.on_query)
        token = session.liveliness().declare_token("test/raw/alive")
        sc = {"case": "raw", "run": {"name": "raw", "dt": 0.01, "steps": 5},
              "plugins": {
                  "src": {"use": "prescribed",
                          "config": {"signals": {"ctrl/u": {"function": 2, "unit": "1"}}}},
                  "peer": {"use": "remote", "config": {
                      "key": "test/raw", "connect": [f"tcp/127.0.0.1:{port}"],
                      "deadline_s": 2.0, "startup_timeout_s": 5.0}}}}
        result = Simulation(sc, out=tmp_path / "run").run()
        token.undeclare()
        queryable.undeclare()
    finally:
        session.close()
    assert result.status == "OK", result.summary["errors"]
    assert result.figures["peer/x_end"] == pytest.approx(5 * 2.0 * 0.01, rel=1e-12)
