"""The fmu plugin's check, units, fmu-info and failure handling with FMUs from other tools.

Against the Modelica Reference FMUs of ``../shared/reference_fmus/`` (skipped without them; see
``tests/integration/test_reference_fmus.py``). Messages are asserted word for word: users read
them in ``vortexhub check``.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
from pydantic import ValidationError

from vortexhub.adapters.fmi_model import UnitDefinition
from vortexhub.core.bus import Bus, BusBuildError, Plugin, PluginSpec, Signal, Status
from vortexhub.fmu_info import describe, fmu_info, format_info
from vortexhub.plugins.fmu import units
from vortexhub.plugins.fmu.config import FMUConfig
from vortexhub.plugins.fmu.plugin import FMUPlugin

REF = Path(os.environ.get("VORTEXHUB_REFERENCE_FMUS") or
           Path(__file__).resolve().parents[3] / "shared" / "reference_fmus")
needs_ref = pytest.mark.skipif(not REF.is_dir(), reason=f"no Reference FMUs at {REF} (set "
                               "VORTEXHUB_REFERENCE_FMUS to the folder of fmi2/ and fmi3/)")
FT2, FT3 = REF / "fmi2" / "Feedthrough.fmu", REF / "fmi3" / "Feedthrough.fmu"
BALL3, SS3 = REF / "fmi3" / "BouncingBall.fmu", REF / "fmi3" / "StateSpace.fmu"
STRING = ("is a String variable, which the bus does not carry (Real/Float, Integer/Int/"
          "Enumeration and Boolean only); leave it unmapped")


def _problems(data, **context) -> list[str]:
    with pytest.raises(ValidationError) as info:
        FMUConfig.model_validate(data, context=context or None)
    (error,) = info.value.errors()
    return error["ctx"]["error"].args[0].split("\n    ")


# ---------------------------------------------------------------------------- units
def test_units_compare_algebraically():
    assert units.same("N*m", "m*N") and units.same("N.m", "m*N") and units.same("m/s2", "m/s^2")
    assert not units.same("N*m", "N*m/rad") and not units.same("m", "mm")
    assert units.compare("m.N", "N*m", scaled=False) is None


def test_the_fmu_unit_definitions_give_factor_and_offset():
    deg_c = UnitDefinition("degC", 1.0, 273.15, (0, 0, 0, 0, 1, 0, 0, 0))
    assert units.compare("degC", "K", False, True, deg_c) == \
        "units differ by a factor: FMU 'degC', bus 'K' (give scale: 1, offset: -273.15)"
    assert units.compare("degC", "K", False, False, deg_c) == \
        "units differ by a factor: FMU 'degC', bus 'K' (give scale: 1, offset: 273.15)"
    assert units.compare("degC", "K", True, True, deg_c) is None
    assert units.compare("degC", "m", True, True, deg_c) == \
        "units are incompatible: FMU 'degC', bus 'm'"
    # a tool that writes angles without rad in the base unit: the symbol keeps it an angle
    deg = UnitDefinition("deg", 0.017453292519943295, 0.0, (0,) * 8)
    assert units.compare("deg", "rad", False, True, deg) == \
        "units differ by a factor: FMU 'deg', bus 'rad' (give scale: 57.2957795131)"
    inch = UnitDefinition("in", 0.0254, 0.0, (0, 1, 0, 0, 0, 0, 0, 0))  # not a known symbol
    assert units.compare("in", "mm", False, False, inch) == \
        "units differ by a factor: FMU 'in', bus 'mm' (give scale: 25.4)"


def test_conversion_from_the_unit_definitions():
    deg_c = UnitDefinition("degC", 1.0, 273.15, (0, 0, 0, 0, 1, 0, 0, 0))
    assert units.conversion("degC", "K", True, deg_c) == (1.0, -273.15)  # fmu = bus - 273.15
    assert units.conversion("degC", "K", False, deg_c) == (1.0, 273.15)  # bus = fmu + 273.15
    assert units.conversion("m", "mm", False) == pytest.approx((1000.0, 0.0), rel=1e-15)
    with pytest.raises(ValueError, match="units are incompatible: FMU 'degC', bus 'm'"):
        units.conversion("degC", "m", True, deg_c)


@needs_ref
def test_convert_applies_the_conversion_on_the_bus():
    def heights(entry):
        class Tape(Plugin):
            def spec(self):
                return PluginSpec(inputs=[Signal("ball/h", entry.get("unit", "m"))])

            def initialize(self, t_ns):
                self.rows = []

            def set_inputs(self, values):
                self.rows.append(float(values["ball/h"]))

        tape = Tape("tape")
        ball = FMUPlugin("ball", {"fmu": str(BALL3), "step": 0.01,
                                  "outputs": {"h": {"signal": "ball/h", **entry}}})
        assert Bus([ball, tape], 10_000_000, 50).run().status == Status.OK
        return np.array(tape.rows)

    metres = heights({})
    np.testing.assert_array_equal(heights({"unit": "ft", "convert": True}),
                                  (1.0 / 0.3048) * metres)  # bus = (factor_m / factor_ft) h
    assert _problems({"fmu": str(BALL3), "outputs": {
        "h": {"signal": "b/h", "unit": "s", "convert": True},
        "v": {"signal": "b/v", "unit": "m/s", "convert": True, "scale": 2.0},
        "h_ft": {"signal": "b/f", "convert": True}}}) == [
        "outputs.h: units are incompatible: FMU 'm', bus 's'",
        "outputs.v: convert: computes scale and offset; give one or the other",
        "outputs.h_ft: convert: needs unit: here and a declared unit on the FMU variable "
        "('h_ft' has m)"]


# ---------------------------------------------------------------------------- check
@needs_ref
def test_fmi_version_beside_a_fmu_path_is_checked():
    assert _problems({"fmu": str(FT2), "fmi_version": 3}) == [
        f"fmi_version: 3 but {FT2} is an FMI 2.0 FMU (fmi_version chooses the variant of a "
        "shipped FMU; for a .fmu file leave it out or give the file's version)"]
    FMUConfig.model_validate({"fmu": str(FT2), "fmi_version": 2})  # the file's own: accepted
    # the resolved config (summary.json, checkpoints) validates again for an FMI 3 file
    dumped = FMUConfig.model_validate({"fmu": str(FT3)}).model_dump(mode="json")
    assert dumped["fmi_version"] is None and FMUConfig.model_validate(dumped).fmu == str(FT3)


@needs_ref
def test_strings_thresholds_and_feedthrough_overrides_are_checked():
    assert _problems({"fmu": str(FT2), "inputs": {
        "String_input": "a/s", "Boolean_input": {"signal": "a/b", "threshold": 0.5},
        "Int32_input": {"signal": "a/i", "feedthrough": False}},
        "outputs": {"String_output": "a/so", "Int32_output": {"signal": "a/io",
                                                              "threshold": 1.0}}}) == [
        f"inputs.String_input: 'String_input' {STRING}",
        "inputs.Int32_input: feedthrough: applies to outputs only",
        f"outputs.String_output: 'String_output' {STRING}",
        "outputs.Int32_output: threshold: applies to Boolean inputs only ('Int32_output' is "
        "Integer)"]
    assert _problems({"fmu": str(FT3), "outputs": {"Binary_output": "a/b"}}) == [
        "outputs.Binary_output: 'Binary_output' is a Binary variable, which the bus does not "
        "carry (Real/Float, Integer/Int/Enumeration and Boolean only); leave it unmapped"]


@needs_ref
def test_start_values_of_states_and_what_cannot_be_set():
    FMUConfig.model_validate({"fmu": str(BALL3), "start_values": {"h": 2.0, "v": 1.0},
                              "parameters": {"e": 0.5}})
    assert _problems({"fmu": str(BALL3), "start_values": {
        "h": 2.0, "der(h)": 1.0, "v_min": 0.2, "time": 1.0, "hh": 1.0, "e": True},
        "parameters": {"h": 1.0, "g": [1.0]}}) == [
        "parameters.g: 'g' is a scalar: give one value",
        "start_values.der(h): the start of 'der(h)' cannot be set (local, initial = "
        "calculated; only parameters, inputs and variables with initial exact or approx)",
        "start_values.v_min: 'v_min' is a constant",
        "start_values.time: 'time' is the independent variable",
        "start_values.hh: the FMU has no variable 'hh' (did you mean 'h'?); those whose start "
        "can be set: h, v, g, e, h_ft",
        "start_values.e: expected a number (Float64)",
        "start_values.h: also given under parameters; give it once"]


@needs_ref
def test_arrays_are_mapped_whole_with_their_shape():
    assert _problems({"fmu": str(SS3), "start_values": {
        "n": 2, "A": [1.0, 2.0], "x0": 1.0, "u": [1, 2, 3]},
        "inputs": {"u": {"signal": "a/u", "index": 1}},
        "outputs": {"y": {"signal": "a/y", "shape": [2]}}}) == [
        "inputs.u: 'u' is an array of shape [3]: it maps to a whole bus signal of that shape "
        "(no index:, no function:)",
        "outputs.y: shape [2] differs from the shape [3] of the FMU variable 'y'",
        "start_values.n: 'n' is a structural parameter (set only in FMI 3 configuration mode, "
        "which is not supported: the FMU runs with its declared dimensions)",
        "start_values.A: 'A' has shape [3, 3]: expected 9 values, got 2",
        "start_values.x0: 'x0' is an array of shape [3]: give a list of 3 values (row-major)"]
    assert _problems({"fmu": str(SS3), "inputs": {"u": "a/u"}, "outputs": {"y": "a/y"},
                      "report": ["y"], "step_response": {"setpoint": "u",
                                                         "measurement": "u"}}) == [
        "step_response.setpoint: 'u' is an array; give a scalar input",
        "step_response.measurement: 'u' is an array; give a scalar input",
        "report: 'y' is an array; report: takes scalar variables"]
    spec = FMUPlugin("ss", {"fmu": str(SS3), "inputs": {"u": "a/u"},
                            "outputs": {"y": "a/y"}}).spec()
    assert spec.inputs[0].shape == (3,) and spec.outputs[0].shape == (3,)


@needs_ref
def test_step_and_tolerance_problems_are_found_by_check():
    assert _problems({"fmu": str(BALL3), "tolerance": 2.0}) == [
        "tolerance: 2 is not a relative tolerance (give a value below 1, such as 1e-6)"]
    # with the run's dt and the plugin's period in the validation context (the loader's)
    assert _problems({"fmu": str(BALL3), "step": 0.02}, run_dt=0.01, plugin_period=1) == [
        "step: config step = 0.02 s but the plugin runs every 1 tick(s) of dt = 0.01 s "
        "(= 0.01 s): set `period: 2` on this plugin"]
    FMUConfig.model_validate({"fmu": str(BALL3), "step": 0.02},
                             context={"run_dt": 0.01, "plugin_period": 2})


@needs_ref
def test_a_step_coarser_than_the_default_step_is_a_warning(caplog):
    def levels(dt_ns):
        caplog.clear()
        bus = Bus([FMUPlugin("ball", {"fmu": str(BALL3), "outputs": {"h": "ball/h"}})],
                  dt_ns, 2)
        with caplog.at_level("INFO"):
            assert bus.run().status == Status.OK
        return [(r.levelname, r.getMessage()) for r in caplog.records
                if "DefaultExperiment" in r.getMessage()]

    assert levels(20_000_000) == [("WARNING", (
        f"FMU {BALL3}: its default step (DefaultExperiment stepSize) is 0.01 s but it steps "
        "every 0.02 s here (period 1 x dt 0.02 s); give `step:` to confirm the step, or set "
        "the period"))]
    assert [level for level, _ in levels(5_000_000)] == ["INFO"]  # finer: only noted
    assert levels(10_000_000) == []


# ---------------------------------------------------------------------------- the bus
class _Source(Plugin):
    def __init__(self, name, signal, dtype, values):
        super().__init__(name)
        self.signal, self.dtype, self.values = signal, dtype, values

    def spec(self):
        return PluginSpec(outputs=[Signal(self.signal, "1", (), self.dtype)], feedthrough=False)

    def initialize(self, t_ns):
        self.k = 0

    def get_outputs(self):
        return {self.signal: np.asarray(self.values[self.k], dtype=self.dtype)}

    def do_step(self, t_ns, dt_ns):
        self.k += 1


class _Tape(Plugin):
    def spec(self):
        return PluginSpec(inputs=[Signal("ft/b", "1", (), "bool")])

    def initialize(self, t_ns):
        self.rows = []

    def set_inputs(self, values):
        self.rows.append(bool(values["ft/b"]))


@needs_ref
def test_boolean_inputs_take_bool_signals_or_an_explicit_threshold():
    def loop(entry, dtype, values):
        tape = _Tape("tape")
        bus = Bus([_Source("src", "src/x", dtype, values),
                   FMUPlugin("ft", {"fmu": str(FT3), "inputs": {"Boolean_input": entry},
                                    "outputs": {"Boolean_output": "ft/b"}}), tape], 10**8, 3)
        return bus.run(), tape.rows

    report, rows = loop("src/x", "bool", [True, False, True, True])
    assert report.status == Status.OK and rows == [True, False, True, True]
    report, rows = loop({"signal": "src/x", "threshold": 0.5}, "float64", [0.2, 0.7, 0.5, 1.0])
    assert report.status == Status.OK and rows == [False, True, False, True]
    step = {"type": "step", "t_step": 0.15, "before": 0.0, "after": 0.4}  # a time function
    assert loop({"function": step}, "bool", [True] * 4)[1] == [False, False, True, True]
    assert loop({"function": step, "threshold": 0.5}, "bool", [True] * 4)[1] == [False] * 4
    # a float signal on a Boolean input without threshold: a wiring problem at build (check)
    with pytest.raises(BusBuildError, match="type mismatch: 'src/x' \\(float64\\) of 'src' "
                                            "feeds the boolean input 'src/x' of 'ft'"):
        loop("src/x", "float64", [0.2, 0.7, 0.5, 1.0])


@needs_ref
def test_feedthrough_override_for_fmus_without_dependencies():
    stair = REF / "fmi3" / "Stair.fmu"  # <Output> without dependencies: feedthrough assumed
    assert FMUPlugin("s", {"fmu": str(stair), "outputs": {"counter": "s/c"}}).spec() \
        .feedthrough == {"s/c": True}
    assert FMUPlugin("s", {"fmu": str(stair), "outputs": {
        "counter": {"signal": "s/c", "feedthrough": False}}}).spec().feedthrough == {"s/c": False}


class _Skewed(FMUPlugin):
    """Passes a wrong communication point from t = 0.5 s: the FMU returns an error."""

    def do_step(self, t_ns, dt_ns):
        return super().do_step(t_ns + (10**9 if t_ns >= 500_000_000 else 0), dt_ns)


@needs_ref
@pytest.mark.parametrize("version", [2, 3])
def test_the_root_cause_stays_the_error_after_a_failure(version):
    # FMI allows only free (or reset) after an error: no later fmiXTerminate error replaces it
    plugin = _Skewed("dq", {"fmu": str(REF / f"fmi{version}" / "Dahlquist.fmu"),
                            "outputs": {"x": "dq/x"}})
    report = Bus([plugin], 100_000_000, 20).run()
    expected = (f"plugin 'dq' failed in do_step at tick 5 (t = 0.5 s): FMIError: FMU 'dq': "
                f"fmi{version}DoStep returned ERROR: Expected currentCommunicationPoint = 0.5 "
                "but was 1.5.")
    assert report.status == Status.FAILED
    assert [str(e) for e in report.errors] == [expected]
    assert report.plugins["dq"].message == expected


# ---------------------------------------------------------------------------- fmu-info
@needs_ref
def test_fmu_info_lists_variables_with_causality_type_unit_and_start():
    text = format_info(BALL3)
    assert text.splitlines()[:6] == [
        "model: BouncingBall", "FMI: 3.0", "interfaces: co-simulation, model exchange",
        "default experiment: start 0, stop 3, step 1e-2",
        "capabilities: canGetAndSetFMUstate, canSerializeFMUstate",
        "unit definitions: m = 1 SI; m/s = 1 SI; m/s2 = 1 SI"]
    rows = {r["name"]: r for r in describe(BALL3).variables}
    assert rows["h"] == {"name": "h", "causality": "output", "variability": "continuous",
                         "type": "Float64", "unit": "m", "start": "1",
                         "use": "outputs: start_values:"}
    assert rows["v_min"]["use"] == "-" and rows["g"]["start"] == "-9.81"
    ss = {r["name"]: r for r in describe(SS3).variables}
    assert (ss["A"]["type"], ss["A"]["start"]) == ("Float64[3,3]", "[1 0 0 0 1 0 0 0 1]")
    ft = {r["name"]: r for r in describe(FT2).variables}
    assert ft["String_input"]["use"] == "not on the bus (String)"
    clocks = format_info(REF / "fmi3" / "Clocks.fmu")
    assert "refused by the fmu plugin: Clocks.fmu: the FMU has no co-simulation interface " \
        "(it offers scheduled execution only)" in clocks
    only_inputs = format_info(FT2, causality="input").splitlines()
    assert [line.split()[0] for line in only_inputs[only_inputs.index("") + 2:]] == [
        "Float64_continuous_input", "Float64_discrete_input", "Int32_input", "Boolean_input",
        "String_input", "Enumeration_input"]


@needs_ref
def test_fmu_info_command_prints_and_fails_cleanly(capsys, tmp_path):
    import typer

    fmu_info(BALL3, None)
    assert capsys.readouterr().out.startswith("model: BouncingBall\n")
    bad = tmp_path / "bad.fmu"
    bad.write_bytes(b"not a zip")
    with pytest.raises(typer.Exit) as exit_info:
        fmu_info(bad, None)
    assert exit_info.value.exit_code == 2
    assert capsys.readouterr().err.startswith(f"{bad}: cannot read the model description:")


def test_a_default_instance_points_to_fmu_info():
    # what `vortexhub plugins` prints for the fmu plugin (it builds a default instance)
    with pytest.raises(ValueError, match="`vortexhub fmu-info PATH` lists an FMU's variables"):
        FMUPlugin("fmu")
