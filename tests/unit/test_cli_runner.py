"""The runner: run folders, JSON-safe figures, Ctrl-C handling, the progress callback."""

from __future__ import annotations

import datetime as dt
import json
import math
from textwrap import dedent

import numpy as np
import pytest
from rich.console import Console
from typer.testing import CliRunner

from vortexhub.cli import RichProgress, app
from vortexhub.core.bus import Plugin, PluginSpec, Signal
from vortexhub.core.config import load_scenario
from vortexhub.runner import json_safe, make_run_dir, run_scenario


class Interrupted(Plugin):
    """Simulates Ctrl-C at tick 3."""

    finalized: list[str] = []

    def spec(self):
        return PluginSpec(outputs=[Signal("test/k", "1")], feedthrough=False)

    def initialize(self, t_ns):
        self.k = 0

    def get_outputs(self):
        return {"test/k": float(self.k)}

    def do_step(self, t_ns, dt_ns):
        self.k += 1
        if self.k == 3:
            raise KeyboardInterrupt

    def finalize(self, reason):
        Interrupted.finalized.append(reason)

    def summary(self):
        return {"k": self.k}


def test_make_run_dir(tmp_path):
    now = dt.datetime(2026, 12, 13, 10, 47, 5, tzinfo=dt.UTC)
    first = make_run_dir("wing", root=tmp_path, now=now)
    second = make_run_dir("wing", root=tmp_path, now=now)
    assert first == tmp_path / "wing-20261213T104705Z" and first.is_dir()
    assert second == tmp_path / "wing-20261213T104705Z-2" and second.is_dir()
    assert make_run_dir("x", out=tmp_path / "a" / "b") == tmp_path / "a" / "b"


def test_json_safe():
    value = {"a": np.float64(1.5), "b": np.arange(3), "c": math.nan, "d": (1, np.int32(2)),
             "e": -math.inf, 3: True}
    assert json_safe(value) == {"a": 1.5, "b": [0, 1, 2], "c": None, "d": [1, 2], "e": None,
                                "3": True}
    json.dumps(json_safe(value), allow_nan=False)


@pytest.fixture
def scenario_file(tmp_path):
    Interrupted.finalized.clear()
    path = tmp_path / "ctrlc.yaml"
    path.write_text(dedent(f"""\
        run: {{dt: 0.01, steps: 10}}
        plugins:
          p: {{use: "{__name__}:Interrupted"}}
          log: {{enabled: false}}
        """))
    return path


def test_interrupt_finalizes_and_writes_summary(scenario_file, tmp_path):
    result = run_scenario(load_scenario(scenario_file), out=tmp_path / "out")
    assert Interrupted.finalized == ["interrupted"]
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["status"] == "FAILED" and summary["reason"] == "interrupted"
    assert summary["figures"] == {"k": 3}
    assert result.exit_code == 1


def test_cli_interrupt_exit_code(scenario_file, tmp_path):
    result = CliRunner().invoke(app, ["run", str(scenario_file), "-q", "--out",
                                      str(tmp_path / "o")])
    assert result.exit_code == 130


def test_progress_shows_particles_and_time_per_step():
    bar = RichProgress(10, Console(file=None, force_terminal=False, width=200))
    with bar:
        for k in range(4):
            bar(k, k * 2_000_000, {"aero/n_particles": np.asarray(1234.0)})
        task = bar.progress.tasks[0]
    assert task.completed == 3 and task.total == 10
    assert task.fields["t"] == "0.006 s"
    assert task.fields["particles"] == "1,234 particles"
    assert task.fields["per_step"].endswith(" ms/step")
