"""Helpers for the tests that drive shipped FMUs through ``adapters/fmi.py`` directly."""

import math

import numpy as np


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
