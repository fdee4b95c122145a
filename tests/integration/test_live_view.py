"""``vortexhub run ... live`` serves the run over the Foxglove WebSocket protocol (issue 17 item 2).

Reference: the protocol as the foxglove-sdk server speaks it (JSON ``serverInfo`` and
``advertise`` text frames, a client ``subscribe``, binary ``messageData`` frames: opcode 1,
subscription id u32, log time u64 [ns], then the message), read by a bare RFC 6455 client
written here (no SDK code on the client side): the client subscribes to ``/aero/CL`` of a
5-step glider_freeflight run and receives CL messages stamped with simulation times, whose
values equal the ones the run logged in ``run.mcap`` (bit for bit: the same JSON). The run is
started as a process and stopped by its PID; every loop is bounded in time.
"""

import base64
import json
import os
import signal
import socket
import struct
import subprocess
import sys
import time
from pathlib import Path

import pytest

import vortexhub
import vortexhub.replay

pytest.importorskip("foxglove")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Client:
    """A minimal WebSocket client (RFC 6455) for the Foxglove protocol."""

    def __init__(self, port: int, deadline: float, proc: subprocess.Popen):
        while True:
            try:
                self.sock = socket.create_connection(("127.0.0.1", port), timeout=2)
                break
            except OSError:
                if proc.poll() is not None:
                    raise AssertionError(proc.stdout.read().decode()[-2000:]) from None
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.2)
        key = base64.b64encode(os.urandom(16)).decode()
        self.sock.sendall((f"GET / HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\n"
                           f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\n"
                           "Sec-WebSocket-Version: 13\r\n"
                           "Sec-WebSocket-Protocol: foxglove.sdk.v1, foxglove.websocket.v1\r\n"
                           "\r\n").encode())
        head = b""
        while b"\r\n\r\n" not in head:
            head += self.sock.recv(1)
        assert head.startswith(b"HTTP/1.1 101"), head
        self.deadline = deadline

    def _read(self, n: int) -> bytes:
        out = b""
        while len(out) < n:
            # bounded by the test's deadline, not per frame: a run's first steps can take
            # several seconds on a loaded 2-core machine (a fixed 5 s timed out in CI once)
            self.sock.settimeout(max(self.deadline - time.monotonic(), 0.1))
            chunk = self.sock.recv(n - len(out))
            if not chunk:
                raise ConnectionError("closed")
            out += chunk
        return out

    def frame(self) -> tuple[int, bytes]:
        b0, b1 = self._read(2)
        n = b1 & 0x7F
        if n == 126:
            n = struct.unpack(">H", self._read(2))[0]
        elif n == 127:
            n = struct.unpack(">Q", self._read(8))[0]
        return b0 & 0x0F, self._read(n)

    def send_json(self, obj) -> None:
        data, mask = json.dumps(obj).encode(), os.urandom(4)
        n = len(data)
        head = bytes([0x81]) + (bytes([0x80 | n]) if n < 126
                                else bytes([0x80 | 126]) + struct.pack(">H", n))
        self.sock.sendall(head + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(data)))


def test_a_client_subscribes_to_cl_and_receives_it_live(tmp_path):
    port = _free_port()
    out = tmp_path / "run"
    proc = subprocess.Popen(
        [str(Path(sys.executable).with_name("vortexhub")), "run", "glider_freeflight",
         "--out", str(out),
         "--set", "run.steps=5", "--set", "plugins.live.use=live",
         "--set", f"plugins.live.config.port={port}",
         "--set", "plugins.live.config.wait_for_client=60"],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        deadline = time.monotonic() + 90
        client = Client(port, deadline, proc)
        channels: dict[int, str] = {}
        got: list[tuple[int, dict]] = []
        while time.monotonic() < deadline and len(got) < 6:
            op, data = client.frame()
            if op == 1:  # text: JSON control messages
                msg = json.loads(data)
                if msg.get("op") == "advertise":
                    channels.update({c["id"]: c["topic"] for c in msg["channels"]})
                    cl = [i for i, t in channels.items() if t == "/aero/CL"]
                    if cl:
                        client.send_json({"op": "subscribe",
                                          "subscriptions": [{"id": 7, "channelId": cl[0]}]})
            elif op == 2 and data[0] == 1:  # binary messageData
                sub, t_ns = struct.unpack("<IQ", data[1:13])
                assert sub == 7
                got.append((t_ns, json.loads(data[13:])))
            elif op == 8:  # close
                break
        assert proc.wait(timeout=max(1.0, deadline - time.monotonic())) == 0
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGTERM)
            proc.wait(timeout=10)
    assert len(got) == 6, proc.stdout.read().decode()[-2000:]
    logged = vortexhub.replay.open(out / "run.mcap")["aero/CL"]
    assert [t for t, _ in got] == list(logged.t_ns)
    assert [m["value"] for _, m in got] == list(logged.values)


def test_replay_serve_streams_every_message_of_a_log(tmp_path):
    """``vortexhub replay FILE --serve``: a client subscribed to every advertised channel
    receives every message of a freefall log, byte for byte, at its log time (``--wait``: the
    replay starts once the client has subscribed to every channel, see the next test)."""
    from vortexhub.adapters.mcap import McapFile

    out = tmp_path / "run"
    assert vortexhub.run("freefall", ["run.steps=20"], out=out).exit_code == 0
    log = out / "run.mcap"
    want: dict[str, list[tuple[int, bytes]]] = {}
    for topic, t, data in McapFile(log).messages():
        want.setdefault(topic, []).append((t, bytes(data)))
    port = _free_port()
    proc = subprocess.Popen(
        [str(Path(sys.executable).with_name("vortexhub")), "replay", str(log), "--serve",
         "--port", str(port), "--speed", "0", "--wait", "60"],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        deadline = time.monotonic() + 90
        client = Client(port, deadline, proc)
        topics: dict[int, str] = {}
        got: dict[str, list[tuple[int, bytes]]] = {}
        n_want = sum(map(len, want.values()))
        while time.monotonic() < deadline and sum(map(len, got.values())) < n_want:
            try:
                op, data = client.frame()
            except (ConnectionError, TimeoutError, OSError):
                break
            if op == 1:
                msg = json.loads(data)
                if msg.get("op") == "advertise":
                    new = {c["id"]: c["topic"] for c in msg["channels"]}
                    subs = [{"id": 1000 + i, "channelId": i} for i in new]
                    topics.update({1000 + i: t for i, t in new.items()})
                    client.send_json({"op": "subscribe", "subscriptions": subs})
            elif op == 2 and data[0] == 1:
                sub, t_ns = struct.unpack("<IQ", data[1:13])
                got.setdefault(topics[sub], []).append((t_ns, bytes(data[13:])))
            elif op == 8:
                break
        assert proc.wait(timeout=max(1.0, deadline - time.monotonic())) == 0
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGTERM)
            proc.wait(timeout=10)
    assert got == want


def test_the_replay_starts_when_a_client_has_subscribed_to_every_channel():
    """Why the replay above could miss whole channels: the SDK reports a client's ``subscribe``
    message one channel at a time (``on_subscribe`` after only that channel's subscription is
    registered), and the replay used to start at the first one, so at ``--speed 0`` the
    channels subscribed after it (a CI run: the ``/bus/health/*`` ones) were sent nothing.
    Reference (exact, no timing decides it): ``_Readiness.wait`` says ``"none"`` until one
    client holds every channel, then ``"all"``; a waiter is woken by the last subscription; a
    client of only some channels starts it once its subscriptions settled (``"some"``, a
    settle of 0 s here; 600 s never elapses in the others)."""
    import threading

    from vortexhub.replay_serve import _Readiness

    ready = _Readiness([1, 2, 3], settle_s=600.0)
    assert ready.wait(0.0) == "none"
    ready.subscribe(7, 1)
    assert ready.wait(0.0) == "none"  # the first channel of a message: the rest still to come
    ready.subscribe(8, 2)
    ready.subscribe(8, 3)
    assert ready.wait(0.0) == "none"  # two clients' halves are not one client's every channel
    ready.subscribe(7, 2)
    ready.subscribe(7, 3)
    assert ready.wait(0.0) == "all"
    ready.unsubscribe(7, 3)  # also what a disconnect reports
    assert ready.wait(0.0) == "none"
    said: list[str] = []
    waiter = threading.Thread(target=lambda: said.append(ready.wait(600.0)), daemon=True)
    waiter.start()
    ready.subscribe(7, 3)
    waiter.join(60)
    assert said == ["all"]
    viewer = _Readiness([1, 2, 3], settle_s=0.0)
    viewer.subscribe(9, 2)
    assert viewer.wait(600.0) == "some"


def test_a_busy_port_is_a_clear_error(tmp_path):
    from vortexhub.core.bus import SetupContext
    from vortexhub.plugins.mcap.live import LiveView

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        port = s.getsockname()[1]
        view = LiveView("live", {"port": port})
        with pytest.raises(ValueError, match=rf"plugin 'live' \(live\): cannot serve on "
                                             rf"127.0.0.1:{port} .*give another config.port"):
            view.setup(SetupContext(1_000_000, 1, tmp_path))
