"""A writer process killed with SIGKILL leaves every chunk finished before the kill readable.

The child runs a bus with the MCAP logger and a participant that, at tick ``BLOCK``, tells the
parent and sleeps; the parent then kills it with SIGKILL (no finalizer, no atexit, no flush).
With ``flush_every = 5`` the chunks hold ticks 0-4, 5-9, ... so the complete chunks before the
kill hold exactly ticks 0 .. 5*floor((BLOCK+1)/5) - 1; ticks after the last flush were in memory.
"""

import os
import signal
import subprocess
import sys
import textwrap
import threading

import numpy as np
import pytest

import vortexhub.replay as replay
from vortexhub.adapters.mcap import McapFile

BLOCK = 23

CHILD = textwrap.dedent("""
    import sys, time
    import numpy as np
    from pathlib import Path
    from vortexhub.core.bus import Bus, Plugin, PluginSpec, Signal
    from vortexhub.plugins.mcap.logger import McapLogger

    class Src(Plugin):
        def spec(self):
            return PluginSpec(outputs=[Signal("src/s", "N"), Signal("src/v_N", "m/s", (3,),
                              frame="N")], feedthrough=False)
        def initialize(self, t_ns):
            self.k = 0
        def get_outputs(self):
            return {"src/s": self.k * 0.5, "src/v_N": [self.k, -self.k, 2.0 * self.k]}
        def do_step(self, t_ns, dt_ns):
            if self.k == BLOCK:
                print("blocked", flush=True)
                time.sleep(120)
            self.k += 1

    log = McapLogger("log", CONFIG)
    Bus([Src("src"), log], 1_000_000, 1000, run_dir=Path(sys.argv[1]), case="killed",
        resources={"run/config": {"case": "killed"}}).run()
""")


def _run_and_kill(tmp_path, config):
    script = tmp_path / "child.py"
    script.write_text(f"BLOCK = {BLOCK}\nCONFIG = {config!r}\n" + CHILD)
    proc = subprocess.Popen([sys.executable, str(script), str(tmp_path)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    guard = threading.Timer(120, proc.kill)  # never hang the suite
    guard.start()
    try:
        line = proc.stdout.readline()
        assert line.strip() == "blocked", proc.stderr.read()
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)
    finally:
        guard.cancel()
    assert proc.returncode == -signal.SIGKILL
    return tmp_path / "run.mcap"


def test_killed_writer_keeps_every_flushed_chunk(tmp_path):
    path = _run_and_kill(tmp_path, {"flush_every": 5, "chunk_size": 1 << 20})
    f = McapFile(path)  # CRCs of the recovered chunks are checked
    assert not f.complete
    assert f.recovery_error.startswith("EndOfFile")  # the cut is at a record boundary
    rec = replay.open(path)
    assert not rec.complete and rec.status == {} and rec.summary == {}
    n_kept = 5 * ((BLOCK + 1) // 5)
    for name in ("src/s", "src/v_N", "bus/health/src"):
        assert np.array_equal(rec[name].t_ns, np.arange(n_kept) * 1_000_000), name
    assert np.array_equal(rec["src/s"].values, np.arange(n_kept) * 0.5)
    assert rec["src/v_N"].frame == "N" and rec["src/v_N"].unit == "m/s"
    assert rec.run["case"] == "killed"  # metadata written at setup survives too
    assert rec.scenario == {"case": "killed"}  # the run/config resource, written at setup


@pytest.mark.parametrize("chunk_size", [1024, 4096])
def test_killed_writer_with_size_driven_chunks_keeps_a_clean_prefix(tmp_path, chunk_size):
    path = _run_and_kill(tmp_path, {"chunk_size": chunk_size})
    rec = replay.open(path)
    assert not rec.complete and rec.recovery_error.startswith("EndOfFile")
    t = rec["src/s"].t_ns
    assert len(t) >= 5  # ~200 B per tick: several chunks of 1-4 KiB were finished
    assert len(t) <= BLOCK + 1
    assert np.array_equal(t, np.arange(len(t)) * 1_000_000)  # a prefix, nothing skipped
    assert np.array_equal(rec["src/s"].values, np.arange(len(t)) * 0.5)
