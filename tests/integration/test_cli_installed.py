"""The installed ``vortexhub`` command, run as a user runs it (a subprocess), with the real plugins.

- a scenario with a plugin module next to it (``use: module:Class``) runs and writes its folder;
- ``vortexhub check`` on a config with an unknown plugin, a misspelt key and a negative dt exits 2
  and names all three;
- every packaged scenario passes ``vortexhub check``;
- ``vortexhub plugins`` lists every plugin registered in pyproject.toml.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tomllib
from importlib.metadata import entry_points
from pathlib import Path
from textwrap import dedent

import pytest

from vortexhub.core.config import packaged_scenarios

REPO = Path(__file__).resolve().parents[2]


def vortexhub(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    exe = Path(sys.executable).with_name("vortexhub")
    cmd = [str(exe)] if exe.exists() else [shutil.which("vortexhub") or "vortexhub"]
    env = {**os.environ, "COLUMNS": "200"}
    return subprocess.run([*cmd, *args], capture_output=True, text=True, cwd=cwd, env=env,
                          timeout=300)


PLUGIN_MODULE = '''
import numpy as np
from vortexhub.core.bus import Plugin, PluginSpec, Signal


class Counter(Plugin):
    """Counts ticks and reports them."""

    def spec(self):
        return PluginSpec(outputs=[Signal("test/count", "1")], feedthrough=False)

    def initialize(self, t_ns):
        self.n = 0

    def get_outputs(self):
        return {"test/count": float(self.n)}

    def do_step(self, t_ns, dt_ns):
        self.n += 1

    def summary(self):
        return {"count": self.n}
'''


def test_run_with_local_plugin_module(tmp_path):
    (tmp_path / "vh_it_counter.py").write_text(PLUGIN_MODULE)
    (tmp_path / "count.yaml").write_text(dedent("""\
        case: counting
        run: {dt: 0.001, t_end: 0.05}
        plugins:
          counter: {use: "vh_it_counter:Counter"}
          log: {enabled: false}
        """))
    out = tmp_path / "out"
    proc = vortexhub("run", "count.yaml", "--out", str(out), cwd=tmp_path)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["case"] == "counting" and summary["status"] == "OK"
    assert summary["steps"] == 50 and summary["figures"] == {"count": 50}
    assert "count" in proc.stdout


def test_check_names_all_three_mistakes(tmp_path):
    (tmp_path / "bad.yaml").write_text(dedent("""\
        run: {dt: -0.002, stesp: 10}
        plugins:
          thing: {use: no_such_plugin_xyz}
        """))
    proc = vortexhub("check", str(tmp_path / "bad.yaml"))
    assert proc.returncode == 2
    lines = proc.stderr.splitlines()
    assert lines[0] == "3 problems found; nothing was run:"
    assert lines[1] == "  bad.yaml: run.dt: must be > 0 (got -0.002)"
    assert lines[2] == "  bad.yaml: run.stesp: unknown key (did you mean 'steps'?)"
    assert lines[3].startswith("  bad.yaml: plugins.thing.use: unknown plugin "
                               "'no_such_plugin_xyz'")


@pytest.mark.parametrize("name", list(packaged_scenarios()))
def test_packaged_scenario_passes_check(name, tmp_path):
    proc = vortexhub("check", name, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith(f"OK: {name}.yaml: ")


def test_plugins_lists_every_registered_plugin():
    project = tomllib.loads((REPO / "pyproject.toml").read_text())
    declared = set(project["project"].get("entry-points", {}).get("vortexhub.plugins", {}))
    installed = {ep.name for ep in entry_points(group="vortexhub.plugins")}
    assert installed == declared, "reinstall (pip install -e .) after changing entry points"
    proc = vortexhub("plugins")
    assert proc.returncode == 0, proc.stderr
    listed = {line.split()[0] for line in proc.stdout.splitlines()
              if line and not line.startswith(" ")}
    if declared:
        assert listed == declared
        assert "failed to load" not in proc.stdout, proc.stdout
    else:
        assert proc.stdout.startswith("no plugins installed")
