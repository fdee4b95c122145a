"""Forward flight of the quadrotor controllers: ``quad_position``'s acceleration feed-forward
and the attitude gains of ``configs/quadrotor_forward.yaml`` against their design.

Acceleration feed-forward (references: the law of docs/fmu.md; the cascade's steady ramp lag):
following a set point that accelerates at a (x_sp, vx_ff, ax_ff its exact integrals), the
position P / velocity P cascade without ax_ff needs a velocity error a/kp_vxy and so lags the
set point by a/(kp_xy kp_vxy); with ax_ff the lag is only the sampling's, O(a h).

In forward flight the front rotors gain thrust and the rear ones lose it, a nose-up pitching
moment that grows with speed (about 0.2-0.25 N m per m/s in the scenario's own run,
docs/multirotor.md "Status"). The attitude PID must carry it with its integral; with the FMU's
default integral limit (5 rad/s^2, 0.06 N m of pitch torque) the proportional term carried it
instead, and the pitch lagged its set point by 10-20 deg at 2.5-5 m/s.

References: the closed loop of I theta'' = tau + d under tau = I (kp e + ki E - kd q) has the
characteristic polynomial s^3 + kd s^2 + kp s + ki, whose roots the scenario's comment states
(omega_n 18 rad/s, zeta 0.7, a 3 1/s; kp rounded to 400, hence 0.5 %); a constant d is rejected
exactly (type 1 in the integral), and with the integral at its limit the steady error is
(d - I int_max)/(I kp) (the proportional term carries the rest).
"""

import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from fmu_helpers import attitude_loop
from fmu_helpers import start as start_fmu

from vortexhub.adapters.fmi import FMU

G = 9.80665
CONFIG = Path(__file__).resolve().parents[2] / "configs" / "quadrotor_forward.yaml"
D_PITCH = 1.25          # [N m] nose-up moment at 5 m/s (0.25 N m per m/s)


@pytest.fixture(scope="module")
def att_params():
    return yaml.safe_load(CONFIG.read_text())["plugins"]["att"]["config"]["parameters"]


@pytest.fixture(scope="module")
def attitude_fmu(shipped_fmu):
    return shipped_fmu("quad_attitude", 2)


@pytest.mark.parametrize("version", (2, 3))
def test_acceleration_feed_forward_tilts_the_thrust_by_itself(shipped_fmu, version):
    # on the set point at rest, yaw 0.3: a_N = 2, a_E = -1 only from the feed-forward
    with FMU(shipped_fmu("quad_position", version), "pos") as fmu:
        start_fmu(fmu, {"mass": 1.2})
        fmu.set_real(["yaw_sp", "ax_ff", "ay_ff"], [0.3, 2.0, -1.0])
        roll, pitch, thrust = fmu.get_real(["roll_cmd", "pitch_cmd", "thrust"])
        fmu.terminate()
    a_f = math.cos(0.3) * 2.0 + math.sin(0.3) * -1.0
    a_r = -math.sin(0.3) * 2.0 + math.cos(0.3) * -1.0
    e_pitch = math.atan2(-a_f, G)
    e_roll = math.atan2(a_r * math.cos(e_pitch), G)
    np.testing.assert_allclose([roll, pitch, thrust],
                               [e_roll, e_pitch, 1.2 * G / (math.cos(e_roll) * math.cos(e_pitch))],
                               rtol=1e-12)


def _ramp_lag(path, accel, with_ff, h=5e-4, t_end=3.0, kp_xy=2.0, kp_vxy=5.0):
    """A point mass whose horizontal acceleration is the commanded thrust tilt's, g tan(pitch)
    (attitude ideal, altitude held), following x_sp = a t^2 / 2; returns the lag x_sp - x."""
    x = v = 0.0
    lags = []
    with FMU(path, "pos") as fmu:
        start_fmu(fmu, {"kp_xy": kp_xy, "kp_vxy": kp_vxy, "ki_vxy": 0.0, "v_xy_max": 50.0,
                        "tilt_max": 1.2})
        for k in range(round(t_end / h)):
            t = k * h
            fmu.set_real(["x_sp", "vx_ff", "ax_ff", "x", "vx"],
                         [0.5 * accel * t * t, accel * t, accel if with_ff else 0.0, x, v])
            a = -G * math.tan(fmu.get_real(["pitch_cmd"])[0])
            x, v = x + v * h + 0.5 * a * h * h, v + a * h
            fmu.do_step(t, h)
            lags.append(0.5 * accel * (t + h) ** 2 - x)
        fmu.terminate()
    return np.array(lags)


def test_acceleration_feed_forward_removes_the_ramp_lag(shipped_fmu):
    path = shipped_fmu("quad_position", 2)
    lag = _ramp_lag(path, 5.0, with_ff=False)
    # the slowest pole of the cascade is -kp_xy: after 3 s the transient is e^-6 of a/(kp kp)
    assert lag[-1] == pytest.approx(5.0 / (2.0 * 5.0), rel=0.01)
    lag_ff = _ramp_lag(path, 5.0, with_ff=True)
    assert np.max(np.abs(lag_ff)) < 5.0 * 5e-4      # a h: the zero-order hold's lag


def _pitch_loop(path, params, pitch_sp, d, h=5e-4, t_end=4.0):
    """The pitch axis of ``attitude_loop`` from level, under a disturbance d [N m]: the pitch
    [rad] and the pitch torque [N m] after each step."""
    _, theta, tau = attitude_loop(path, h, t_end, (0.0, 0.0, 0.0), (0.0, pitch_sp, 0.0), params,
                                  disturbance=(0.0, d, 0.0))
    return theta[1:, 1], tau[:, 1]


def test_pitch_gains_place_the_stated_poles(att_params):
    wn, zeta, a = 18.0, 0.7, 3.0
    roots = np.roots([1.0, att_params["kd_pitch"], att_params["kp_pitch"], att_params["ki_pitch"]])
    wd = wn * math.sqrt(1.0 - zeta**2)
    expected = np.array([-a, -zeta * wn + 1j * wd, -zeta * wn - 1j * wd])
    np.testing.assert_allclose(np.sort_complex(roots), np.sort_complex(expected), rtol=5e-3)
    assert att_params["kp_roll"] == att_params["kp_pitch"]
    assert att_params["ki_roll"] == att_params["ki_pitch"]
    assert att_params["kd_roll"] == att_params["kd_pitch"]


def test_the_integral_carries_the_forward_flight_moment(attitude_fmu, att_params):
    theta, tau = _pitch_loop(attitude_fmu, att_params, -0.1, D_PITCH)
    # the slowest pole is -3 1/s: after 4 s the transient is e^-12 of its start
    assert theta[-1] == pytest.approx(-0.1, abs=1e-4)
    assert tau[-1] == pytest.approx(-D_PITCH, rel=1e-3)
    assert np.max(np.abs(tau)) <= att_params["tau_max_y"]


def test_the_default_integral_limit_leaves_the_pitch_lagging(attitude_fmu, att_params):
    params = {k: v for k, v in att_params.items() if k != "int_max"}   # FMU default: 5
    theta, _ = _pitch_loop(attitude_fmu, params, -0.1, D_PITCH)
    lag = (D_PITCH - params["Iyy"] * 5.0) / (params["Iyy"] * params["kp_pitch"])
    assert theta[-1] == pytest.approx(-0.1 + lag, rel=1e-3)
    assert math.degrees(lag) > 10.0
