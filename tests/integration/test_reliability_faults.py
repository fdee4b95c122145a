"""Fault plugins (issue 18, items 3 and 4): a log that survives, and a deadline per plugin.

Each case is a scenario in a temporary folder with a local plugin module (``faults.py``,
written here) next to the free-fall JSBSim case's ``fdm`` plugin; the references are exact:
the exit code, ``summary.json``'s status/reason/plugin message (plugin, method and tick named),
``run.log`` present, the MCAP's ``vortexhub.status`` equal to ``summary.json``'s status, and
the MCAP's readable ticks of ``vehicle/position_N`` (all ticks computed, 0 lost: the logger is
finalized in every case here). Processes started here are waited for with a timeout and
killed by their PID if they outlive it.
"""

from __future__ import annotations

import errno
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from textwrap import dedent

import numpy as np
import pytest

import vortexhub.replay as replay
from vortexhub.simulation import Simulation

FAULTS = '''
import ctypes, errno, os, time
import numpy as np
from pydantic import BaseModel
from vortexhub.core.bus import Observer, Plugin, PluginSpec, Role, Signal


class FaultConfig(BaseModel):
    mode: str
    at: int = 3


class Fault(Plugin):
    """Does `mode` at tick `at`: raise, hang, sleep (native), nan, exit, raise_finalize."""

    Config = FaultConfig

    def __init__(self, name, config=None):
        super().__init__(name, config)
        self.mode, self.at, self.k = self.config.mode, self.config.at, 0

    def spec(self):
        return PluginSpec(outputs=[Signal("fault/x", "1"),
                                   Signal("fault/p_N", "m", (3,), frame="N"),
                                   Signal("aero/particles", "mixed", (-1, 7), frame="N",
                                          start=None)], feedthrough=False)

    def get_outputs(self):
        x = float(self.k)
        if self.k == self.at:
            if self.mode == "raise":
                raise RuntimeError("fault plugin raised")
            if self.mode == "hang":
                while True:
                    pass
            if self.mode == "sleep":
                time.sleep(600)  # blocks in C: no bytecode runs
            if self.mode == "nan":
                cloud = np.ones((4, 7))
                cloud[1, 2] = np.nan
                return {"fault/x": np.nan, "fault/p_N": [np.inf, 0.0, np.nan],
                        "aero/particles": cloud}
            if self.mode == "exit":
                os._exit(7)
            if self.mode == "segv":
                ctypes.string_at(0)
            if self.mode == "memory":
                self.hog = [bytearray(1 << 28) for _ in range(64)]  # 16 GiB, 256 MiB at a time
            if self.mode == "shape":
                return {"fault/x": x, "fault/p_N": [x, 0.0]}
        return {"fault/x": x, "fault/p_N": [x, 0.0, 0.0], "aero/particles": np.full((2, 7), x)}

    def do_step(self, t_ns, dt_ns):
        self.k += 1

    def finalize(self, reason):
        if self.mode == "raise_finalize":
            raise RuntimeError("fault plugin raised in finalize")


class DiskFull(Observer):
    def spec(self):
        return PluginSpec(role=Role.OBSERVER, observe_all=True)

    def observe(self, snap):
        if snap.tick == 2:
            raise OSError(errno.ENOSPC, "No space left on device")
'''


def scenario(tmp_path: Path, mode: str, steps: int = 8, log: dict | None = None,
             **extra) -> Path:
    (tmp_path / "faults.py").write_text(FAULTS)
    entry = {"use": "faults:Fault", "config": {"mode": mode}, **extra}
    text = dedent(f"""\
        case: fault_{mode}
        run: {{name: fault, dt: 0.001, steps: {steps}}}
        plugins:
          fdm:
            use: jsbsim
            config: {{earth: flat, mass: {{mass: 1.0, principal: [0.05, 0.08, 0.10]}},
                      initial: {{altitude: 1000.0}}}}
          fault: {json.dumps(entry)}
          log: {json.dumps({"use": "mcap", "config": log or {}})}
        """)
    path = tmp_path / f"{mode}.yaml"
    path.write_text(text)
    return path


def cli(args: list[str], timeout: float = 120, term_after: float | None = None,
        ready: Path | None = None, sig: int = signal.SIGTERM):
    """Run the installed ``vortexhub`` in a child process; optionally SIGTERM it once ``ready``
    exists and ``term_after`` seconds passed; killed by its PID if it outlives ``timeout``."""
    exe = Path(sys.executable).with_name("vortexhub")
    proc = subprocess.Popen([str(exe), *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env={**os.environ, "COLUMNS": "200"})
    try:
        if term_after is not None:
            deadline = time.monotonic() + timeout
            while ready is not None and not ready.exists() and time.monotonic() < deadline:
                time.sleep(0.05)
            time.sleep(term_after)
            proc.send_signal(sig)
        out, err = proc.communicate(timeout=timeout)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait(10)
    return proc.returncode, out, err


def outcome(run_dir: Path) -> tuple[dict, dict, int]:
    """summary.json, the MCAP's vortexhub.status, the number of ticks of vehicle/position_N."""
    summary = json.loads((run_dir / "summary.json").read_text())
    rec = replay.open(run_dir / "run.mcap")
    return summary, rec.status, len(rec["vehicle/position_N"].t_ns)


def test_nan_outputs_are_logged_and_the_logger_stays(tmp_path, caplog):
    """A NaN scalar and a vector with inf and NaN: every tick of every signal is in the log
    (the NaN/inf values as such), the run is OK, the warning names plugin and signal."""
    path = scenario(tmp_path, "nan")
    result = Simulation(path, out=tmp_path / "run").run()
    assert result.status == "OK", result.summary["plugins"]
    summary, status, ticks = outcome(result.run_dir)
    assert status["status"] == summary["status"] == "OK"
    assert ticks == 9
    rec = replay.open(result.run_dir / "run.mcap")
    x, p = rec["fault/x"].values, rec["fault/p_N"].values
    assert np.isnan(x[3]) and x[4] == 4.0
    assert np.isinf(p[3][0]) and np.isnan(p[3][2]) and p[5][0] == 5.0
    warned = [r.getMessage() for r in caplog.records]
    assert "plugin 'fault': output 'aero/particles' is NaN or infinite at tick 3 (t = 0.003 s)" \
        in warned
    assert "plugin 'fault': output 'fault/x' is NaN or infinite at tick 3 (t = 0.003 s)" in warned
    assert any("'fault/p_N' is NaN or infinite at tick 3" in m for m in warned)
    assert (result.run_dir / "run.log").read_text().count("NaN or infinite") == 3
    # the viewer's PointCloud (strict JSON): the particle with a NaN left out, counted
    assert status["nonfinite"] == {"aero/particles": {"first_tick": 3, "ticks": 1}}
    t_s, cloud = rec.particles(0.003)
    assert t_s == 0.003 and len(cloud) == 3 and np.isfinite(cloud).all()


def test_run_log_exists_when_the_run_starts(tmp_path):
    sim = Simulation(scenario(tmp_path, "raise", steps=4), out=tmp_path / "run")
    run_dir = sim.start()
    assert "run started: case fault_raise" in (run_dir / "run.log").read_text()
    sim.finish()


@pytest.mark.parametrize("mode, method, message", [
    ("raise", "get_outputs", "RuntimeError: fault plugin raised"),
    ("shape", "get_outputs", "fault/p_N"),
    ("raise_finalize", "finalize", "RuntimeError: fault plugin raised in finalize")])
def test_a_failing_plugin_gives_a_failed_summary_and_an_equal_mcap_status(tmp_path, mode,
                                                                          method, message):
    result = Simulation(scenario(tmp_path, mode), out=tmp_path / "run").run()
    summary, status, ticks = outcome(result.run_dir)
    assert summary["status"] == status["status"] == "FAILED"
    tick = 9 if mode == "raise_finalize" else 3  # finalize: after the last tick (8)
    msg = summary["plugins"]["fault"]["message"]
    assert f"plugin 'fault' failed in {method} at tick {tick} " in msg and message in msg
    assert ticks == (9 if mode == "raise_finalize" else 4)
    assert result.exit_code == 1


def test_write_errors_end_the_run_failed(tmp_path, monkeypatch):
    """An observer's ENOSPC is not disabled away: the run is FAILED at that tick; a
    summary.json that cannot be written leaves no file (and no .tmp) and a FAILED result."""
    (tmp_path / "faults.py").write_text(FAULTS)
    path = scenario(tmp_path, "none")
    text = path.read_text() + "  full: {use: 'faults:DiskFull'}\n"
    path.write_text(text)
    result = Simulation(path, out=tmp_path / "a").run()
    assert result.status == "FAILED"
    assert "failed in observe at tick 2" in result.summary["plugins"]["full"]["message"]
    assert "No space left on device" in result.summary["reason"]

    import vortexhub.simulation as simulation

    def refuse(run_dir, summary):
        raise PermissionError(errno.EACCES, "Permission denied")

    monkeypatch.setattr(simulation, "write_summary", refuse)
    result = Simulation(scenario(tmp_path, "none"), out=tmp_path / "b").run()
    assert result.status == "FAILED"
    assert result.summary["errors"][-1].endswith("summary.json not written in "
                                                 f"{tmp_path / 'b'}: Permission denied")
    assert not list((tmp_path / "b").glob("summary.json*"))
    assert "summary.json not written" in (tmp_path / "b" / "run.log").read_text()


def test_disk_full_on_a_small_tmpfs(tmp_path):
    """A real full disk (a 256 KiB tmpfs; root only, skipped elsewhere): FAILED, the reason
    names ENOSPC, never a 0-byte summary.json."""
    mnt = tmp_path / "small"
    mnt.mkdir()
    made = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=256k", "tmpfs", str(mnt)],
                          capture_output=True, text=True, timeout=30)
    if made.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {made.stderr.strip()[:120]}")
    try:
        rc, out, err = cli(["run", "freefall", "-q", "--set", "run.steps=20000", "--out",
                            str(mnt / "run")])
        assert rc == 1, out + err
        assert "Traceback" not in err
        assert "No space left on device" in err
        summary = mnt / "run" / "summary.json"
        assert not summary.exists() or summary.stat().st_size > 0
        assert (mnt / "run" / "run.log").stat().st_size > 0
    finally:
        subprocess.run(["umount", str(mnt)], capture_output=True, timeout=30)


def test_sigterm_is_handled_like_ctrl_c(tmp_path):
    """SIGTERM a long free fall: exit 143, summary.json FAILED 'terminated by SIGTERM', the
    MCAP closed with the same status and every computed tick readable."""
    out = tmp_path / "run"
    rc, stdout, err = cli(["run", "freefall", "-q", "--set", "run.steps=2000000", "--out",
                           str(out)], timeout=120, term_after=3.0, ready=out / "run.log")
    assert rc == 143, stdout + err
    assert "Traceback" not in err
    summary, status, ticks = outcome(out)
    assert summary["status"] == status["status"] == "FAILED"
    assert summary["reason"] == status["reason"] == "terminated by SIGTERM"
    # every computed tick (3 s of them), the log verified (no chunk torn by the signal: it
    # raises only inside a participant's call, elsewhere the run stops after the tick)
    assert ticks == summary["steps"] + 1 and ticks > 1


# ------------------------------------------------------------------------------ deadlines

def test_a_python_hang_ends_the_run_failed_at_its_deadline(tmp_path):
    """A busy loop in get_outputs at tick 3, deadline 0.5 s: FAILED in about that time, the
    message names plugin, method, tick and the key; the log is closed with the same status."""
    path = scenario(tmp_path, "hang", deadline_s=0.5)
    started = time.monotonic()
    result = Simulation(path, out=tmp_path / "run").run()
    assert time.monotonic() - started < 30
    summary, status, ticks = outcome(result.run_dir)
    assert summary["status"] == status["status"] == "FAILED"
    assert summary["plugins"]["fault"]["message"] == (
        "plugin 'fault' failed in get_outputs at tick 3 (t = 0.003 s): DeadlineExceeded: no "
        "return within its deadline of 0.5 s (plugins.fault.deadline_s)")
    assert ticks == 4  # ticks 0..3: the failing tick's outputs of the others are logged


def test_deadlines_default_by_kind_and_are_checked():
    from vortexhub.core.config import ConfigError, load_scenario

    sc = load_scenario("freefall", ["run.steps=3"])
    assert sc.plugins["fdm"].deadline_s == 120.0 and sc.plugins["log"].deadline_s == 600.0
    with pytest.raises(ConfigError, match=r"plugins.fdm.deadline_s: must be > 0 \(got -1\)"):
        load_scenario("freefall", ["plugins.fdm.deadline_s=-1"])
    with pytest.raises(ConfigError, match=r"plugins.fdm.deadline_s: expected a finite number"):
        load_scenario("freefall", ["plugins.fdm.deadline_s=.nan"])


def test_a_native_hang_still_leaves_a_failed_summary_and_a_closed_log(tmp_path):
    """time.sleep(600) blocks in C (no bytecode, so no exception can reach it): the watchdog
    writes summary.json FAILED naming plugin, method and tick, closes the MCAP, exit 1."""
    path = scenario(tmp_path, "sleep", deadline_s=0.5)
    started = time.monotonic()
    rc, out, err = cli(["run", str(path), "-q", "--out", str(tmp_path / "run")], timeout=60)
    assert rc == 1, out + err
    assert time.monotonic() - started < 50
    summary, status, ticks = outcome(tmp_path / "run")
    assert summary["status"] == status["status"] == "FAILED"
    assert summary["plugins"]["fault"]["message"] == (
        "plugin 'fault' did not return from get_outputs at tick 3 within 1.5 s (deadline and "
        "grace; a hang in native code)")
    assert ticks == 3  # ticks 0..2 logged; tick 3 never completed
    assert "did not return from get_outputs" in (tmp_path / "run" / "run.log").read_text()


def test_os_exit_loses_at_most_the_flush_window(tmp_path):
    """os._exit(7) at tick 3 (no isolation: no summary.json can be written): run.log exists
    and, with the logger's flush_every: 1, every tick before the exit is readable."""
    path = scenario(tmp_path, "exit", log={"flush_every": 1})
    rc, out, err = cli(["run", str(path), "-q", "--out", str(tmp_path / "run")], timeout=60)
    assert rc == 7, out + err
    assert "run started" in (tmp_path / "run" / "run.log").read_text()
    rec = replay.open(tmp_path / "run" / "run.mcap")
    assert not rec.complete and len(rec["vehicle/position_N"].t_ns) == 3


def test_an_unwritable_out_is_refused_before_the_run_starts(tmp_path):
    """--out under a file, and on a read-only tmpfs (root only; skipped elsewhere): exit 2 with
    one --out problem, before the progress bar's header is printed."""
    (tmp_path / "afile").write_text("x")
    cases = [(tmp_path / "afile" / "run", "is a file, not a folder")]
    ro = tmp_path / "ro"
    ro.mkdir()
    mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k,ro", "tmpfs", str(ro)],
                             capture_output=True, timeout=30).returncode == 0
    if mounted:
        cases.append((ro / "run", "is read-only or not writable by this user"))
    try:
        for out, says in cases:
            rc, stdout, err = cli(["run", "freefall", "--set", "run.steps=3", "--out", str(out)])
            assert rc == 2, stdout + err
            assert "steps of" not in stdout and "Traceback" not in err
            assert f"--out: {out}: cannot be" in err and says in err.replace("\n", " ")
    finally:
        if mounted:
            subprocess.run(["umount", str(ro)], capture_output=True, timeout=30)


def test_ctrl_c_in_a_hung_plugin_names_it(tmp_path):
    """SIGINT while a plugin spins in get_outputs (deadline far away): exit 130, and the
    summary names the plugin, the method and the tick it was in."""
    path = scenario(tmp_path, "hang", deadline_s=600)
    out = tmp_path / "run"
    rc, stdout, err = cli(["run", str(path), "-q", "--out", str(out)], timeout=60,
                          term_after=3.0, ready=out / "run.log", sig=signal.SIGINT)
    assert rc == 130, stdout + err
    summary, status, _ = outcome(out)
    assert summary["status"] == status["status"] == "FAILED"
    assert summary["plugins"]["fault"]["message"] == "interrupted while in get_outputs at tick 3"


# ------------------------------------------------------------------------ isolate: process

@pytest.mark.parametrize("mode, how", [
    ("segv", "killed by signal SIGSEGV"), ("exit", "exit code 7"),
    ("sleep", "did not answer get_outputs within 1 s (killed)"),
    ("raise", "RuntimeError: fault plugin raised (in the isolated process)")])
def test_an_isolated_plugin_costs_only_itself(tmp_path, mode, how):
    """With isolate: process, a segfault, os._exit, a native hang or a raise in the plugin end
    its child: the run is FAILED naming plugin, method and tick, summary.json is written, the
    MCAP is closed with the same status and holds every tick before the fault."""
    path = scenario(tmp_path, mode, isolate="process", deadline_s=1.0)
    rc, out, err = cli(["run", str(path), "-q", "--out", str(tmp_path / "run")], timeout=120)
    assert rc == 1, out + err
    assert "Traceback" not in err
    summary, status, ticks = outcome(tmp_path / "run")
    assert summary["status"] == status["status"] == "FAILED"
    msg = summary["plugins"]["fault"]["message"]
    assert msg.startswith("plugin 'fault' failed in get_outputs at tick 3 (t = 0.003 s)"), msg
    assert how in msg
    assert ticks == 4  # ticks 0..3: the failing tick is observed (the other plugins' outputs)


def test_an_isolated_plugin_runs_like_the_plain_one(tmp_path):
    plain = Simulation(scenario(tmp_path, "none"), out=tmp_path / "a").run()
    iso = Simulation(scenario(tmp_path, "none", isolate="process"), out=tmp_path / "b").run()
    assert plain.status == iso.status == "OK"
    a, b = (replay.open(r.run_dir / "run.mcap")["fault/p_N"].values for r in (plain, iso))
    assert np.array_equal(a, b) and len(a) == 9


def test_nonfinite_fail_ends_the_run_at_the_first_nan(tmp_path):
    """nonfinite: fail on the plugin that returns NaN at tick 3: FAILED there, naming plugin,
    method, tick and signal (the default, warn, is test_nan_outputs_are_logged...)."""
    result = Simulation(scenario(tmp_path, "nan", nonfinite="fail"), out=tmp_path / "run").run()
    summary, status, ticks = outcome(result.run_dir)
    assert summary["status"] == status["status"] == "FAILED"
    assert summary["plugins"]["fault"]["message"] == (
        "plugin 'fault' failed in get_outputs at tick 3 (t = 0.003 s): NonFiniteOutput: output "
        "'fault/x' is NaN or infinite (plugins.fault.nonfinite: fail)")
    assert ticks == 4


def test_runaway_memory_in_an_isolated_plugin_is_its_memory_error(tmp_path):
    """16 GiB asked for under memory_gb: 3 (the child's address space): a MemoryError of the
    plugin, the run FAILED naming it, the machine untouched."""
    path = scenario(tmp_path, "memory", isolate="process", memory_gb=3.0)
    rc, out, err = cli(["run", str(path), "-q", "--out", str(tmp_path / "run")], timeout=120)
    assert rc == 1, out + err
    summary, status, ticks = outcome(tmp_path / "run")
    assert summary["status"] == status["status"] == "FAILED"
    assert summary["plugins"]["fault"]["message"].startswith(
        "plugin 'fault' failed in get_outputs at tick 3 (t = 0.003 s): IsolatedPluginError: "
        "MemoryError")
