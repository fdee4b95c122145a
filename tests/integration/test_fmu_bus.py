"""FMUs on the bus: closed loop against an independent master, failures, termination, checkpoints.

The shipped PID and spring-mass-damper FMUs are compiled from C at test time (once per session).
"""

import json
import math
from textwrap import dedent

import numpy as np
import pytest

import vortexhub.replay
from vortexhub.core.bus import Bus, Plugin, PluginSpec, Signal, Status
from vortexhub.plugins.fmu import build
from vortexhub.plugins.fmu.metrics import step_response
from vortexhub.plugins.fmu.plugin import FMUPlugin
from vortexhub.runner import run

FMU_USE = "vortexhub.plugins.fmu.plugin:FMUPlugin"
DT_NS, DT = 10_000_000, 0.01
GAINS = {"kp": 20.0, "ki": 10.0, "kd": 3.0}



class Target(Plugin):
    """ctrl/target [m]: 0, then 1 from t = 0.5 s."""

    def spec(self):
        return PluginSpec(outputs=[Signal("ctrl/target", "m")], feedthrough=False)

    def initialize(self, t_ns):
        self.t_ns = t_ns

    def get_outputs(self):
        return {"ctrl/target": 1.0 if self.t_ns >= 500_000_000 else 0.0}

    def do_step(self, t_ns, dt_ns):
        self.t_ns = t_ns + dt_ns

    def checkpoint(self):
        return self.t_ns

    def restore(self, state):
        self.t_ns = state


class Tape(Plugin):
    """Records the loop's signals at every tick."""

    SIGNALS = [Signal("ctrl/target", "m"), Signal("plant/x", "m"), Signal("ctrl/force", "N")]

    def spec(self):
        return PluginSpec(inputs=self.SIGNALS)

    def initialize(self, t_ns):
        self.rows = []

    def set_inputs(self, values):
        self.now = [float(values[s.name]) for s in self.SIGNALS]

    def get_outputs(self):
        self.rows.append(self.now)
        return {}

    def checkpoint(self):
        return None

    def restore(self, state):
        pass


def _loop(version, steps=300, plant_extra=None, ctrl_extra=None):
    ctrl = FMUPlugin("ctrl", {**(ctrl_extra or {}),
        "fmu": str(build.build_fmu("pid", version)), "parameters": GAINS,
        "inputs": {"setpoint": {"signal": "ctrl/target", "unit": "m"},
                   "measurement": {"signal": "plant/x", "unit": "m"}},
        "outputs": {"u": {"signal": "ctrl/force", "unit": "N"}}})
    plant = FMUPlugin("plant", {"fmu": "smd", "fmi_version": version,
                                "inputs": {"F": "ctrl/force"}, "outputs": {"x": "plant/x"},
                                **(plant_extra or {})})
    tape = Tape("tape")
    return Bus([Target("target"), ctrl, plant, tape], DT_NS, steps), tape


@pytest.mark.parametrize("version", [2, 3])
def test_closed_loop_matches_fmpy_simulate_fmu(fmus, version, monkeypatch, tmp_path):
    # Independent master: fmpy's simulate_fmu runs each FMU alone, fed with the other one's
    # outputs as recorded under vortexhub. Both masters sample the same FMUs at the same
    # communication points, so they must agree to round-off; 1e-9 is the bound.
    import fmpy

    monkeypatch.setenv("VORTEXHUB_FMU_CACHE", str(fmus["pid", 2].parent))
    bus, tape = _loop(version)
    report = bus.run()
    assert report.status == Status.OK and bus.wiring.order == ["target", "ctrl", "plant", "tape"]
    target, x, force = np.array(tape.rows).T
    t = np.arange(len(x)) * DT
    assert len(x) == 301 and 0.9 < x[-1] < 1.1  # the loop tracks the target

    plant_in = np.array(list(zip(t, force, strict=True)), dtype=[("time", "f8"), ("F", "f8")])
    plant = fmpy.simulate_fmu(str(fmus["smd", version]), stop_time=t[-1], output_interval=DT,
                              input=plant_in, output=["x"])
    ctrl_in = np.array(list(zip(t, target, x, np.ones_like(t, bool), strict=True)),
                       dtype=[("time", "f8"), ("setpoint", "f8"), ("measurement", "f8"),
                              ("enable", "?")])
    ctrl = fmpy.simulate_fmu(str(fmus["pid", version]), stop_time=t[-1], output_interval=DT,
                             input=ctrl_in, output=["u"], start_values=GAINS)
    np.testing.assert_allclose(plant["time"], t, rtol=0, atol=1e-12)
    np.testing.assert_allclose(plant["x"], x, rtol=0, atol=1e-9)
    np.testing.assert_allclose(ctrl["u"], force, rtol=0, atol=1e-9)


@pytest.mark.parametrize("version", [2, 3])
def test_checkpoint_step_restore_step_on_the_bus(fmus, version, monkeypatch):
    monkeypatch.setenv("VORTEXHUB_FMU_CACHE", str(fmus["pid", 2].parent))
    bus, tape = _loop(version, steps=100)
    bus.build()
    bus.start()
    for _ in range(40):
        bus.step()
    saved = bus.checkpoint()
    for _ in range(30):
        bus.step()
    first = tape.rows[-30:]
    bus.restore(saved)
    for _ in range(30):
        bus.step()
    assert tape.rows[-30:] == first
    bus.finalize("completed")


def test_step_response_figures_in_the_summary(fmus, monkeypatch):
    monkeypatch.setenv("VORTEXHUB_FMU_CACHE", str(fmus["pid", 2].parent))
    track = {"step_response": {"setpoint": "setpoint", "measurement": "measurement"}}
    bus, tape = _loop(2, ctrl_extra=track, plant_extra={"report": ["x"]})
    assert bus.run().status == Status.OK
    figures = bus.plugins["ctrl"].summary()
    plant = bus.plugins["plant"].summary()
    xs = np.array(tape.rows)[:, 1]
    assert (plant["plant_x_final"], plant["plant_x_max"], plant["plant_x_min"]) == \
        (xs[-1], xs.max(), xs.min())
    assert plant["plant_x_overshoot_pct"] == pytest.approx(100 * (xs.max() / xs[-1] - 1))
    target, x, _ = np.array(tape.rows[:-1]).T  # the samples the 300 PID steps acted on
    expected = step_response(np.arange(len(x)) * DT, target, x)
    assert list(figures) == [f"ctrl_{k}" for k in expected]
    np.testing.assert_array_equal(list(figures.values()), list(expected.values()))
    assert figures["ctrl_step_time_s"] == pytest.approx(0.5, abs=1e-12)
    assert figures["ctrl_overshoot_pct"] > 0 and figures["ctrl_rise_time_s"] > 0


def _scenario(tmp_path, plant_params, ctrl_params=None):
    path = tmp_path / "loop.yaml"
    path.write_text(dedent(f"""
        case: fmu_loop
        run: {{name: fmu_loop, dt: 0.01, steps: 50}}
        plugins:
          log: {{use: "vortexhub.plugins.mcap.logger:McapLogger"}}
          target:
            use: vortexhub.plugins.prescribed.maneuver:PrescribedManeuver
            config:
              velocity_N: [0.0, 0.0, 0.0]
              signals: {{ctrl/target: {{function: {{type: step, t_step: 0.1, after: 1.0}},
                                        unit: m}}}}
          ctrl:
            use: "{FMU_USE}"
            config:
              fmu: pid
              parameters: {json.dumps({**GAINS, **(ctrl_params or {})})}
              inputs: {{setpoint: {{signal: ctrl/target, unit: m}},
                        measurement: {{signal: plant/x, unit: m}}}}
              outputs: {{u: {{signal: ctrl/force, unit: N}}}}
          plant:
            use: "{FMU_USE}"
            config:
              fmu: smd
              fmi_version: 3
              parameters: {json.dumps(plant_params)}
              inputs: {{F: ctrl/force}}
              outputs: {{x: plant/x}}
    """))
    return path


def test_fmu_error_mid_run_fails_the_run_and_the_log_is_intact(fmus, monkeypatch, tmp_path):
    monkeypatch.setenv("VORTEXHUB_FMU_CACHE", str(fmus["pid", 2].parent))
    result = run(_scenario(tmp_path, {"fail_at_time": 0.105}), out=tmp_path / "run")
    assert result.report.status == Status.FAILED and result.exit_code == 1
    (err,) = result.report.errors
    assert (err.plugin, err.method, err.tick) == ("plant", "do_step", 10)
    expected = ("plugin 'plant' failed in do_step at tick 10 (t = 0.1 s): FMIError: "
                "FMU 'plant': fmi3DoStep returned ERROR: fail_at_time = 0.105 s reached: "
                "failing on purpose in the step from t = 0.1 s")
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["status"] == "FAILED" and summary["errors"] == [expected]
    assert summary["plugins"]["plant"]["status"] == "FAILED"
    assert summary["plugins"]["ctrl"]["status"] == "OK"
    # the FMU's own log message reached the run's log file
    assert "fail_at_time = 0.105 s reached" in (tmp_path / "run" / "run.log").read_text()
    # the MCAP log was closed valid, with every tick up to the failure and the final status
    rec = vortexhub.replay.open(tmp_path / "run" / "run.mcap")
    assert rec.complete
    x = rec["plant/x"]
    assert x.t_ns[-1] == 10 * DT_NS and len(x.t_ns) == 11
    assert rec.status["status"] == "FAILED"


def test_fmu_terminate_request_ends_the_run_with_terminate(fmus, monkeypatch, tmp_path):
    monkeypatch.setenv("VORTEXHUB_FMU_CACHE", str(fmus["pid", 2].parent))
    result = run(_scenario(tmp_path, {}, {"terminate_at_time": 0.2}), out=tmp_path / "run")
    assert result.report.status == Status.TERMINATE and result.exit_code == 0
    assert result.report.steps == 20
    assert result.report.reason == (
        "terminated by ctrl: FMU 'ctrl' asked to terminate at t = 0.2 s: terminate_at_time = "
        "0.2 s reached at t = 0.2 s: requesting the end of the simulation")
    assert result.report.plugins["ctrl"].status == Status.TERMINATE


def test_fmu_step_is_period_times_dt(fmus, monkeypatch):
    # plant stepped every 2 base ticks with F held: the exact solution at h = 0.02 s
    monkeypatch.setenv("VORTEXHUB_FMU_CACHE", str(fmus["pid", 2].parent))

    class Force(Plugin):
        def spec(self):
            return PluginSpec(outputs=[Signal("ctrl/force", "N", start=4.0)],
                              feedthrough=False)

        def get_outputs(self):
            return {"ctrl/force": 4.0}

    plant = FMUPlugin("plant", {"fmu": "smd", "step": 0.02, "inputs": {"F": "ctrl/force"},
                                "outputs": {"x": "plant/x", "n_steps": "plant/n"}})
    seen = []

    class Watch(Plugin):
        def spec(self):
            return PluginSpec(inputs=[Signal("plant/x", "m"), Signal("plant/n", "1", (),
                                                                     "int64")])

        def set_inputs(self, values):
            seen.append((float(values["plant/x"]), int(values["plant/n"])))

    bus = Bus([Force("force"), plant, Watch("watch")], DT_NS, 10, periods={"plant": 2})
    assert bus.run().status == Status.OK
    assert [n for _, n in seen] == [0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5]
    wn, zeta = 2.0, 0.4 / 4.0  # defaults m = 1, c = 0.4, k = 4: x -> F/k = 1
    wd = wn * math.sqrt(1 - zeta**2)
    t = 0.1
    x_ref = 1.0 - math.exp(-zeta * wn * t) * (math.cos(wd * t) + zeta * wn / wd * math.sin(wd * t))
    assert seen[-1][0] == pytest.approx(x_ref, abs=1e-12)
