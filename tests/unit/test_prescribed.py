"""The prescribed maneuver plugin, driven by the bus harness.

References: closed forms (constant velocity, the integral and derivative of a sine) and the
quaternion kinematics q_dot = 1/2 q ⊗ (0, omega_B) checked by a central difference of the
published attitudes (h = dt = 1e-4 s: truncation ~h^2 |omega|^3 ~ 1e-6 for these rates).
"""

import math
import re

import numpy as np
import pytest
from pydantic import ValidationError

from vortexhub.core import units
from vortexhub.core.bus.harness import drive
from vortexhub.core.kinematics import frames as fr
from vortexhub.plugins.prescribed.maneuver import PrescribedManeuver

DEG = math.pi / 180


def test_constant_velocity_maneuver():
    p = PrescribedManeuver("kin", {"velocity_N": [49.7, 0.0, -1.0],
                                   "position_N0": [1.0, 2.0, 3.0], "pitch": "4.2deg"})
    spec = p.spec()
    assert spec.inputs == [] and not spec.any_feedthrough
    res = drive(p, steps=200, dt=0.002)
    t = res.times_s
    assert len(t) == 201
    np.testing.assert_allclose(res.outputs["vehicle/position_N"],
                               np.array([1.0, 2.0, 3.0]) + np.outer(t, [49.7, 0.0, -1.0]),
                               rtol=0, atol=1e-11)
    np.testing.assert_allclose(res.outputs["vehicle/v_N"][-1], [49.7, 0.0, -1.0])
    np.testing.assert_allclose(res.outputs["vehicle/omega_B"], 0.0, atol=0)
    q = res.outputs["vehicle/q_NB"]
    np.testing.assert_allclose(q, np.broadcast_to(fr.quat_from_euler([0, 4.2 * DEG, 0]),
                                                  q.shape), atol=1e-15)
    np.testing.assert_allclose(res.outputs["vehicle/euler"][:, 1], 4.2 * DEG)


def test_sinusoidal_pitch_omega_is_the_analytic_derivative():
    amp, w = 1.4 * DEG, 157.0
    p = PrescribedManeuver("kin", {
        "velocity_N": [49.7, 0, 0],
        "pitch": {"type": "sine", "amplitude": "1.4deg", "omega": w, "offset": "4.2deg"}})
    res = drive(p, steps=100, dt=0.0005)
    t = res.times_s
    om = res.outputs["vehicle/omega_B"]
    np.testing.assert_allclose(om[:, 1], amp * w * np.cos(w * t), atol=1e-14)
    np.testing.assert_allclose(om[:, [0, 2]], 0.0, atol=1e-15)
    np.testing.assert_allclose(res.outputs["vehicle/euler"][:, 1],
                               4.2 * DEG + amp * np.sin(w * t), atol=1e-15)


def test_combined_attitude_satisfies_quaternion_kinematics():
    p = PrescribedManeuver("kin", {
        "roll": "0.3*sin(5*t)", "pitch": {"type": "sine", "amplitude": 0.2, "frequency": 1.5},
        "yaw": {"type": "linear", "slope": 0.8}})
    dt = 1e-4
    res = drive(p, steps=40, dt=dt)
    q = res.outputs["vehicle/q_NB"]
    om = res.outputs["vehicle/omega_B"]
    qdot_fd = (q[2:] - q[:-2]) / (2 * dt)
    np.testing.assert_allclose(qdot_fd, fr.quat_derivative(q[1:-1], om[1:-1]), atol=1e-6)
    # the published Euler angles and quaternion describe the same attitude
    np.testing.assert_allclose(fr.euler_from_quat(q), res.outputs["vehicle/euler"], atol=1e-12)


def test_sine_velocity_integrates_exactly_and_position_mode_differentiates():
    a, w = 2.0, 10.0
    vel = PrescribedManeuver("kin", {"velocity_N": [{"type": "sine", "amplitude": a, "omega": w},
                                                    "3 + t", 0.0]})
    res = drive(vel, steps=50, dt=0.01)
    t = res.times_s
    pos = res.outputs["vehicle/position_N"]
    np.testing.assert_allclose(pos[:, 0], a / w * (1 - np.cos(w * t)), atol=1e-13)
    np.testing.assert_allclose(pos[:, 1], 3 * t + t**2 / 2, atol=1e-13)  # Gauss-Legendre
    posm = PrescribedManeuver("kin", {"position_N": [
        {"type": "sine", "amplitude": a, "omega": w}, "3*t + t**2/2", -100.0]})
    res2 = drive(posm, steps=50, dt=0.01)
    np.testing.assert_allclose(res2.outputs["vehicle/v_N"][:, 0], a * w * np.cos(w * t),
                               atol=1e-13)
    np.testing.assert_allclose(res2.outputs["vehicle/v_N"][:, 1], 3 + t, atol=1e-13)
    np.testing.assert_allclose(res2.outputs["vehicle/position_N"][:, 2], -100.0)


def test_tilt_and_extra_signals():
    p = PrescribedManeuver("kin", {
        "tilt": {"canard": "2.1deg*sin(157*t)", "flap": {"type": "step", "t_step": 0.01,
                                                         "after": "5deg"}},
        "signals": {"ctrl/rpm_front": {"function": 5400, "unit": "1/min"}}})
    names = {s.name: s for s in p.spec().outputs}
    assert names["vehicle/tilt/canard"].unit == "rad" and names["vehicle/tilt/canard"].shape == ()
    assert names["ctrl/rpm_front"].unit == "1/min"
    res = drive(p, steps=30, dt=0.001)
    t = res.times_s
    np.testing.assert_allclose(res.outputs["vehicle/tilt/canard"],
                               2.1 * DEG * np.sin(157 * t), atol=1e-15)
    np.testing.assert_allclose(res.outputs["vehicle/tilt/flap"],
                               np.where(t < 0.01, 0.0, 5 * DEG))
    np.testing.assert_allclose(res.outputs["ctrl/rpm_front"], 5400.0)


def test_checkpoint_restore_resumes_the_same_trajectory():
    p = PrescribedManeuver("kin", {"velocity_N": ["1 + t", 0, 0]})
    p.initialize(0)
    for k in range(10):
        p.do_step(k * 1_000_000, 1_000_000)
    state = p.checkpoint()
    p.do_step(10_000_000, 1_000_000)
    after = p.get_outputs()["vehicle/position_N"].copy()
    p.restore(state)
    p.do_step(10_000_000, 1_000_000)
    np.testing.assert_array_equal(p.get_outputs()["vehicle/position_N"], after)
    assert after[0] == pytest.approx(0.011 + 0.011**2 / 2, abs=1e-15)


@pytest.mark.parametrize(
    ("config", "loc", "fragment"),
    [
        ({"pitch": {"type": "sinus", "amplitude": 1.0}}, "pitch",
         "Input tag 'sinus' found using 'type' does not match any of the expected tags: "
         "'constant', 'linear', 'ramp', 'sine', 'table', 'step', 'expr'"),
        ({"tilt": {"elevator": {"type": "cosine"}}}, "tilt.elevator", "Input tag 'cosine'"),
        ({"velocity_N": [1, 2, {"kind": "sine"}]}, "velocity_N.2",
         "Unable to extract tag using discriminator 'type'"),
        ({"roll": "sin(omega*t)"}, "roll", "unknown name 'omega' at column 5"),
        ({"velocity_N": [1, 2]}, "velocity_N", "Field required"),
        ({"velocity_N": [1, 0, 0], "position_N": [0, 0, 0]}, "",
         "give either 'velocity_N' or 'position_N', not both"),
        ({"position_N": [0, 0, 0], "position_N0": [1, 0, 0]}, "", "'position_N0' applies to"),
        ({"tilt": {"left wing": 0.0}}, "tilt", "tilt system name 'left wing'"),
        ({"signals": {"vehicle/v_N": {"function": 1}}}, "signals", "published by the plugin"),
        ({"pich": 0.1}, "pich", "Extra inputs are not permitted"),
    ],
)
def test_config_errors_name_key_and_expectation(config, loc, fragment):
    with pytest.raises(ValidationError) as err:
        PrescribedManeuver("kin", config)
    errors = err.value.errors()
    locs = [".".join(str(x) for x in e["loc"]) for e in errors]
    assert any(loc in loc_ for loc_ in locs), locs
    assert fragment in str(err.value)


def test_functions_undefined_during_the_run_are_reported_at_setup():
    p = PrescribedManeuver("kin", {"pitch": "0.1*sqrt(0.05 - t)", "tilt": {"flap": "1/(t - 0.02)"}})
    res = drive(p, steps=10, dt=0.01)
    assert res.report.status.name == "FAILED"
    msg = str(res.report.errors[0])
    assert "failed in setup" in msg
    assert "pitch: value is nan at t = 0.06 s" in msg
    assert "tilt.flap: value is inf at t = 0.02 s" in msg
    assert not any(m == "get_outputs" for _, m, _ in res.trace)


def test_pitching_about_the_nose_keeps_the_nose_on_its_path():
    # wing pitching 1.4° sin(157 t) about a nose 0.5 m ahead of the reference point, flying at
    # 49.7 m/s: the nose moves exactly with v_N; v_N of the reference point equals the central
    # difference of its position (h = 1e-5 s, truncation ~h^2 |d3x/dt3| ~ 1e-8 m/s)
    nose_B = np.array([0.5, 0.0, 0.0])
    p = PrescribedManeuver("kin", {"velocity_N": [49.7, 0, 0], "pivot_B": [0.5, 0, 0],
                                   "pitch": "4.2deg + 1.4deg*sin(157*t)"})
    h = 1e-5
    res = drive(p, steps=400, dt=h)
    t = res.times_s
    pos, q, v = (res.outputs[k] for k in ("vehicle/position_N", "vehicle/q_NB", "vehicle/v_N"))
    nose_N = pos + fr.rotate_B_to_N(q, np.broadcast_to(nose_B, pos.shape))
    np.testing.assert_allclose(nose_N, np.outer(t, [49.7, 0, 0]), atol=1e-12)
    np.testing.assert_allclose((pos[2:] - pos[:-2]) / (2 * h), v[1:-1], atol=1e-6)
    # the reference point behind the nose moves down (+z, NED) as the nose pitches up
    theta_dot = 1.4 * DEG * 157 * np.cos(157 * t)
    theta = 4.2 * DEG + 1.4 * DEG * np.sin(157 * t)
    np.testing.assert_allclose(v[:, 2], 0.5 * theta_dot * np.cos(theta), atol=1e-12)


def test_start_values_are_the_state_at_t0():
    p = PrescribedManeuver("kin", {"velocity_N": [3, 0, 0], "position_N0": [1, 2, 3],
                                   "pivot_B": [0.5, 0, 0], "pitch": "0.1 + sin(t)",
                                   "tilt": {"flap": "2deg"}})
    starts = {s.name: s.start_value() for s in p.spec().outputs}
    p.initialize(0)
    for name, value in p.get_outputs().items():
        np.testing.assert_array_equal(starts[name], value, err_msg=name)


def test_rpm_block_publishes_rotor_speeds_in_rev_per_min():
    # reference: the functions themselves (a constant and a ramp) at the grid times
    p = PrescribedManeuver("kin", {"rpm": {"front": 5400, "rear": "4000 + 2000*t"}})
    names = {s.name: s for s in p.spec().outputs}
    sig = names["vehicle/rpm/front"]
    assert (sig.unit, sig.shape, sig.frame) == ("rpm", (), None)
    assert names["vehicle/rpm/rear"].start_value() == pytest.approx(4000.0)
    res = drive(p, steps=20, dt=0.01)
    t = res.times_s
    np.testing.assert_allclose(res.outputs["vehicle/rpm/front"], 5400.0)
    np.testing.assert_allclose(res.outputs["vehicle/rpm/rear"], 4000 + 2000 * t, atol=1e-9)


def test_rpm_unit_is_an_angular_speed():
    # reference: 1 rev/min = 2π/60 rad/s (core/units.py); not the same unit as 1/min or rad/s
    factor, dims = units.parse("rpm")
    assert factor == pytest.approx(2 * math.pi / 60, rel=1e-15)
    assert dims == units.parse("rad/s")[1]
    assert not units.same("rpm", "1/min") and not units.same("rpm", "rad/s")


@pytest.mark.parametrize(
    ("config", "loc", "fragment"),
    [
        ({"rpm": {"front": -100}}, "rpm", "rpm.front: -100 rev/min is negative"),
        ({"rpm": {"front": "-5400"}}, "rpm", "rpm.front: -5400 rev/min is negative"),
        ({"rpm": {"left rotor": 100}}, "rpm", "rpm system name 'left rotor'"),
        ({"signals": {"vehicle/rpm/front": {"function": 1, "unit": "rpm"}}}, "signals",
         "published by the plugin"),
    ],
)
def test_rpm_config_errors(config, loc, fragment):
    with pytest.raises(ValidationError) as err:
        PrescribedManeuver("kin", config)
    locs = [".".join(str(x) for x in e["loc"]) for e in err.value.errors()]
    assert any(loc in loc_ for loc_ in locs), locs
    assert fragment in str(err.value)


def test_rpm_going_negative_is_reported_at_setup_and_at_run_time():
    # 1000 - 20000 t < 0 from t = 0.05 s: the first grid time past it is 0.06 s
    p = PrescribedManeuver("kin", {"rpm": {"front": "1000 - 20000*t"}})
    res = drive(p, steps=10, dt=0.02)
    assert res.report.status.name == "FAILED"
    msg = str(res.report.errors[0])
    assert "failed in setup" in msg and "rpm.front: -200 rev/min < 0 at t = 0.06 s" in msg
    assert not any(m == "get_outputs" for _, m, _ in res.trace)
    # past the setup grid (a continued run) the output itself refuses, naming the key
    q = PrescribedManeuver("kin", {"rpm": {"front": "1000 - 20000*t"}})
    q.initialize(0)
    assert float(q.get_outputs()["vehicle/rpm/front"]) == 1000.0
    q.do_step(0, 100_000_000)
    with pytest.raises(ValueError, match=r"rpm\.front: -1000 rev/min < 0 at t = 0.1 s"):
        q.get_outputs()


def test_schedules_for_free_flight_publish_no_state_and_rename_the_feed_forward():
    # state: false (an FDM owns the vehicle state): only the schedules, and publish_as moves a
    # function to another signal; the values are those of the functions (a linear table:
    # exact at every tick).
    p = PrescribedManeuver("sched", {
        "state": False,
        "schedule": {"columns": ["t", "tilt.main", "rpm.main", "collective.main", "pitch"],
                     "rows": [[0.0, "90deg", 1000, 0.0, 0.0], [1.0, "0deg", 600, "6deg",
                                                                "-4deg"]]},
        "publish_as": {"rpm.main": "ctrl/rpm_ff/main", "tilt.main": "ctrl/tilt_ff/main",
                       "pitch": "ctrl/pitch_sp"}})
    spec = p.spec()
    names = {s.name: s for s in spec.outputs}
    assert set(names) == {"ctrl/rpm_ff/main", "ctrl/tilt_ff/main", "ctrl/pitch_sp",
                          "vehicle/collective/main"}
    assert (names["ctrl/rpm_ff/main"].unit, names["ctrl/pitch_sp"].unit) == ("rpm", "rad")
    assert names["ctrl/rpm_ff/main"].start == 1000.0
    res = drive(p, steps=10, dt=0.1)
    t = res.times_s
    np.testing.assert_allclose(res.outputs["ctrl/rpm_ff/main"], 1000.0 - 400.0 * t, atol=1e-9)
    np.testing.assert_allclose(res.outputs["ctrl/tilt_ff/main"], (1 - t) * math.pi / 2,
                               atol=1e-12)
    np.testing.assert_allclose(res.outputs["ctrl/pitch_sp"], -4 * DEG * t, atol=1e-12)
    np.testing.assert_allclose(res.outputs["vehicle/collective/main"], 6 * DEG * t, atol=1e-12)


@pytest.mark.parametrize("config, fragment", [
    ({"state": False, "velocity_N": [1, 0, 0]}, "publishes no vehicle state"),
    ({"state": False, "pitch": "2deg"}, "'pitch' needs a signal in publish_as"),
    ({"publish_as": {"pitch": "ctrl/p"}}, "only with state: false"),
    ({"rpm": {"main": 900}, "publish_as": {"rpm.tail": "ctrl/x"}}, "not a function"),
    ({"rpm": {"main": 900}, "publish_as": {"rpm.main": "vehicle/euler"}}, "published otherwise"),
    ({"rpm": {"main": 900}, "publish_as": {"rpm.main": "rpm_ff"}}, "expected 'group/quantity'"),
    ({"rpm": {"a": 900, "b": 800}, "publish_as": {"rpm.a": "ctrl/x", "rpm.b": "ctrl/x"}},
     "two functions under one signal name"),
    ({"rpm": {"a": 900, "b": 800}, "publish_as": {"rpm.a": "vehicle/rpm/b"}},
     "two functions under one signal name"),
])
def test_free_flight_schedule_errors(config, fragment):
    with pytest.raises(ValidationError, match=re.escape(fragment)):
        PrescribedManeuver("sched", config)
