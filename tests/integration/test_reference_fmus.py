"""The Modelica Reference FMUs (FMUs no one here wrote) on the bus, against fmpy's own master.

Every co-simulation FMU of ``../shared/reference_fmus/`` (FMI 2 and 3, built from the public
sources, linux64; its README says what each exercises) runs on the bus with documented start
values set (states included: BouncingBall ``h``, VanDerPol ``x0``; StateSpace's matrices) and
its inputs fed from a bus signal, and must match ``fmpy.simulate_fmu`` at the same step, fed
the same inputs, to 1e-12. Clocks (scheduled execution only) is refused by ``check``.

fmpy records the outputs at t_k+1 before it applies the inputs of t_k+1, so for the Feedthrough
FMU (outputs that are functions of the inputs of the same instant only) fmpy's row k+1 is the
bus's value at tick k (same input u_k); every other FMU is compared row by row (StateSpace with
a constant input u, other than its start value).

The folder is ``$VORTEXHUB_REFERENCE_FMUS`` or ``../shared/reference_fmus`` beside the
repository; without it the tests skip, saying so.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
from pydantic import ValidationError

from vortexhub.core.bus import Bus, Plugin, PluginSpec, Signal, Status
from vortexhub.core.bus.harness import Recorder
from vortexhub.plugins.fmu.config import FMUConfig
from vortexhub.plugins.fmu.plugin import FMUPlugin

REF = Path(os.environ.get("VORTEXHUB_REFERENCE_FMUS",
                          Path(__file__).resolve().parents[3] / "shared" / "reference_fmus"))
needs_ref = pytest.mark.skipif(not REF.is_dir(), reason=f"Reference FMUs not found at {REF} "
                               "(set VORTEXHUB_REFERENCE_FMUS to the folder of fmi2/ and fmi3/)")

_INT_TYPES = ("Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64")


def _feedthrough_inputs(version: int) -> dict[str, tuple[str, object]]:
    """Input name -> (bus dtype, function of the tick k) for the Feedthrough FMU."""
    table = {"Float64_continuous_input": ("float64", lambda k: np.sin(0.3 * k) + 0.1 * k),
             "Float64_discrete_input": ("float64", lambda k: float(k % 7) - 2.5),
             "Boolean_input": ("bool", lambda k: k % 3 == 0),
             "Enumeration_input": ("int64", lambda k: 1 + k % 2)}
    if version == 2:
        table["Int32_input"] = ("int64", lambda k: 5 * k - 40)
    else:
        table["Float32_continuous_input"] = ("float64", lambda k: 0.25 * k - 1.0)
        table["Float32_discrete_input"] = ("float64", lambda k: 0.5 * (k % 5))
        for t in _INT_TYPES:
            table[f"{t}_input"] = ("int64", lambda k: (3 * k) % 100)
    return table


# name -> (step [s], steps, start values, inputs {name: (dtype, f(k))})
CASES = {
    (2, "Dahlquist"): (0.1, 100, {"k": 0.5, "x": 2.0}, {}),
    (3, "Dahlquist"): (0.1, 100, {"k": 0.5, "x": 2.0}, {}),
    (2, "VanDerPol"): (0.01, 500, {"x0": 1.5, "x1": 0.5, "mu": 2.0}, {}),
    (3, "VanDerPol"): (0.01, 500, {"x0": 1.5, "x1": 0.5, "mu": 2.0}, {}),
    (2, "BouncingBall"): (0.01, 300, {"h": 2.0, "v": 0.5, "e": 0.8, "g": -9.0}, {}),
    (3, "BouncingBall"): (0.01, 300, {"h": 2.0, "v": 0.5, "e": 0.8, "g": -9.0}, {}),
    (2, "Stair"): (0.2, 50, {"counter": 3}, {}),
    (3, "Stair"): (0.2, 50, {"counter": 3}, {}),
    (2, "Resource"): (0.1, 10, {}, {}),
    (2, "Feedthrough"): (0.1, 20, {"Float64_fixed_parameter": 1.5,
                                   "Float64_tunable_parameter": -2.0},
                         _feedthrough_inputs(2)),
    (3, "Feedthrough"): (0.1, 20, {"Float64_fixed_parameter": 1.5,
                                   "Float64_tunable_parameter": -2.0},
                         _feedthrough_inputs(3)),
    (3, "StateSpace"): (0.1, 100, {"A": [-0.5, 0.2, 0.0, 0.0, -1.0, 0.3, 0.1, 0.0, -2.0],
                                   "B": [1.0, 0.0, 0.5, 0.0, 1.0, 0.0, 0.0, 0.0, 2.0],
                                   "C": [1.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.5, 0.0, 1.0],
                                   "D": [0.1, 0.0, 0.0, 0.0, 0.2, 0.0, 0.0, 0.0, 0.3],
                                   "x0": [1.0, -1.0, 0.5]},
                        {"u": ("float64", lambda k: [0.5, 1.0, -0.25])}),
}


class Source(Plugin):
    """Publishes ``src/<input>`` = f(k) at tick k."""

    def __init__(self, name, table, shapes):
        super().__init__(name)
        self.table, self.shapes = table, shapes

    def spec(self):
        return PluginSpec(outputs=[Signal(f"src/{n}", "1", self.shapes[n], dtype)
                                   for n, (dtype, _) in self.table.items()], feedthrough=False)

    def initialize(self, t_ns):
        self.k = 0

    def get_outputs(self):
        return {f"src/{n}": np.asarray(f(self.k), dtype=dtype)
                for n, (dtype, f) in self.table.items()}

    def do_step(self, t_ns, dt_ns):
        self.k += 1

    def checkpoint(self):
        return self.k

    def restore(self, state):
        self.k = state


def _path(version: int, name: str) -> Path:
    return REF / f"fmi{version}" / f"{name}.fmu"


def _run_on_bus(version, name, step, steps, starts, inputs):
    path = _path(version, name)
    info = FMUConfig.model_validate({"fmu": str(path)}).model_info()
    outs = [n for n in info.names("output") if info.variables[n].type not in ("String", "Binary")]
    fmu = FMUPlugin("fmu", {"fmu": str(path), "step": step, "start_values": starts,
                            "inputs": {n: f"src/{n}" for n in inputs},
                            "outputs": {n: f"ref/{n}" for n in outs}})
    spec = fmu.spec()
    shapes = {n: info.variables[n].shape for n in inputs}
    tape = Recorder("tape", [Signal(s.name, s.unit, s.shape, s.dtype) for s in spec.outputs])
    plugins = ([Source("src", inputs, shapes)] if inputs else []) + [fmu, tape]
    bus = Bus(plugins, round(step * 1e9), steps)
    report = bus.run()
    # Stair asks to stop when its counter reaches 10 (fmpy stops there too)
    assert report.status == (Status.TERMINATE if name == "Stair" else Status.OK), report
    return info, outs, spec, tape.rows


def _run_fmpy(version, name, step, steps, starts, inputs, outs, info):
    import fmpy

    t = np.arange(steps + 1) * step
    signals = None
    if inputs:
        cols = [("time", "f8")]
        data = [t]
        for n, (dtype, f) in inputs.items():
            values = [f(k) for k in range(steps + 1)]
            shape = info.variables[n].shape
            cols.append((n, dtype if dtype != "int64" else "i4", shape) if shape else
                        (n, "?" if dtype == "bool" else ("f8" if dtype == "float64" else "i4")))
            data.append(values)
        signals = np.array(list(zip(*data, strict=True)), dtype=cols)
    return fmpy.simulate_fmu(str(_path(version, name)), step_size=step, output_interval=step,
                             stop_time=steps * step, start_values=dict(starts), input=signals,
                             output=outs)


@needs_ref
@pytest.mark.parametrize("case", list(CASES), ids=[f"fmi{v}-{n}" for v, n in CASES])
def test_reference_fmu_matches_fmpy_simulate_fmu(case):
    version, name = case
    step, steps, starts, inputs = CASES[case]
    info, outs, spec, rows = _run_on_bus(version, name, step, steps, starts, inputs)
    ref = _run_fmpy(version, name, step, steps, starts, inputs, outs, info)
    if name == "Stair":  # terminated at counter 10 (t = 7 s), both masters at the same row
        assert len(rows) == len(ref) == 36 and rows[-1]["ref/counter"] == 10
        steps = len(rows) - 1
    assert len(rows) == steps + 1 and len(ref) >= steps + 1
    worst = 0.0
    for n in outs:
        bus = np.array([row[f"ref/{n}"] for row in rows], dtype=float)
        theirs = np.asarray(ref[n], dtype=float)
        if name == "Feedthrough":  # fmpy's row k+1 saw the inputs of tick k
            theirs = np.concatenate([theirs[:1], theirs[1:steps + 1]])
            bus = np.concatenate([bus[:1], bus[:steps]])
        else:
            theirs = theirs[:steps + 1]
        assert bus.shape == theirs.shape, n
        worst = max(worst, float(np.max(np.abs(bus - theirs), initial=0.0)))
        np.testing.assert_allclose(bus, theirs, rtol=0, atol=1e-12, err_msg=n)
    # the start values took effect (the trajectory is not the default one)
    if "h" in starts:
        assert rows[0]["ref/h"] == starts["h"]
    print(f"fmi{version} {name}: {len(outs)} outputs, max |bus - fmpy| = {worst:.3g}")


@needs_ref
def test_clocks_is_refused_by_check():
    with pytest.raises(ValidationError) as err:
        FMUConfig.model_validate({"fmu": str(_path(3, "Clocks"))})
    text = str(err.value)
    assert "has no co-simulation interface (it offers scheduled execution only)" in text
    assert "its clocks (inClock1, inClock2, inClock3, outClock) need a scheduling master" in text


def _yaml(tmp_path, config: str) -> Path:
    path = tmp_path / "ball.yaml"
    path.write_text(f"""
case: reference_ball
run: {{name: reference_ball, dt: 0.01, steps: 100}}
plugins:
  log: {{use: "vortexhub.plugins.mcap.logger:McapLogger"}}
  ball:
    use: "vortexhub.plugins.fmu.plugin:FMUPlugin"
    config:
{config}
""")
    return path


@needs_ref
def test_a_scenario_with_a_reference_fmu_runs_from_yaml_with_start_values(tmp_path):
    import fmpy

    import vortexhub.replay
    from vortexhub.runner import run

    fmu = _path(3, "BouncingBall")
    scenario = _yaml(tmp_path, f"""      fmu: {fmu}
      start_values: {{h: 2.5, e: 0.6}}
      step: 0.01
      outputs: {{h: ball/h, v: ball/v}}""")
    result = run(scenario, out=tmp_path / "run")
    assert result.report.status == Status.OK and result.exit_code == 0
    h = vortexhub.replay.open(tmp_path / "run" / "run.mcap")["ball/h"]
    ref = fmpy.simulate_fmu(str(fmu), output_interval=0.01, stop_time=1.0,
                            start_values={"h": 2.5, "e": 0.6}, output=["h"])
    np.testing.assert_allclose(np.asarray(h.values, dtype=float), ref["h"], rtol=0, atol=1e-12)


@needs_ref
def test_check_lists_what_the_bus_cannot_carry_in_a_scenario(tmp_path):
    from vortexhub.core.config import ConfigError, load_scenario

    scenario = _yaml(tmp_path, f"""      fmu: {_path(2, "Feedthrough")}
      fmi_version: 3
      inputs: {{String_input: ft/s}}
      start_values: {{Float64_continuous_output: 1.0}}""")
    with pytest.raises(ConfigError) as info:
        load_scenario(scenario)
    # each at its own key (the loader splits the config check's lines, issue 18)
    assert [p.path for p in info.value.problems] == [
        f"plugins.ball.config.{k}" for k in ("fmi_version", "inputs.String_input",
                                             "start_values.Float64_continuous_output")]
    assert [f"{p.path.removeprefix('plugins.ball.config.')}: {p.message}"
            for p in info.value.problems] == [
        f"fmi_version: 3 but {_path(2, 'Feedthrough')} is an FMI 2.0 FMU (fmi_version chooses "
        "the variant of a shipped FMU; for a .fmu file leave it out or give the file's version)",
        "inputs.String_input: 'String_input' is a String variable, which the bus does not carry "
        "(Real/Float, Integer/Int/Enumeration and Boolean only); leave it unmapped",
        "start_values.Float64_continuous_output: the start of 'Float64_continuous_output' "
        "cannot be set (output, initial = calculated; only parameters, inputs and variables "
        "with initial exact or approx)"]


@needs_ref
def test_checkpoint_step_restore_step_with_array_variables():
    inputs = CASES[3, "StateSpace"][3]
    fmu = FMUPlugin("ss", {"fmu": str(_path(3, "StateSpace")), "start_values": {
        "x0": [1.0, -1.0, 0.5]}, "inputs": {"u": "src/u"}, "outputs": {"y": "ref/y"}})
    tape = Recorder("tape", [Signal("ref/y", "1", (3,))])
    bus = Bus([Source("src", inputs, {"u": (3,)}), fmu, tape], 100_000_000, 40)
    def ten_ticks():
        for _ in range(10):
            bus.step()
        return [row["ref/y"].tolist() for row in tape.rows[-10:]]

    bus.build()
    bus.start()
    ten_ticks()
    saved = bus.checkpoint()
    first = ten_ticks()
    bus.restore(saved)
    assert ten_ticks() == first
    assert first[0] != first[-1]  # the state moved
    bus.finalize("completed")
