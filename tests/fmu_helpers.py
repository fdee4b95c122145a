"""Helpers for the tests that drive shipped FMUs through ``adapters/fmi.py`` directly."""

import math

import numpy as np

from vortexhub.adapters.fmi import FMU


def start(fmu, reals=None, ints=None):
    """Set up ``fmu`` at t = 0, set the given real and integer start values in initialization
    mode, and leave it (the model derives its initial state there)."""
    fmu.setup_experiment(0.0)
    fmu.enter_initialization_mode()
    if reals:
        fmu.set_real(list(reals), list(reals.values()))
    if ints:
        fmu.set_integer(list(ints), list(ints.values()))
    fmu.exit_initialization_mode()


def second_order(t, wn, zeta):
    """Unit step response of y'' + 2 zeta wn y' + wn^2 y = wn^2 (underdamped) and its slope,
    at the times ``t`` [s] (the closed-loop references of the controller tests)."""
    wd = wn * math.sqrt(1.0 - zeta**2)
    decay = np.exp(-zeta * wn * t)
    y = 1.0 - decay * (np.cos(wd * t) + zeta / math.sqrt(1.0 - zeta**2) * np.sin(wd * t))
    dy = decay * wn / math.sqrt(1.0 - zeta**2) * np.sin(wd * t)
    return y, dy


def attitude_loop(path, h, t_end, angles0, setpoint, params, disturbance=(0.0, 0.0, 0.0)):
    """The ``quad_attitude`` FMU at ``path`` on I theta'' = tau + d per axis (decoupled, exact
    with tau held over the step h [s]): returns t [s], the angles (roll, pitch, yaw) [rad] at
    t (from ``angles0``) and the torques [N m] held over each step."""
    inertia = np.array([params["Ixx"], params["Iyy"], params["Izz"]])
    theta, omega = np.array(angles0, float), np.zeros(3)
    rows, torques = [theta.copy()], []
    with FMU(path, "att") as fmu:
        start(fmu, params)
        fmu.set_real(["roll_sp", "pitch_sp", "yaw_sp"], list(setpoint))
        for k in range(round(t_end / h)):
            fmu.set_real(["roll", "pitch", "yaw", "p", "q", "r"], [*theta, *omega])
            tau = np.array(fmu.get_real(["tau_x", "tau_y", "tau_z"]))
            alpha = (tau + disturbance) / inertia
            theta = theta + omega * h + 0.5 * alpha * h * h
            omega = omega + alpha * h
            fmu.do_step(k * h, h)
            rows.append(theta.copy())
            torques.append(tau)
        fmu.terminate()
    return np.arange(len(rows)) * h, np.array(rows), np.array(torques)
