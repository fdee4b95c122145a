"""Step-response figures against the closed-form second-order system (Ogata §5-3)."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from vortexhub.plugins.fmu.metrics import step_response


def _second_order(t, zeta, wn):
    wd = wn * math.sqrt(1 - zeta**2)
    phi = math.acos(zeta)
    return 1.0 - np.exp(-zeta * wn * t) * np.sin(wd * t + phi) / math.sqrt(1 - zeta**2)


def test_underdamped_step_matches_the_closed_form():
    zeta, wn, t_step, r0, r1 = 0.3, 4.0, 0.5, 0.1, 0.6
    t = np.arange(0.0, 8.0, 1e-4)
    tau = np.clip(t - t_step, 0.0, None)
    y = r0 + (r1 - r0) * _second_order(tau, zeta, wn)
    r = np.where(t >= t_step, r1, r0)
    got = step_response(t, r, y)
    # references: overshoot exp(-pi zeta / sqrt(1 - zeta^2)); rise and settling times from the
    # closed form by root finding; sampling at 1e-4 s bounds the time errors to ~1e-4 s
    overshoot = 100 * math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2))
    t10 = brentq(lambda s: _second_order(np.array(s), zeta, wn) - 0.1, 1e-6, 0.5)
    t90 = brentq(lambda s: _second_order(np.array(s), zeta, wn) - 0.9, t10, 0.8)
    assert got["overshoot_pct"] == pytest.approx(overshoot, abs=1e-4)
    assert got["rise_time_s"] == pytest.approx(t90 - t10, abs=1e-6)
    assert got["step_time_s"] == pytest.approx(t_step, abs=1e-12)
    assert got["step_size"] == pytest.approx(r1 - r0, abs=1e-12)
    assert 0 < got["settling_time_s"] <= 4.0 / (zeta * wn) + 0.1  # envelope bound 4/(zeta wn)
    envelope = (r1 - r0) * math.exp(-zeta * wn * (t[-1] - t_step)) / math.sqrt(1 - zeta**2)
    assert abs(got["steady_state_error"]) <= envelope  # 1.3e-4 at the end of the record


def test_figures_that_are_never_reached_are_nan():
    t = np.linspace(0, 1, 101)
    r = np.where(t >= 0.2, 1.0, 0.0)
    y = 0.5 * np.clip(t - 0.2, 0, None)  # reaches 40 % only
    got = step_response(t, r, y)
    assert math.isnan(got["rise_time_s"]) and math.isnan(got["settling_time_s"])
    assert got["overshoot_pct"] == 0.0 and got["steady_state_error"] == pytest.approx(0.6)
    with pytest.raises(ValueError, match="the set point never changes"):
        step_response(t, np.zeros_like(t), y)
