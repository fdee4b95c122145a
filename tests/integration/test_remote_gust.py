"""remote_gust: the swept wing in a gust computed by examples/gust_peer.py in its own process.

Reference: the same GustModel run in-process (``use: gust_peer:GustModel``) on the same
scenario. The values cross the wire as raw float64 bytes, so the figures agree exactly
(tolerance: 1e-12 relative, round-off); the gust (t0 = 0.01 s, tick 4) must have raised the
lift (CL_max above the steady CL at tick 3). Few steps (6) to keep it cheap.
"""

from __future__ import annotations

import importlib
import os
import signal
import subprocess
import sys
import threading
from pathlib import Path

import pytest
from processes import free_port, stop

from vortexhub.simulation import Simulation

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "gust_peer.py"
STEPS = ["run.steps=6"]


def start_peer(port: int, key: str) -> subprocess.Popen:
    """The example peer as its own process; wait (at most 60 s) for its 'ready' line."""
    proc = subprocess.Popen([sys.executable, str(EXAMPLE), "--key", key, "--listen",
                             f"tcp/127.0.0.1:{port}"], stdout=subprocess.PIPE,
                            stderr=subprocess.DEVNULL, text=True)
    line: list[str] = []
    reader = threading.Thread(target=lambda: line.append(proc.stdout.readline()), daemon=True)
    reader.start()
    reader.join(60)
    if not line or "ready" not in line[0]:
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(10)
        raise RuntimeError("the gust peer did not start")
    return proc


def test_remote_gust_equals_the_local_model(tmp_path):
    port, key = free_port(), "test/peers/gust"
    proc = start_peer(port, key)
    try:
        remote = Simulation("remote_gust", STEPS + [
            f"plugins.gust.config.key={key}",
            f"plugins.gust.config.connect=[tcp/127.0.0.1:{port}]"],
            out=tmp_path / "remote").run()
    finally:
        stop(proc)
    sys.path.insert(0, str(EXAMPLE.parent))
    try:
        importlib.import_module("gust_peer")  # imported: `use: gust_peer:GustModel` may load it
        local = Simulation("remote_gust", STEPS + ["plugins.gust={use: gust_peer:GustModel}"],
                           out=tmp_path / "local").run()
    finally:
        sys.path.remove(str(EXAMPLE.parent))
    assert remote.status == "OK", remote.summary["errors"]
    assert local.status == "OK", local.summary["errors"]
    assert set(remote.figures) == set(local.figures)
    for name, value in local.figures.items():
        if isinstance(value, float):
            assert remote.figures[name] == pytest.approx(value, rel=1e-12, abs=1e-15), name
    assert remote.figures["CL_max"] > remote.figures["CL_min"]
    assert remote.figures["gust/CL_peak"] > 0.2
