"""The logger inside a full run (scenario file -> runner -> run folder), then ``replay``.

The acceptance path of issue 5 without the aero engine: a prescribed ``aero/CL`` history is
logged and monitored; the CSV exported by replay must reproduce the monitor's figure in
``summary.json`` (mean over the last 10 % of the observed ticks, the monitor's definition),
and the summary and the resolved config must be in the MCAP file.
"""

import csv
import io
import json
import math

import numpy as np
from rich.console import Console

import vortexhub.replay as replay
from vortexhub.adapters.mcap import validate
from vortexhub.runner import run

SCENARIO = """
case: logged_cl
run: {name: logged_cl, dt: 0.01, steps: 40}
plugins:
  kin:
    use: vortexhub.plugins.prescribed.maneuver:PrescribedManeuver
    config:
      velocity_N: [10.0, 0.0, 0.0]
      pitch: "0.05*sin(3*t)"
      signals:
        aero/CL: {function: "0.2 + 0.1*sin(5*t)"}
  mon:
    use: vortexhub.plugins.monitors.aero:AeroMonitor
    config: {plots: false, csv: false}
  log:
    use: vortexhub.plugins.mcap.logger:McapLogger
    config: {every: {"vehicle/euler": 2}}
"""


def test_run_folder_log_replays_to_the_monitor_figure(tmp_path):
    cfg = tmp_path / "logged_cl.yaml"
    cfg.write_text(SCENARIO)
    result = run(cfg, out=tmp_path / "run")
    assert result.exit_code == 0, result.summary
    path = result.run_dir / "run.mcap"
    assert validate(path) > 0
    summary = json.loads((result.run_dir / "summary.json").read_text())
    con = Console(file=io.StringIO(), width=160)
    assert replay.replay_command(path, csv=["aero/CL"], plot=["aero/CL"], console=con) == 0
    rows = list(csv.reader((result.run_dir / "csv" / "aero_CL.csv").open()))
    assert rows[0] == ["t [s]", "aero/CL [1]"]
    cl = np.array([float(r[1]) for r in rows[1:]])
    assert len(cl) == 41
    window = cl[-math.ceil(0.1 * len(cl)):]
    assert float(np.mean(window)) == summary["figures"]["CL"]
    assert (result.run_dir / "plots" / "aero_CL.png").is_file()
    rec = replay.open(path)
    # the runner's summary, attached before finalize (its wall time is taken after finalize)
    assert {k: v for k, v in rec.summary.items() if k != "wall_s"} == {
        k: v for k, v in summary.items() if k != "wall_s"}
    assert rec.status["status"] == "OK" and rec.status["last_tick"] == 40
    assert rec.scenario["case"] == "logged_cl"
    assert len(rec["vehicle/euler"]) == 21
    assert rec["vehicle/position_N"].frame == "N"
    assert "/tf" in rec.file.channels
