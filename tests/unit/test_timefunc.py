"""Time functions of core.kinematics.timefunc: values, exact derivatives, integrals, errors.

References: closed forms written out in each test; derivatives also against a central
difference (h = 1e-6 s: truncation ~h^2 f''' and roundoff ~1e-16/h, so 1e-6 relative), and
integrals against scipy.integrate.quad (its own error estimate is < 1e-10).
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import BaseModel, ConfigDict, Field, ValidationError
from scipy.integrate import quad

from vortexhub.core.kinematics.timefunc import (
    Constant,
    Expr,
    ExpressionError,
    Sine,
    TimeFunction,
    compile_expression,
    parse_quantity,
    time_function,
)

DEG = math.pi / 180


def _fd(f, t, h=1e-6):
    return (f.value(t + h) - f.value(t - h)) / (2 * h)


SPECS = [
    {"type": "constant", "value": "4.2deg"},
    {"type": "linear", "offset": 1.0, "slope": -2.5},
    {"type": "ramp", "t_start": 0.1, "t_end": 0.4, "start": 1.0, "end": 3.0},
    {"type": "sine", "amplitude": "1.4deg", "omega": 157.0, "phase": 0.3, "offset": "4.2deg"},
    {"type": "sine", "amplitude": 2.0, "frequency": 3.0},
    {"type": "table", "t": [0.0, 0.2, 0.5], "values": [0.0, 2.0, -1.0]},
    {"type": "step", "t_step": 0.25, "before": 1.0, "after": -2.0},
    {"type": "expr", "expr": "4.2*deg + 1.4deg*sin(157*t + 0.3)"},
    {"type": "expr", "expr": "exp(-t)*cos(3*t)**2 + sqrt(1 + t**2) / (2 + tanh(t))"},
    {"type": "expr", "expr": "atan2(t, 1 + t) + t**t + clip(t, 0.1, 0.4) + max(t, 0.2, 0.3)"},
]


def test_values_against_closed_forms():
    t = np.array([0.0, 0.05, 0.1, 0.25, 0.4, 0.7])
    f = [time_function(s) for s in SPECS]
    np.testing.assert_allclose(f[0].value(t), 4.2 * DEG)
    np.testing.assert_allclose(f[1].value(t), 1.0 - 2.5 * t)
    np.testing.assert_allclose(f[2].value(t), [1, 1, 1, 2, 3, 3])
    np.testing.assert_allclose(f[3].value(t), 4.2 * DEG + 1.4 * DEG * np.sin(157 * t + 0.3))
    np.testing.assert_allclose(f[4].value(t), 2.0 * np.sin(2 * np.pi * 3.0 * t))
    np.testing.assert_allclose(f[5].value(t), [0, 0.5, 1, 1.5, 0, -1])
    np.testing.assert_allclose(f[6].value(t), [1, 1, 1, -2, -2, -2])
    np.testing.assert_allclose(f[7].value(t), f[3].value(t), rtol=1e-14)


@pytest.mark.parametrize("spec", SPECS, ids=lambda s: s["type"] + ":" + str(s.get("expr", ""))[:12])
def test_derivative_is_exact(spec):
    f = time_function(spec)
    # away from kinks (ramp/table/step corners, clip/max corners)
    t = np.array([0.03, 0.17, 0.33, 0.61, 0.9])
    np.testing.assert_allclose(f.derivative(t), _fd(f, t), rtol=1e-6, atol=1e-6)


@pytest.mark.parametrize("spec", SPECS, ids=lambda s: s["type"] + ":" + str(s.get("expr", ""))[:12])
def test_integral(spec):
    f = time_function(spec)
    # breakpoints given to quad so it resolves the kinks
    ref, _ = quad(lambda x: float(f.value(x)), 0.0, 0.9, points=[0.1, 0.2, 0.25, 0.3, 0.4, 0.5],
                  limit=200, epsabs=1e-12)
    n = 200 if isinstance(f, Expr) else 1  # Gauss-Legendre needs sub-intervals across kinks
    kw = {"n": n} if isinstance(f, Expr) else {}
    assert float(f.integral(0.0, 0.9, **kw)) == pytest.approx(ref, rel=1e-6, abs=1e-9)


def test_integral_outside_tables_and_ramps_holds_end_values():
    table = time_function({"type": "table", "t": [1.0, 2.0], "values": [3.0, 5.0]})
    assert float(table.integral(0.0, 3.0)) == pytest.approx(3.0 + 4.0 + 5.0)
    ramp = time_function({"type": "ramp", "t_start": 1.0, "t_end": 2.0, "start": 3.0, "end": 5.0})
    assert float(ramp.integral(0.0, 3.0)) == pytest.approx(12.0)
    one = time_function({"type": "table", "t": [1.0], "values": [7.0]})
    assert float(one.integral(0.0, 2.0)) == pytest.approx(14.0)
    assert float(one.derivative(1.5)) == 0.0


@settings(max_examples=60)
@given(st.floats(0.0, 1.0), st.floats(0.0, 1.0))
def test_integral_is_additive(a, b):
    f = time_function(SPECS[5])
    assert float(f.integral(0.0, a) + f.integral(a, b)) == pytest.approx(
        float(f.integral(0.0, b)), abs=1e-12)


def test_shorthands_and_units():
    assert isinstance(time_function(3), Constant)
    assert float(time_function("90deg").value(1.0)) == pytest.approx(math.pi / 2)
    assert isinstance(time_function("sin(t)"), Expr)
    assert parse_quantity("1.4deg") == pytest.approx(1.4 * DEG)
    assert parse_quantity("2.5e-1 rad") == pytest.approx(0.25)
    assert parse_quantity("2*pi") == pytest.approx(2 * math.pi)
    assert parse_quantity(0.5) == 0.5


def test_sine_frequency_and_omega_are_the_same_thing():
    a = time_function({"type": "sine", "amplitude": 1.0, "frequency": 25.0})
    b = time_function({"type": "sine", "amplitude": 1.0, "omega": 50 * math.pi})
    t = np.linspace(0, 0.1, 7)
    np.testing.assert_allclose(a.value(t), b.value(t), atol=1e-15)
    assert isinstance(a, Sine)


def test_scalar_in_scalar_out():
    f = time_function("t**2")
    assert np.ndim(f.value(0.5)) == 0
    assert float(f.derivative(0.5)) == pytest.approx(1.0)
    assert np.ndim(time_function(2.0).derivative(1.0)) == 0


def test_in_a_strict_scenario_model():
    class Maneuver(BaseModel):
        model_config = ConfigDict(extra="forbid")
        pitch: TimeFunction
        roll: TimeFunction = Field(default_factory=lambda: time_function(0.0))

    m = Maneuver.model_validate(
        {"pitch": {"type": "sine", "amplitude": "1.4deg", "frequency": 25, "offset": "4.2deg"}})
    assert float(m.pitch.value(0.0)) == pytest.approx(4.2 * DEG)
    assert float(m.roll.value(1.0)) == 0.0
    with pytest.raises(ValidationError) as err:
        Maneuver.model_validate({"pitch": {"type": "sinus", "amplitude": 1}})
    text = str(err.value)
    assert "pitch" in text
    assert "Input tag 'sinus' found using 'type' does not match any of the expected tags" in text
    assert "'sine'" in text and "'expr'" in text


@pytest.mark.parametrize(
    ("spec", "fragment"),
    [
        ({"type": "sine", "amplitude": 1.0}, "give exactly one of 'frequency' [Hz] or 'omega'"),
        ({"type": "sine", "amplitude": 1.0, "frequency": 1, "omega": 1}, "exactly one of"),
        ({"type": "sine", "amplitude": 1.0, "freq": 1}, "Extra inputs are not permitted"),
        ({"type": "ramp", "t_start": 1.0, "t_end": 1.0, "end": 1.0}, "t_end (1.0) must be greater"),
        ({"type": "table", "t": [0, 1], "values": [1]}, "'t' has 2 entries but 'values' has 1"),
        ({"type": "table", "t": [0, 1, 1], "values": [1, 2, 3]}, "strictly increasing"),
        ({"type": "constant", "value": "3*t"}, "time is not allowed in a constant: 't'"),
        ({"type": "step", "after": "2 furlongs"}, "syntax error"),
        ({"type": "step", "after": "1/0"}, "expression '1/0' evaluates to inf"),
        ({"type": "step", "after": "9**9**9"}, "evaluates to inf"),
        ("sin(tt)", "unknown name 'tt' at column 5 in expression 'sin(tt)'; allowed names: t,"),
    ],
)
def test_validation_errors(spec, fragment):
    with pytest.raises(ValidationError) as err:
        time_function(spec)
    assert fragment in str(err.value)


@pytest.mark.parametrize(
    ("source", "message"),
    [
        ("__import__('os').system('x')", 'unknown function "__import__(\'os\').system"'),
        ("eval('1')", "unknown function 'eval' at column 1 in expression \"eval('1')\"; "
                      "allowed functions: sin"),
        ("t % 2", "operator not allowed: '%' at column 3 in expression 't % 2'"),
        ("t // 2", "operator not allowed: '//' at column 3"),
        ("t.real", "construct not allowed: 't.real' at column 1"),
        ("[t]", "construct not allowed: '[t]'"),
        ("'t'", "literal not allowed: \"'t'\""),
        ("True", "literal not allowed: 'True'"),
        ("sin(t, 2)", "sin() takes 1 argument(s), got 2"),
        ("sin(x=t)", "keyword argument not allowed: 'x=t'"),
        ("t.__class__", "construct not allowed: 't.__class__'"),
        ("sin(t", "syntax error at column 4 in expression 'sin(t'"),
        ("", "empty expression"),
    ],
)
def test_expression_errors_name_the_token(source, message):
    with pytest.raises(ExpressionError) as err:
        compile_expression(source)
    assert message in str(err.value)


def test_expression_never_reaches_eval(monkeypatch):
    import builtins

    def forbidden(*a, **k):
        raise AssertionError("eval/exec called")

    monkeypatch.setattr(builtins, "eval", forbidden)
    monkeypatch.setattr(builtins, "exec", forbidden)
    f = compile_expression("1.4*deg*sin(157*t)")
    v, d = f(0.01)
    assert v == pytest.approx(1.4 * DEG * math.sin(1.57))
    assert d == pytest.approx(1.4 * DEG * 157 * math.cos(1.57))


def test_dump_and_validate_round_trip():
    for spec in SPECS:
        f = time_function(spec)
        dumped = f.model_dump(mode="json")
        assert time_function(dumped) == f
        if spec["type"] == "constant":
            assert dumped == {"type": "constant", "value": pytest.approx(4.2 * DEG)}
