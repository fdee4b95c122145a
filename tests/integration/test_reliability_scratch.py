"""Temporary folders after abnormal exits (issue 18, item 3): an FMU is unzipped into the run
folder's scratch ``<run>/.tmp/<plugin>/``, not the system's temporary folder; the run's end
removes ``.tmp/``; what a hard-killed run leaves stays inside its own folder, and
``vortexhub resume`` removes it.

References (exact): the child ``vortexhub`` runs with ``TMPDIR`` set to an empty folder of the
test, which must still be empty afterwards (the unzipped FMU used to go there through
``fmpy.extract``'s ``mkdtemp``, and stayed after a native hang: the watchdog's exit finalizes
no participant); the FMU's ``modelDescription.xml`` is seen under ``<run>/.tmp/struct/fmu/``
while the run goes; no ``.tmp`` in the folder of a SIGTERM'd run (plain and ``isolate:
process``), of a native hang ended by the watchdog, or of a resumed one; a SIGKILL'd run's
``.tmp`` stays in its folder until ``resume``. Waits are bounded and every child is killed
by its PID in a ``finally``.

Where a SIGTERM lands does not decide its outcome (a CI run once exited 1, not 143: the signal
came during a plugin call, such as the first numba compile or the FMU's instantiate, that
turned it into its own error, or swallowed it in a ctypes callback): the ``sit`` plugin sends
the SIGTERM to its own process from inside one of its calls (setup, initialize, the outputs
and the step of tick 0, the step of tick 5, finalize), so it lands there every time, and
either lets the exception through, turns it into a ``RuntimeError`` (as a library may), or
runs inside a ctypes callback called from C (``qsort``), where an exception is swallowed, or
runs inside a function whose module is named as llvmlite's, where the handler must not raise
(numba's compiles run there; their LLVM callbacks must not be unwound), so that call returns
(unless a second signal comes there: that one raises).
References (exact): exit code 143, reason ``terminated by SIGTERM``, the plugin's message
naming method and tick, no ``.tmp``, the "compiler" call's end reached; in finalize the run
had already completed: exit 0, reason ``completed`` (the signal changes nothing there).
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from textwrap import dedent

import pytest
from typer.testing import CliRunner

from vortexhub.cli import app
from vortexhub.simulation import Simulation

HANG = '''
import os, time
from vortexhub.core.bus import Plugin, PluginSpec, Signal


class Hang(Plugin):
    """A torque source; sleeps (in C) in get_outputs at tick $SCRATCH_HANG_AT, if set."""

    def __init__(self, name, config=None):
        super().__init__(name, config)
        self.k = 0

    def spec(self):
        return PluginSpec(outputs=[Signal("src/F", "N*m")], feedthrough=False)

    def get_outputs(self):
        if str(self.k) == os.environ.get("SCRATCH_HANG_AT"):
            time.sleep(600)
        return {"src/F": 0.1 * self.k}

    def do_step(self, t_ns, dt_ns):
        self.k += 1

    def checkpoint(self):
        return {"k": self.k}

    def restore(self, state):
        self.k = state["k"]
'''

SIT = '''
import ctypes, os, signal
from pydantic import BaseModel
from vortexhub.core.bus import Plugin, PluginSpec, Signal


class SitConfig(BaseModel):
    phase: str = ""  # setup, initialize, outputs0, step0, step5, finalize
    mode: str = "raises"  # raises, wrapped, callback, compiler, compiler_twice
    mark: str = ""  # compiler: the file written once the call in the "compiler" returned


# a function whose module is named as llvmlite's (where numba's compiles run)
COMPILER = {"__name__": "llvmlite.binding.scratch"}
exec("def in_the_compiler(fn):\\n    fn()\\n", COMPILER)


def sigterm_self():
    os.kill(os.getpid(), signal.SIGTERM)


def in_a_ctypes_callback(fn):
    """Call fn inside a C function's callback (libc qsort), where exceptions are swallowed."""
    done = []

    @ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p)
    def compare(a, b):
        if not done:
            done.append(True)
            fn()
        return 0

    qsort = ctypes.CDLL(None).qsort
    qsort.argtypes = [ctypes.c_void_p, ctypes.c_size_t, ctypes.c_size_t, type(compare)]
    qsort.restype = None
    items = (ctypes.c_int * 4)(4, 3, 2, 1)
    qsort(items, 4, ctypes.sizeof(ctypes.c_int), compare)
    assert done


class Sit(Plugin):
    """A torque source (0 N m) that SIGTERMs its own process in the call of config.phase."""

    Config = SitConfig

    def __init__(self, name, config=None):
        super().__init__(name, config)
        self.k = 0

    def spec(self):
        return PluginSpec(outputs=[Signal("sit/F", "N*m")], feedthrough=False)

    def _signal_in(self, phase):
        if phase != self.config.phase:
            return
        if self.config.mode == "raises":
            sigterm_self()
        elif self.config.mode == "wrapped":
            try:
                sigterm_self()
            except BaseException as exc:
                raise RuntimeError("a library's own error") from exc
        elif self.config.mode == "callback":
            in_a_ctypes_callback(sigterm_self)
        else:  # the handler must not raise in there: the call returns, then the run stops;
            # a second signal there raises (compiler_twice: the call does not return)
            twice = self.config.mode == "compiler_twice"
            COMPILER["in_the_compiler"](lambda: [sigterm_self() for _ in range(1 + twice)])
            with open(self.config.mark, "a") as f:
                f.write(phase)

    def setup(self, ctx):
        self._signal_in("setup")

    def initialize(self, t_ns):
        self._signal_in("initialize")

    def get_outputs(self):
        self._signal_in(f"outputs{self.k}")
        return {"sit/F": 0.0}

    def do_step(self, t_ns, dt_ns):
        self._signal_in(f"step{self.k}")
        self.k += 1

    def finalize(self, reason):
        self._signal_in("finalize")
'''

PHASES = {"setup": ("setup", -1), "initialize": ("initialize", -1),
          "outputs0": ("get_outputs", 0), "step0": ("do_step", 0), "step5": ("do_step", 5)}


@pytest.mark.filterwarnings("ignore::pytest.PytestUnraisableExceptionWarning")  # callback
@pytest.mark.parametrize("mode", ["raises", "wrapped", "callback", "compiler",
                                  "compiler_twice"])
@pytest.mark.parametrize("phase", [*PHASES, "finalize"])
def test_a_sigterm_ends_the_run_as_terminated_in_whatever_call_it_lands(tmp_path, phase, mode):
    (tmp_path / "scratch_sit.py").write_text(SIT)
    path, mark = tmp_path / "sit.yaml", tmp_path / "compiler_call_returned"
    path.write_text(dedent(f"""\
        case: scratch_sit
        run: {{name: scratch_sit, dt: 0.01, steps: 8}}
        plugins:
{struct_fmu("sit/F")}
          sit: {{use: "scratch_sit:Sit", config: {{phase: {phase}, mode: {mode},
                                                 mark: "{mark}"}}}}
        """))
    out = tmp_path / "run"
    before = signal.getsignal(signal.SIGTERM)
    result = Simulation(path, out=out).run()
    assert signal.getsignal(signal.SIGTERM) is before  # this process's handler is back
    summary = json.loads((out / "summary.json").read_text())
    assert not (out / ".tmp").exists()
    if mode == "compiler":  # no exception landed in the "compiler": its call returned
        assert mark.read_text() == phase
    if mode == "compiler_twice" and phase != "finalize":  # the second signal raised there
        assert not mark.exists()
    if phase == "finalize":  # the run had completed: its end is decided
        assert (result.exit_code, summary["status"], summary["reason"]) == (0, "OK",
                                                                              "completed")
        return
    method, tick = PHASES[phase]
    assert (result.exit_code, summary["status"], summary["reason"]) == (
        143, "FAILED", "terminated by SIGTERM"), summary["plugins"]
    assert summary["plugins"]["sit"]["message"].startswith(
        f"terminated by SIGTERM while in {method} at tick {tick}"), summary["plugins"]


def struct_fmu(torque: str) -> str:
    """The ``struct`` plugin block (a Reference FMU torsion spring fed by ``torque``) of the
    scenarios here, indented under ``plugins:``."""
    return (f"          struct:\n"
            f"            use: fmu\n"
            f"            config:\n"
            f"              fmu: smd_torsion\n"
            f"              fmi_version: 3\n"
            f"              parameters: {{m: 0.25, c: 3.0, k: 100.0}}\n"
            f"              inputs: {{F: {{signal: {torque}, unit: N*m}}}}\n"
            f"              outputs: {{x: {{signal: struct/x, unit: rad}}}}")


def child(args: list[str], tmpdir: Path, *, until: Path | None = None, env: dict | None = None,
          timeout: float = 120.0) -> int:
    """``vortexhub ARGS`` with ``TMPDIR=tmpdir``; SIGTERM 0.5 s after ``until`` exists."""
    exe = Path(sys.executable).with_name("vortexhub")
    proc = subprocess.Popen([str(exe), *args], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL,
                            env={**os.environ, "TMPDIR": str(tmpdir), **(env or {})})
    try:
        if until is not None:
            deadline = time.monotonic() + timeout
            while not until.exists() and proc.poll() is None and time.monotonic() < deadline:
                time.sleep(0.05)
            assert until.exists(), f"{until} never appeared"
            time.sleep(0.5)
            os.kill(proc.pid, signal.SIGTERM)
        return proc.wait(timeout)
    finally:
        if proc.poll() is None:
            os.kill(proc.pid, signal.SIGKILL)
            proc.wait(10)


@pytest.mark.parametrize("isolate", [[], ["--set", "plugins.struct.isolate=process"]],
                         ids=["plain", "isolated"])
def test_a_sigtermed_fmu_run_leaves_no_temporary_folder(tmp_path, isolate):
    tmpdir, out = tmp_path / "tmp", tmp_path / "run"
    tmpdir.mkdir()
    rc = child(["run", "aeroelastic_wing", "-q", "--set", "run.steps=400", *isolate,
                "--out", str(out)], tmpdir,
               until=out / ".tmp" / "struct" / "fmu" / "modelDescription.xml")
    assert rc == 143
    assert list(tmpdir.iterdir()) == []
    assert not (out / ".tmp").exists()
    assert (out / "summary.json").exists()


def hang_scenario(tmp_path: Path, deadline_s: float) -> Path:
    (tmp_path / "hang.py").write_text(HANG)
    path = tmp_path / "scratch.yaml"
    path.write_text(dedent(f"""\
        case: scratch
        run: {{name: scratch, dt: 0.01, steps: 8}}
        plugins:
          src: {{use: "hang:Hang", deadline_s: {deadline_s}}}
{struct_fmu("src/F")}
        """))
    return path


def test_a_native_hang_leaves_no_temporary_folder(tmp_path):
    """The watchdog ends a native hang with os._exit(1), finalizing no participant (the
    unzipped FMU used to stay in TMPDIR): it removes the run's .tmp itself."""
    tmpdir, out = tmp_path / "tmp", tmp_path / "run"
    tmpdir.mkdir()
    rc = child(["run", str(hang_scenario(tmp_path, 0.5)), "-q", "--out", str(out)], tmpdir,
               env={"SCRATCH_HANG_AT": "5"})
    assert rc == 1
    assert list(tmpdir.iterdir()) == []
    assert not (out / ".tmp").exists()
    assert json.loads((out / "summary.json").read_text())["status"] == "FAILED"


def test_a_killed_run_leaves_its_fmu_inside_the_run_folder_and_resume_removes_it(tmp_path):
    """SIGKILL (nothing of the run executes): the unzipped FMU stays, but in <run>/.tmp, not
    in TMPDIR; resume (no hang this time) removes it."""
    tmpdir, out = tmp_path / "tmp", tmp_path / "run"
    tmpdir.mkdir()
    exe = Path(sys.executable).with_name("vortexhub")
    proc = subprocess.Popen([str(exe), "run", str(hang_scenario(tmp_path, 600.0)), "-q",
                             "--checkpoint-every", "2", "--out", str(out)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            env={**os.environ, "TMPDIR": str(tmpdir), "SCRATCH_HANG_AT": "5"})
    try:
        deadline = time.monotonic() + 120
        while not (out / "checkpoint.pkl").exists() and time.monotonic() < deadline:
            time.sleep(0.05)
        time.sleep(0.5)  # in the hang at tick 5 (ticks are 10 ms)
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(30)
    finally:
        if proc.poll() is None:
            os.kill(proc.pid, signal.SIGKILL)
            proc.wait(10)
    assert list(tmpdir.iterdir()) == []
    assert (out / ".tmp" / "struct" / "fmu" / "modelDescription.xml").exists()
    resumed = CliRunner().invoke(app, ["resume", str(out), "-q"])
    assert resumed.exit_code == 0, resumed.output
    assert not (out / ".tmp").exists()
    assert not (tmp_path / "run-from-4" / ".tmp").exists()
    assert (tmp_path / "run-from-4" / "summary.json").exists()
