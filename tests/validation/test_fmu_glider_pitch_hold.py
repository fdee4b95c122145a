"""Scenario glider_pitch_hold: the PID FMU holds the free-flying glider's pitch attitude.

The figures are the issue's (rise time, overshoot, steady-state error); the bounds are design
targets of the controller tuned in configs/glider_pitch_hold.yaml (a step of 3 deg): rise time
(10-90 %) below 0.5 s, overshoot below 30 %, the error at the end below 2 % of the step. The
log must show the set point, the measurement and the command.
"""

import math

import pytest

import vortexhub.replay
from vortexhub.core.config.plugins import installed_plugins
from vortexhub.runner import run

USES = {"ctrl": ("fmu", "vortexhub.plugins.fmu.plugin:FMUPlugin"),
        "fdm": ("jsbsim", "vortexhub.plugins.jsbsim.plugin:JSBSimPlugin")}


@pytest.mark.validation
def test_pitch_hold_step_response(tmp_path):
    installed = installed_plugins()
    overrides = [f"plugins.{name}.use={path}" for name, (ep, path) in USES.items()
                 if ep not in installed]
    result = run("glider_pitch_hold", overrides, out=tmp_path / "run")
    assert result.report.status.name == "OK", result.report.reason
    fig = result.summary["figures"]
    step = fig["ctrl_step_size"]
    print({k: v for k, v in fig.items() if k.startswith("ctrl_")})
    assert step == pytest.approx(math.radians(3.0), rel=0.02)  # trim pitch to 3 deg above
    assert fig["ctrl_step_time_s"] == pytest.approx(1.2, abs=1e-9)
    assert 0.0 < fig["ctrl_rise_time_s"] < 0.5
    assert fig["ctrl_overshoot_pct"] < 30.0
    assert abs(fig["ctrl_steady_state_error"]) < 0.02 * step
    rec = vortexhub.replay.open(tmp_path / "run" / "run.mcap")
    for name in ("ctrl/pitch_target", "vehicle/euler", "vehicle/tilt/elevator"):
        assert name in rec
    pitch = rec["vehicle/euler"].values[:, 1]
    target = rec["ctrl/pitch_target"].values
    assert abs(pitch[-1] - target[-1]) < 0.02 * step
