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
          struct:
            use: fmu
            config:
              fmu: smd_torsion
              fmi_version: 3
              parameters: {{m: 0.25, c: 3.0, k: 100.0}}
              inputs: {{F: {{signal: src/F, unit: N*m}}}}
              outputs: {{x: {{signal: struct/x, unit: rad}}}}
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
