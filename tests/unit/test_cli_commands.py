"""The ``vortexhub`` commands in-process: check, run, plugins, replay, --version."""

from __future__ import annotations

import json
import sys
import types
from importlib.metadata import EntryPoint
from textwrap import dedent

import numpy as np
import pytest
import typer
from pydantic import BaseModel, ConfigDict, Field
from typer.testing import CliRunner

import vortexhub
from vortexhub.cli import app, describe_plugins
from vortexhub.core.bus import Observer, Plugin, PluginSpec, Role, Signal, Status, registry

runner = CliRunner()


class WaveConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")
    amplitude: float = Field(1.0, gt=0)
    fail_at: int = -1  # tick at which get_outputs raises (-1: never)
    stop_at: int = -1  # tick at which do_step asks to terminate (-1: never)


class Wave(Plugin):
    """Publishes test/x = amplitude * sin(t)."""

    Config = WaveConfig
    finalized: list[str] = []

    def spec(self):
        return PluginSpec(outputs=[Signal("test/x", "m", doc="wave")], feedthrough=False)

    def initialize(self, t_ns):
        self.t = 0.0
        self.tick = 0

    def get_outputs(self):
        if self.tick == self.config.fail_at:
            raise RuntimeError("boom")
        return {"test/x": self.config.amplitude * np.sin(self.t)}

    def do_step(self, t_ns, dt_ns):
        self.t = (t_ns + dt_ns) / 1e9
        self.tick += 1
        if self.tick == self.config.stop_at:
            self.message = "target reached"
            return Status.TERMINATE
        return None

    def finalize(self, reason):
        Wave.finalized.append(reason)

    def summary(self):
        return {"t_last": self.t, "ticks": np.int64(self.tick), "nan": float("nan")}


class Peak(Observer):
    """Records the largest test/x; gets the summary before finalize."""

    seen_summary: list[dict] = []

    def spec(self):
        return PluginSpec(inputs=[Signal("test/x", "m")], role=Role.OBSERVER)

    def setup(self, ctx):
        self.peak = -np.inf
        self.finalized = False

    def observe(self, snap):
        self.peak = max(self.peak, float(snap.values["test/x"]))

    def summary(self):
        return {"x_max": self.peak, "t_last": -1.0}

    def on_summary(self, summary):
        assert not self.finalized
        Peak.seen_summary.append(summary)

    def finalize(self, reason):
        self.finalized = True


class NeedsConfig(Plugin):
    """A plugin whose config has no defaults."""

    class Config(BaseModel):
        path: str

    def spec(self):
        return PluginSpec()


@pytest.fixture(autouse=True)
def installed(monkeypatch):
    eps = {"wave": EntryPoint("wave", f"{__name__}:Wave", registry.GROUP),
           "peak": EntryPoint("peak", f"{__name__}:Peak", registry.GROUP)}
    monkeypatch.setattr(registry, "available_plugins", lambda: dict(eps))
    Wave.finalized.clear()
    Peak.seen_summary.clear()
    return eps


SCENARIO = """\
    case: wave_case
    run: {dt: 0.1, steps: 20}
    plugins:
      src: {use: wave, config: {amplitude: 2.0}}
      peak: {use: peak}
    """


def write(tmp_path, text=SCENARIO, name="wave.yaml"):
    path = tmp_path / name
    path.write_text(dedent(text))
    return path


def test_version():
    result = runner.invoke(app, ["--version"])
    assert result.exit_code == 0
    assert result.stdout.strip() == f"vortexhub {vortexhub.__version__}"


def test_check_reports_unknown_plugin_misspelt_key_and_negative_dt(tmp_path):
    path = write(tmp_path, """\
        run: {dt: -0.01, steps: 5}
        plugins:
          src: {use: wav, config: {amplitude: 1.0}}
          peak: {use: peak, perod: 2}
        """)
    result = runner.invoke(app, ["check", str(path)])
    assert result.exit_code == 2
    assert result.stderr.splitlines() == [
        "3 problems found; nothing was run:",
        "  wave.yaml: run.dt: must be > 0 (got -0.01)",
        "  wave.yaml: plugins.src.use: unknown plugin 'wav' (did you mean 'wave'?); "
        "installed: peak, wave",
        "  wave.yaml: plugins.peak.perod: unknown key (did you mean 'period'?)",
    ]


def test_check_ok_is_one_line(tmp_path):
    result = runner.invoke(app, ["check", str(write(tmp_path)), "--set", "run.steps=40"])
    assert result.exit_code == 0, result.output
    assert result.stdout.splitlines() == [
        "OK: wave.yaml: case wave_case, 40 steps of 0.1 s (4 s), plugins: src, peak"]


def test_check_finds_wiring_problems(tmp_path):
    wiring = "    connect:\n      - {from: test/y, to: test/x}\n"
    path = write(tmp_path, SCENARIO.rstrip(" ") + wiring)
    result = runner.invoke(app, ["check", str(path)])
    assert result.exit_code == 2
    assert "wave.yaml: connection test/y -> test/x: no plugin outputs 'test/y'" in result.stderr


def test_run_writes_summary(tmp_path):
    out = tmp_path / "run1"
    result = runner.invoke(app, ["run", str(write(tmp_path)), "--out", str(out)])
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "summary.json").read_text())
    assert summary["case"] == "wave_case"
    assert summary["status"] == "OK" and summary["steps"] == 20
    assert summary["t_end_s"] == pytest.approx(2.0)
    assert summary["figures"]["x_max"] == pytest.approx(2.0 * np.sin(1.6), rel=1e-12)
    assert summary["figures"]["t_last"] == pytest.approx(2.0)  # first plugin keeps the bare key
    assert summary["figures"]["peak/t_last"] == -1.0
    assert summary["figures"]["ticks"] == 20 and summary["figures"]["nan"] is None
    assert summary["config"]["plugins"]["src"]["config"]["amplitude"] == 2.0
    assert summary["config"]["plugins"]["peak"]["on_error"] == "disable"
    assert summary["plugins"] == {"src": {"role": "participant", "status": "OK", "message": ""},
                                  "peak": {"role": "observer", "status": "OK", "message": ""}}
    assert set(summary) >= {"case", "config", "figures", "steps", "t_end_s", "wall_s", "status",
                            "plugins"}
    # the observer got the summary before it was finalized
    assert Peak.seen_summary[0]["figures"]["x_max"] == summary["figures"]["x_max"]
    assert "x_max" in result.stdout and "OK: 20 steps" in result.stdout


def test_default_run_folder_name(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = runner.invoke(app, ["run", str(write(tmp_path)), "--quiet", "--set", "run.name=w"])
    assert result.exit_code == 0, result.output
    (folder,) = (tmp_path / "runs").iterdir()
    assert folder.name.startswith("w-") and folder.name.endswith("Z")
    assert (folder / "summary.json").is_file()
    assert result.stdout.startswith("OK: 20 steps")


def test_failed_run_exits_1_and_finalizes(tmp_path):
    out = tmp_path / "run"
    result = runner.invoke(app, ["run", str(write(tmp_path)), "--out", str(out), "-q",
                                 "--set", "plugins.src.config.fail_at=3"])
    assert result.exit_code == 1
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "FAILED"
    assert summary["plugins"]["src"]["status"] == "FAILED"
    assert "plugin 'src' failed in get_outputs at tick 3" in summary["plugins"]["src"]["message"]
    assert Wave.finalized == [summary["reason"]]
    assert "FAILED: " in result.stdout


def test_terminated_run_exits_0(tmp_path):
    out = tmp_path / "run"
    result = runner.invoke(app, ["run", str(write(tmp_path)), "--out", str(out), "-q",
                                 "--set", "plugins.src.config.stop_at=5"])
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "TERMINATE" and summary["steps"] == 5
    assert summary["plugins"]["src"]["message"] == "target reached"


def test_run_with_config_problem_exits_2_without_folder(tmp_path):
    out = tmp_path / "run"
    result = runner.invoke(app, ["run", str(write(tmp_path)), "--out", str(out),
                                 "--set", "run.dt=0"])
    assert result.exit_code == 2
    assert "--set run.dt=0: run.dt: must be > 0 (got 0)" in result.stderr
    assert not out.exists()


def test_plugins_listing_survives_broken_plugins(monkeypatch):
    eps = {"wave": EntryPoint("wave", f"{__name__}:Wave", registry.GROUP),
           "peak": EntryPoint("peak", f"{__name__}:Peak", registry.GROUP),
           "needs": EntryPoint("needs", f"{__name__}:NeedsConfig", registry.GROUP),
           "broken": EntryPoint("broken", "vortexhub_no_such_module:X", registry.GROUP)}
    monkeypatch.setattr(registry, "available_plugins", lambda: dict(eps))
    rows = {row.name: row for row in describe_plugins()}
    assert list(rows) == ["broken", "needs", "peak", "wave"]
    assert rows["wave"].doc == "Publishes test/x = amplitude * sin(t)."
    assert rows["wave"].outputs == ["test/x [m] scalar"] and rows["wave"].role == "participant"
    assert rows["peak"].inputs == ["test/x [m] scalar"] and rows["peak"].role == "observer"
    assert rows["broken"].error.startswith("failed to load: cannot load plugin 'broken': "
                                           "ModuleNotFoundError")
    assert rows["needs"].signals_note.startswith("signals depend on its config")
    result = runner.invoke(app, ["plugins"])
    assert result.exit_code == 0
    for name in eps:
        assert name in result.stdout
    assert "Publishes test/x" in result.stdout and "failed to load" in result.stdout
    assert "out: test/x [m] scalar" in result.stdout  # units in brackets are not rich markup


def test_replay_delegates(tmp_path, monkeypatch):
    calls = []
    fake = types.ModuleType("vortexhub.replay")
    fake.replay_command = lambda path, **kw: calls.append((path, kw)) or 0
    monkeypatch.setitem(sys.modules, "vortexhub.replay", fake)
    log = tmp_path / "run.mcap"
    log.write_bytes(b"")
    result = runner.invoke(app, ["replay", str(log), "--csv", "aero/CL, aero/CD", "--plot",
                                 "aero/CL", "--vtk", "0.1,0.2", "--start", "0.05",
                                 "--out", str(tmp_path / "x")])
    assert result.exit_code == 0, result.output
    assert calls == [(log, {"csv": ["aero/CL", "aero/CD"], "plot": ["aero/CL"],
                            "vtk": [0.1, 0.2], "start": 0.05, "end": None,
                            "out": tmp_path / "x", "verify": True})]
    calls.clear()
    assert runner.invoke(app, ["replay", str(log), "--no-verify"]).exit_code == 0
    assert calls[0][1]["verify"] is False
    bad = runner.invoke(app, ["replay", str(log), "--vtk", "soon"])
    assert bad.exit_code == 2 and "--vtk: expected times in seconds" in bad.stderr


def test_dash_h_is_help_on_every_command():
    top = runner.invoke(app, ["-h"])
    assert top.exit_code == 0 and "Usage: vortexhub" in top.output
    names = [c.name for c in typer.main.get_command(app).commands.values()]
    assert {"run", "check", "replay"} <= set(names)
    for name in names:
        short, long = runner.invoke(app, [name, "-h"]), runner.invoke(app, [name, "--help"])
        assert short.exit_code == 0, (name, short.output)
        assert short.output == long.output and f"vortexhub {name}" in short.output


def test_help_texts_are_printed_verbatim():
    out = runner.invoke(app, ["replay", "-h"], env={"COLUMNS": "200"}).output
    assert "Start of the time slice [s]." in out and "End of the time slice [s]." in out
    assert "Times [s] at which" in out
