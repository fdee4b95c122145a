"""Remote peers that fail: killed (SIGKILL), silent, erroring, or answering malformed replies.

Every peer is a separate process, this file run as a program (``python <this file> --port P
--key K --mode M --at N``), started by the test on a free loopback port and killed by its PID
in a finally. Reference (issue 15): each run ends FAILED, its error names the peer's key, the
operation and the tick, within the deadline (plus 3 s of slack for a loaded machine), and
leaves a readable run.mcap (summary section present, CRCs valid) and summary.json.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from vortexhub.core.bus import Plugin, PluginSpec, Signal

HERE = Path(__file__).resolve()
DEADLINE = 1.5   # [s] the remote plugin's deadline_s in these tests
SLACK = 3.0      # [s] allowed beyond the deadline for the run to end


class Integrator(Plugin):
    """x' = u; misbehaves at tick ``at`` as told by ``mode``."""

    def __init__(self, name, mode="ok", at=-1):
        super().__init__(name)
        self.mode, self.at = mode, at

    def spec(self) -> PluginSpec:
        return PluginSpec(inputs=[Signal("ctrl/u")],
                          outputs=[Signal("peer/x"), Signal("peer/v", "m/s", (3,), frame="N")],
                          feedthrough=self.mode == "shape_feed")

    def initialize(self, t_ns):
        self.x, self.tick = 0.0, 0

    def set_inputs(self, inputs):
        self.u = float(inputs["ctrl/u"])

    def get_outputs(self):
        bad = self.mode in ("shape", "shape_feed") and self.tick == self.at
        return {"peer/x": self.x, "peer/v": np.zeros(2 if bad else 3)}

    def do_step(self, t_ns, dt_ns):
        if self.tick == self.at and self.mode == "hang":
            time.sleep(120)
        if self.tick == self.at and self.mode == "raise":
            raise ValueError("the model blew up")
        self.x += self.u * dt_ns / 1e9
        self.tick += 1


def peer_main() -> None:
    """The peer program: serve an Integrator until SIGTERM."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--port", type=int, required=True)
    ap.add_argument("--key", required=True)
    ap.add_argument("--mode", default="ok")
    ap.add_argument("--at", type=int, default=-1)
    a = ap.parse_args()
    from vortexhub.adapters.zenoh import SessionConfig
    from vortexhub.remote import PeerServer

    server = PeerServer(Integrator("peer", a.mode, a.at), a.key,
                        SessionConfig(listen=[f"tcp/127.0.0.1:{a.port}"]))
    server._outputs = lambda: dict(server.plugin.get_outputs())  # no self-check: bad replies
    if a.mode == "garbage":
        handle = server.handle
        server.handle = lambda data: b"junk" if server.calls >= a.at + 3 else handle(data)
    server.start()
    print("ready", flush=True)
    server.serve_forever()


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_peer(port: int, key: str, mode: str = "ok", at: int = -1) -> subprocess.Popen:
    """Start the peer program; wait (at most 60 s) for its 'ready' line."""
    proc = subprocess.Popen([sys.executable, str(HERE), "--port", str(port), "--key", key,
                             "--mode", mode, "--at", str(at)],
                            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    line: list[str] = []
    reader = threading.Thread(target=lambda: line.append(proc.stdout.readline()), daemon=True)
    reader.start()
    reader.join(60)
    if not line or "ready" not in line[0]:
        stop(proc)
        raise RuntimeError(f"peer did not start (mode {mode})")
    return proc


def stop(proc: subprocess.Popen) -> None:
    """Kill a peer by its PID and reap it."""
    if proc.poll() is None:
        os.kill(proc.pid, signal.SIGKILL)
    proc.wait(10)


def scenario(port: int, key: str, steps: int = 40) -> dict:
    return {"case": "remote_fail", "run": {"name": "remote_fail", "dt": 0.01, "steps": steps},
            "plugins": {
                "src": {"use": "prescribed",
                        "config": {"signals": {"ctrl/u": {"function": "1", "unit": "1"}}}},
                "peer": {"use": "remote", "config": {
                    "key": key, "connect": [f"tcp/127.0.0.1:{port}"], "deadline_s": DEADLINE,
                    "startup_timeout_s": 20.0}}}}


def check_failed_run(result, key: str, method: str, tick: int, words: str) -> None:
    """FAILED naming the key, method and tick; run.mcap readable to the end; summary.json."""
    from mcap.reader import make_reader

    assert result.status == "FAILED"
    err = result.report.errors[0]  # the root cause (finalize may add one)
    assert (err.plugin, err.method, err.tick) == ("peer", method, tick), str(err)
    text = " ".join(result.summary["errors"]) if isinstance(result.summary["errors"], list) \
        else json.dumps(result.summary["errors"])
    assert key in text and f"tick {tick}" in text and words in text, text
    summary = json.loads((result.run_dir / "summary.json").read_text())
    assert summary["status"] == "FAILED"
    with (result.run_dir / "run.mcap").open("rb") as fh:
        reader = make_reader(fh, validate_crcs=True)
        assert reader.get_summary() is not None
        topics = {ch.topic for _, ch, _ in reader.iter_messages()}
    assert "/peer/x" in topics


@pytest.mark.parametrize("mode, at, method, tick, words", [
    ("kill", 3, "do_step", 3, "gone"),
    ("hang", 2, "do_step", 2, "deadline"),
    ("raise", 2, "do_step", 2, "the model blew up"),
    ("shape", 3, "do_step", 2, "shape (2,)"),      # fused: tick 3's outputs come with step 2
    ("shape_feed", 2, "get_outputs", 2, "shape (2,)"),
    ("garbage", 2, "do_step", 2, "malformed reply"),
])
def test_failing_peer_ends_the_run_failed(tmp_path, mode, at, method, tick, words):
    from vortexhub.simulation import Simulation

    key = f"test/fail/{mode}"
    port = free_port()
    proc = start_peer(port, key, "ok" if mode == "kill" else mode, at)
    try:
        sim = Simulation(scenario(port, key), out=tmp_path / "run")
        if mode == "kill":
            sim.step(at)
            os.kill(proc.pid, signal.SIGKILL)
            proc.wait(10)
        t0 = time.monotonic()
        result = sim.run()
        elapsed = time.monotonic() - t0
    finally:
        stop(proc)
    check_failed_run(result, key, method, tick, words)
    assert elapsed < DEADLINE + SLACK, f"took {elapsed:.2f} s"


if __name__ == "__main__":
    peer_main()
