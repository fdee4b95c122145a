"""The fmu plugin's config and spec: names, units, feedthrough, all problems before the run.

Messages are asserted word for word: users read them in ``vortexhub check``.
"""

import re
import zipfile
from textwrap import dedent

import numpy as np
import pytest
from pydantic import ValidationError

from vortexhub.core.bus import Status
from vortexhub.core.bus.harness import drive
from vortexhub.core.config import ConfigError, load_scenario
from vortexhub.plugins.fmu import build
from vortexhub.plugins.fmu.build import SHIPPED
from vortexhub.plugins.fmu.config import FMUConfig
from vortexhub.plugins.fmu.plugin import FMUPlugin

USE = "vortexhub.plugins.fmu.plugin:FMUPlugin"



def _problems(data) -> str:
    with pytest.raises(ValidationError) as info:
        FMUConfig.model_validate(data)
    (error,) = info.value.errors()
    return error["ctx"]["error"].args[0] if "ctx" in error else error["msg"]


def test_wrong_names_are_listed_at_once_with_suggestions():
    # shipped FMU: checked from its model description template, no compiler needed
    text = _problems({"fmu": "pid", "fmi_version": 3,
                      "inputs": {"mesurement": "vehicle/euler", "setpont": "ctrl/target"},
                      "outputs": {"command": "ctrl/u"}, "parameters": {"kpp": 1.0, "ki": 2}})
    assert text.split("\n    ") == [
        "inputs.mesurement: the FMU has no input 'mesurement' (did you mean 'measurement'?); "
        "its inputs: setpoint, measurement, enable",
        "inputs.setpont: the FMU has no input 'setpont' (did you mean 'setpoint'?); "
        "its inputs: setpoint, measurement, enable",
        "outputs.command: the FMU has no output 'command'; its outputs: u, n_steps",
        "parameters.kpp: the FMU has no parameter 'kpp' (did you mean 'kp'?); its parameters: "
        "kp, ki, kd, u_min, u_max, u_start, fail_at_time, terminate_at_time",
    ]


def test_units_are_checked_against_the_model_description():
    text = _problems({"fmu": "smd", "inputs": {"F": {"signal": "aero/lift", "unit": "N*m"}},
                      "outputs": {"x": {"signal": "wing/heave", "unit": "mm"},
                                  "v": {"signal": "wing/heave_rate", "unit": "m/s"}}})
    assert text.split("\n    ") == [
        "inputs.F: units are incompatible: FMU 'N', bus 'N*m'",
        "outputs.x: units differ by a factor: FMU 'm', bus 'mm' (give scale: 1000)",
    ]
    # with the conversion given, the same mapping is accepted
    FMUConfig.model_validate({"fmu": "smd", "outputs": {
        "x": {"signal": "wing/heave", "unit": "mm", "scale": 1000.0}}})


def test_vector_components_parameter_types_and_double_writers():
    text = _problems({"fmu": "smd_torsion",
                      "inputs": {"F": {"signal": "wing/loads", "index": 4, "shape": [3]}},
                      "outputs": {"x": "wing/twist", "v": "wing/twist"},
                      "parameters": {"k": True}})
    assert text.split("\n    ") == [
        "inputs.F: index 4 is outside the shape (3,) of 'wing/loads'",
        "outputs.v: bus signal 'wing/twist' is already written by FMU output 'x'",
        "parameters.k: expected a number (Real)",
    ]


def test_missing_file_is_reported_relative_to_the_scenario(tmp_path):
    scenario = tmp_path / "case.yaml"
    scenario.write_text(dedent(f"""
        run: {{dt: 0.01, steps: 10}}
        plugins:
          log: {{enabled: false}}
          ctrl: {{use: "{USE}", config: {{fmu: controllers/missing.fmu}}}}
    """))
    with pytest.raises(ConfigError) as info:
        load_scenario(scenario)
    assert [str(p) for p in info.value.problems] == [
        f"case.yaml: plugins.ctrl.config: fmu: file not found: "
        f"{tmp_path / 'controllers' / 'missing.fmu'} (or give a shipped FMU: "
        f"{', '.join(SHIPPED)})"]


def test_wrong_names_reach_the_scenario_loader(tmp_path):
    scenario = tmp_path / "case.yaml"
    scenario.write_text(dedent(f"""
        run: {{dt: 0.01, steps: 10}}
        plugins:
          log: {{enabled: false}}
          plant:
            use: "{USE}"
            config: {{fmu: smd, inputs: {{Force: ctrl/f}}, outputs: {{xx: plant/x}}}}
    """))
    with pytest.raises(ConfigError) as info:
        load_scenario(scenario)
    # each at its own key (the loader splits the config check's lines, issue 18)
    force, xx = info.value.problems
    assert force.path == "plugins.plant.config.inputs.Force"
    assert force.message.startswith("the FMU has no input 'Force'; its inputs: F")
    assert xx.path == "plugins.plant.config.outputs.xx"
    assert xx.message.startswith("the FMU has no output 'xx' (did you mean 'x'?)")


def test_spec_from_the_model_description():
    plugin = FMUPlugin("plant", {"fmu": "smd", "fmi_version": 3,
                                 "inputs": {"F": "ctrl/force"},
                                 "outputs": {"x": "plant/x", "a": {"signal": "plant/a"},
                                             "n_steps": "plant/n_steps"}})
    spec = plugin.spec()
    assert [(s.name, s.unit, s.dtype) for s in spec.inputs] == [("ctrl/force", "N", "float64")]
    assert [(s.name, s.unit, s.dtype) for s in spec.outputs] == [
        ("plant/x", "m", "float64"), ("plant/a", "m/s^2", "float64"),
        ("plant/n_steps", "1", "int64")]
    # <ModelStructure>: x and n_steps depend on no input, a depends on F
    assert spec.feedthrough == {"plant/x": False, "plant/a": True, "plant/n_steps": False}


def test_feedthrough_is_conservative_without_dependencies(fmus, tmp_path):
    src = fmus["smd", 2]
    dst = tmp_path / "smd_no_dependencies.fmu"
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w") as zout:
        for item in zin.infolist():
            data = zin.read(item.filename)
            if item.filename == "modelDescription.xml":
                data = re.sub(rb'(<Unknown index="\d+") dependencies="[^"]*"', rb"\1", data)
            zout.writestr(item, data)
    plugin = FMUPlugin("plant", {"fmu": str(dst), "inputs": {"F": "ctrl/force"},
                                 "outputs": {"x": "plant/x"}})
    assert plugin.spec().feedthrough == {"plant/x": True}


def test_vector_signals_in_and_out(fmus):
    plugin = FMUPlugin("twist", {
        "fmu": "smd_torsion", "fmi_version": 2, "parameters": {"k": 100.0, "c": 0.0},
        "inputs": {"F": {"signal": "aero/moment_B", "index": 1, "unit": "N*m"}},
        "outputs": {"x": {"signal": "wing/state", "index": 0, "shape": [2]},
                    "v": {"signal": "wing/state", "index": 1, "shape": [2], "unit": "rad/s"}}})
    spec = plugin.spec()
    assert [(s.name, s.shape, s.unit) for s in spec.inputs] == [("aero/moment_B", (3,), "N*m")]
    assert [(s.name, s.shape) for s in spec.outputs] == [("wing/state", (2,))]
    result = drive(plugin, {"aero/moment_B": np.array([0.0, 5.0, 0.0])}, steps=3, dt=0.01)
    assert result.report.status == Status.OK
    state = result.outputs["wing/state"]
    assert state.shape == (4, 2) and state[0].tolist() == [0.0, 0.0]
    assert 0.0 < state[3, 0] < 5.0 / 100.0  # twist grows towards M/k


def test_step_must_match_period_times_dt(fmus):
    plugin = FMUPlugin("plant", {"fmu": "smd", "step": 0.02, "inputs": {"F": "ctrl/f"},
                                 "outputs": {"x": "plant/x"}})
    result = drive(plugin, {"ctrl/f": 1.0}, steps=4, dt=0.01)
    assert result.report.status == Status.FAILED
    (err,) = result.report.errors
    assert (err.plugin, err.method) == ("plant", "setup")
    assert str(err.cause) == ("config step = 0.02 s but the plugin runs every 1 tick(s) of "
                              "dt = 0.01 s (= 0.01 s): set `period: 2` on this plugin")


def test_no_compiler_gives_a_clear_error(monkeypatch, tmp_path):
    monkeypatch.setenv("CC", "no-such-compiler-xyz")
    monkeypatch.setenv("VORTEXHUB_FMU_CACHE", str(tmp_path))
    with pytest.raises(build.FMUBuildError) as info:
        build.build_fmu("pid", 2)
    assert str(info.value) == (
        "no C compiler found (looked for no-such-compiler-xyz): the shipped test FMUs are built "
        "from C sources on first use; install gcc or clang, or set CC")


def test_input_from_a_time_function_is_published(fmus):
    plugin = FMUPlugin("ctrl", {
        "fmu": "pid", "parameters": {"kp": 2.0},
        "inputs": {"setpoint": {"function": {"type": "step", "t_step": 0.02, "after": "2deg"},
                                "signal": "ctrl/pitch_target", "unit": "rad"},
                   "measurement": {"signal": "vehicle/euler", "index": 1, "unit": "rad"}},
        "outputs": {"u": {"signal": "ctrl/elevator", "unit": "rad"}}})
    spec = plugin.spec()
    assert [s.name for s in spec.inputs] == ["vehicle/euler"]
    assert [s.name for s in spec.outputs] == ["ctrl/elevator", "ctrl/pitch_target"]
    assert spec.feedthrough == {"ctrl/elevator": False, "ctrl/pitch_target": False}
    result = drive(plugin, {"vehicle/euler": np.array([0.0, 0.01, 0.0])}, steps=4, dt=0.01)
    target = np.radians(2.0)
    assert result.outputs["ctrl/pitch_target"].tolist() == [0.0, 0.0, target, target, target]
    # discrete PID: u_{k+1} = kp (r_k - y_k), held one step
    np.testing.assert_allclose(result.outputs["ctrl/elevator"],
                               [0.0, -0.02, -0.02, 2 * (target - 0.01), 2 * (target - 0.01)],
                               rtol=0, atol=1e-15)
    with pytest.raises(ValidationError, match="function: applies to inputs only"):
        FMUConfig.model_validate({"fmu": "pid", "outputs": {"u": {"function": 1.0}}})
