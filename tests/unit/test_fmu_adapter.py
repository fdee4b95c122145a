"""adapters/fmi.py against the shipped test FMUs (built from C at test time), FMI 2 and FMI 3."""

import logging
import math

import numpy as np
import pytest

from vortexhub.adapters.fmi import FMU, FMIError, read_model_info

VERSIONS = (2, 3)



def _smd_analytic(t, m, c, k, x0, v0, force):
    """Underdamped m x'' + c x' + k x = F, F constant: closed form x(t), v(t)."""
    wn = math.sqrt(k / m)
    zeta = c / (2.0 * math.sqrt(k * m))
    wd = wn * math.sqrt(1.0 - zeta**2)
    xs = force / k
    a, b = x0 - xs, (v0 + zeta * wn * (x0 - xs)) / wd
    decay = np.exp(-zeta * wn * t)
    x = xs + decay * (a * np.cos(wd * t) + b * np.sin(wd * t))
    v = decay * ((-zeta * wn * a + wd * b) * np.cos(wd * t)
                 + (-zeta * wn * b - wd * a) * np.sin(wd * t))
    return x, v


def _start(fmu, **params):
    fmu.setup_experiment(0.0)
    fmu.enter_initialization_mode()
    if params:
        fmu.set_real(list(params), list(params.values()))
    fmu.exit_initialization_mode()


@pytest.mark.parametrize("version", VERSIONS)
def test_smd_matches_the_analytic_step_response(fmus, version):
    # Reference: closed-form solution of the linear ODE. The FMU's step is the exact matrix
    # exponential of the system with F held, so only rounding separates the two (~1e-15);
    # 1e-6 [m, m/s] is the requirement.
    m, c, k, x0, v0, force, h = 2.0, 0.8, 50.0, 0.1, -0.3, 7.0, 0.01
    with FMU(fmus["smd", version], "plant") as fmu:
        _start(fmu, m=m, c=c, k=k, x0=x0, v0=v0)
        fmu.set_real(["F"], [force])
        xs, vs = [fmu.get_real(["x"])[0]], [fmu.get_real(["v"])[0]]
        for i in range(500):
            assert not fmu.do_step(i * h, h).terminate
            x, v = fmu.get_real(["x", "v"])
            xs.append(x)
            vs.append(v)
        assert fmu.get_integer(["n_steps"]) == [500]
        fmu.terminate()
    x_ref, v_ref = _smd_analytic(np.arange(501) * h, m, c, k, x0, v0, force)
    np.testing.assert_allclose(xs, x_ref, rtol=0, atol=1e-6)
    np.testing.assert_allclose(vs, v_ref, rtol=0, atol=1e-6)
    assert np.max(np.abs(np.array(xs) - x_ref)) < 1e-12  # pinned: the step is exact


@pytest.mark.parametrize("version", VERSIONS)
def test_acceleration_output_follows_the_input_at_once(fmus, version):
    with FMU(fmus["smd", version]) as fmu:
        _start(fmu, m=2.0, c=0.0, k=10.0, x0=0.5)
        fmu.set_real(["F"], [3.0])
        assert fmu.get_real(["a"]) == [pytest.approx((3.0 - 10.0 * 0.5) / 2.0, abs=1e-15)]


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("serialized", [False, True])
def test_checkpoint_step_restore_step_is_identical(fmus, version, serialized):
    with FMU(fmus["smd", version]) as fmu:
        _start(fmu, x0=0.2)
        fmu.set_real(["F"], [1.5])
        for i in range(10):
            fmu.do_step(i * 0.01, 0.01)
        state = fmu.get_state()
        if serialized:
            data = fmu.serialize_state(state)
            fmu.free_state(state)
            assert isinstance(data, bytes) and len(data) > 0
        first = []
        for i in range(10, 30):
            fmu.do_step(i * 0.01, 0.01)
            first.append(fmu.get_real(["x", "v", "a"]))
        if serialized:
            state = fmu.deserialize_state(data)
        fmu.set_state(state)
        fmu.free_state(state)
        second = []
        for i in range(10, 30):
            fmu.do_step(i * 0.01, 0.01)
            second.append(fmu.get_real(["x", "v", "a"]))
        assert first == second
        assert fmu.get_integer(["n_steps"]) == [30]


@pytest.mark.parametrize("version", VERSIONS)
def test_error_status_names_fmu_function_and_status(fmus, version, caplog):
    with FMU(fmus["smd", version], "wing_structure") as fmu:
        _start(fmu, fail_at_time=0.025)
        fmu.do_step(0.0, 0.01)
        fmu.do_step(0.01, 0.01)
        with caplog.at_level(logging.ERROR), pytest.raises(FMIError) as info:
            fmu.do_step(0.02, 0.01)
    err = info.value
    assert (err.fmu, err.function, err.status, err.status_name) == \
        ("wing_structure", f"fmi{version}DoStep", 3, "ERROR")
    assert str(err) == (f"FMU 'wing_structure': fmi{version}DoStep returned ERROR: "
                        "fail_at_time = 0.025 s reached: failing on purpose in the step from "
                        "t = 0.02 s")
    # the FMU's own log message went to Python logging, under the instance's logger
    assert any(r.name == "vortexhub.fmu.wing_structure" and r.levelno == logging.ERROR
               and "fail_at_time" in r.getMessage() for r in caplog.records)


@pytest.mark.parametrize("version", VERSIONS)
def test_termination_request_is_a_result_not_an_error(fmus, version):
    with FMU(fmus["pid", version]) as fmu:
        _start(fmu, terminate_at_time=0.03)
        results = [fmu.do_step(i * 0.01, 0.01) for i in range(3)]
    assert [r.terminate for r in results] == [False, False, True]
    assert results[-1].time == pytest.approx(0.03, abs=1e-15)
    assert results[-1].message.startswith("terminate_at_time = 0.03 s reached")


@pytest.mark.parametrize("version", VERSIONS)
def test_pid_integer_and_boolean_variables(fmus, version):
    # discrete PID (C source): u_{k+1} = kp e_k + ki I_{k+1} + kd D_k, I_{k+1} = I_k + e_k h
    with FMU(fmus["pid", version]) as fmu:
        _start(fmu, kp=2.0, ki=3.0, u_start=-1.0)
        assert fmu.get_real(["u"]) == [-1.0]
        assert fmu.get_boolean(["enable"]) == [True]
        fmu.set_real(["setpoint", "measurement"], [1.0, 0.25])
        fmu.do_step(0.0, 0.1)
        assert fmu.get_real(["u"])[0] == pytest.approx(2.0 * 0.75 + 3.0 * 0.075, abs=1e-14)
        fmu.set_boolean(["enable"], [False])
        fmu.do_step(0.1, 0.1)
        assert fmu.get_real(["u"]) == [-1.0]
        assert fmu.get_integer(["n_steps"]) == [2]
        with pytest.raises(KeyError, match="has no variable 'kpp'"):
            fmu.get_real(["kpp"])


@pytest.mark.parametrize("version", VERSIONS)
def test_model_info(fmus, version):
    smd = read_model_info(fmus["smd", version])
    assert smd.fmi_version == version
    assert smd.names("input") == ["F"]
    assert smd.output_dependencies == {"x": [], "v": [], "a": ["F"], "n_steps": []}
    assert smd.variables["F"].unit == "N" and smd.variables["a"].unit == "m/s2"
    assert smd.can_get_set_state and smd.can_serialize_state
    assert not smd.depends_on_inputs("x") and smd.depends_on_inputs("a")
    pid = read_model_info(fmus["pid", version])
    assert pid.names("input") == ["setpoint", "measurement", "enable"]
    assert not pid.depends_on_inputs("u")
