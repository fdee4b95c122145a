"""Schedules by phases (``schedule:`` of the prescribed plugin) against their tables.

References and tolerances:

- at the rows every function takes its table value exactly (to 1e-12, round-off of the cubic);
- ``linear`` between rows is numpy's ``interp`` of the table (1e-12); its rate the segment's
  secant slope (exact);
- ``smooth`` is the cubic Hermite interpolant with the Fritsch-Carlson slopes: the rows' rates
  are those of SciPy's ``PchipInterpolator`` inside the table and zero at the ends, the values
  in between those of SciPy's ``CubicHermiteSpline`` on the same slopes (1e-12); a two-row
  table is the smoothstep ``3u^2 - 2u^3`` (1e-14);
- the rate is checked by a central difference (h = 1e-6 s: error ~h^2 f''' ~ 1e-9, tolerance
  1e-6), continuity at the rows (C1) by one-sided differences (h = 1e-7, tolerance 1e-4 of
  the rate scale), the second derivative stays within the bound 6 |dv| / h^2 + 4 max|m| / h
  of each segment;
- integrals against ``scipy.integrate.quad`` (1e-9), the integrated position of the plugin
  against the closed form V (t1 - t0) / 2 of a smooth ramp (1e-12);
- bad tables: the message names the key (``plugins.kin.config.schedule``) and the row or
  column, asserted on the words users read.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.interpolate import CubicHermiteSpline, PchipInterpolator

from vortexhub.core.bus.harness import drive
from vortexhub.core.config import ConfigError, load_scenario
from vortexhub.core.kinematics.timefunc import time_function
from vortexhub.plugins.prescribed.maneuver import PrescribedManeuver

DEG = math.pi / 180
T = [0.0, 0.5, 1.5, 2.5, 3.5, 4.0]
COLUMNS = ["t", "tilt.main", "tilt.tandem", "rpm.main", "rpm.tandem", "collective.main",
           "velocity_N.0", "velocity_N.2", "pitch"]
ROWS = [
    [0.0, "90deg", "90deg", 1000, 750, "0deg", 0.0, 0.0, "0deg"],
    [0.5, "90deg", "90deg", 1000, 750, "0deg", 0.0, 0.0, "0deg"],
    [1.5, "70deg", "55deg", 1100, 825, "2deg", 4.0, 0.5, "-4deg"],
    [2.5, "30deg", "15deg", 850, 640, "6deg", 10.0, 0.3, "-2deg"],
    [3.5, "0deg", "0deg", 600, 450, "10deg", 15.0, 0.0, "0deg"],
    [4.0, "0deg", "0deg", 600, 450, "10deg", 15.0, 0.0, "0deg"],
]
SIGNAL = {"tilt.main": "vehicle/tilt/main", "tilt.tandem": "vehicle/tilt/tandem",
          "rpm.main": "vehicle/rpm/main", "rpm.tandem": "vehicle/rpm/tandem",
          "collective.main": "vehicle/collective/main"}


def _numbers(col: int) -> np.ndarray:
    out = []
    for row in ROWS:
        v = row[col]
        out.append(float(v[:-3]) * DEG if isinstance(v, str) else float(v))
    return np.array(out)


def _plugin(interpolation: str, **extra) -> PrescribedManeuver:
    return PrescribedManeuver("kin", {"schedule": {"columns": COLUMNS, "rows": ROWS,
                                                   "interpolation": interpolation}, **extra})


@pytest.mark.parametrize("interpolation", ["linear", "smooth"])
def test_values_at_the_rows_are_the_table(interpolation):
    fn = _plugin(interpolation).config.functions
    t = np.array(T)
    for j, col in enumerate(COLUMNS[1:], start=1):
        kind, _, member = col.partition(".")
        if kind == "velocity_N":
            f = fn.velocity_N[int(member)]
        elif kind == "pitch":
            f = fn.pitch
        else:
            f = getattr(fn, kind)[member]
        np.testing.assert_allclose(f.value(t), _numbers(j), rtol=0, atol=1e-12, err_msg=col)
    assert fn.velocity_N[1].value(1.0) == 0.0  # a component not in the table is zero
    assert fn.scheduled == set(COLUMNS[1:])


def test_linear_between_rows_is_interp_with_the_secant_rate():
    f = _plugin("linear").config.functions.rpm["main"]
    v = _numbers(3)
    t = np.linspace(-0.5, 4.5, 1001)
    np.testing.assert_allclose(f.value(t), np.interp(t, T, v), rtol=0, atol=1e-12)
    mid = 0.5 * (np.array(T[1:]) + np.array(T[:-1]))
    np.testing.assert_allclose(f.derivative(mid), np.diff(v) / np.diff(T), rtol=0, atol=1e-12)
    assert f.derivative(-1.0) == 0.0 and f.derivative(5.0) == 0.0


def test_smooth_is_the_monotone_hermite_cubic_with_zero_end_rates():
    for j in (1, 3, 6, 8):
        v = _numbers(j)
        f = time_function({"type": "table", "t": T, "values": list(v),
                           "interpolation": "smooth"})
        m = f.slopes()
        assert m[0] == 0.0 and m[-1] == 0.0
        np.testing.assert_allclose(m[1:-1], PchipInterpolator(T, v).derivative()(T)[1:-1],
                                   rtol=1e-12, atol=1e-12)
        t = np.linspace(0.0, 4.0, 2001)
        ref = CubicHermiteSpline(T, v, m)
        np.testing.assert_allclose(f.value(t), ref(t), rtol=0, atol=1e-12)
        np.testing.assert_allclose(f.derivative(t[1:-1]), ref.derivative()(t[1:-1]), rtol=0,
                                   atol=1e-9)
        # no overshoot: between two rows the values stay within theirs
        for a, b, va, vb in zip(T, T[1:], v, v[1:], strict=False):
            seg = f.value(np.linspace(a, b, 101))
            assert seg.min() >= min(va, vb) - 1e-12 and seg.max() <= max(va, vb) + 1e-12
        # held outside the table
        assert f.value(-3.0) == v[0] and f.value(9.0) == v[-1]


def test_two_rows_smooth_is_the_smoothstep():
    f = time_function({"type": "table", "t": [1.0, 3.0], "values": [2.0, -1.0],
                       "interpolation": "smooth"})
    t = np.linspace(1.0, 3.0, 41)
    u = (t - 1.0) / 2.0
    np.testing.assert_allclose(f.value(t), 2.0 - 3.0 * (3 * u**2 - 2 * u**3), rtol=0,
                               atol=1e-14)
    np.testing.assert_allclose(f.derivative(t), -3.0 * 6 * u * (1 - u) / 2.0, rtol=0,
                               atol=1e-14)


def test_smooth_rate_is_exact_continuous_and_its_change_bounded():
    v = _numbers(6)  # the velocity column: accelerations must stay finite
    f = time_function({"type": "table", "t": T, "values": list(v), "interpolation": "smooth"})
    h = 1e-6
    t = np.linspace(0.01, 3.99, 397)
    fd = (f.value(t + h) - f.value(t - h)) / (2 * h)
    np.testing.assert_allclose(f.derivative(t), fd, rtol=0, atol=1e-6)
    scale = np.max(np.abs(f.derivative(np.linspace(0, 4, 4001))))
    e = 1e-7
    for tr in T:  # C1: the rate from the left equals the rate from the right at every row
        left = f.derivative(tr - e)
        right = f.derivative(tr + e)
        assert abs(left - right) <= 1e-4 * scale, tr
    m = f.slopes()
    dt = 1e-5
    for a, b, va, vb, ma, mb in zip(T, T[1:], v, v[1:], m, m[1:], strict=False):
        hs = b - a
        bound = 6 * abs(vb - va) / hs**2 + 4 * max(abs(ma), abs(mb)) / hs
        tt = np.linspace(a + dt, b - dt, 200)
        acc = (f.derivative(tt + dt / 2) - f.derivative(tt - dt / 2)) / dt
        assert np.all(np.abs(acc) <= bound * (1 + 1e-6) + 1e-6)


@pytest.mark.parametrize("interpolation", ["linear", "smooth"])
def test_integrals_against_quadrature(interpolation):
    v = _numbers(6)
    f = time_function({"type": "table", "t": T, "values": list(v),
                       "interpolation": interpolation})
    for t0, t1 in ((-0.5, 4.5), (0.7, 2.2), (1.5, 1.5), (3.9, 6.0)):
        ref = quad(lambda x: float(f.value(x)), t0, t1, points=[p for p in T if t0 < p < t1],
                   limit=200, epsabs=1e-13)[0] if t1 > t0 else 0.0
        assert abs(float(f.integral(t0, t1)) - ref) <= 1e-9


def test_plugin_publishes_the_schedule_and_integrates_the_velocity():
    p = _plugin("smooth", roll="0.01*sin(t)")  # a per-key function next to the table
    outs = {s.name for s in p.spec().outputs}
    assert set(SIGNAL.values()) <= outs
    dt = 0.01
    res = drive(p, steps=400, dt=dt)
    t = res.times_s
    rows = [int(round(x / dt)) for x in T]
    for col, sig in SIGNAL.items():
        np.testing.assert_allclose(res.outputs[sig][rows], _numbers(COLUMNS.index(col)),
                                   rtol=0, atol=1e-12, err_msg=col)
    np.testing.assert_allclose(res.outputs["vehicle/euler"][:, 0], 0.01 * np.sin(t), atol=1e-15)
    # pitch from the table, its rate into omega_B (roll small: q ~ pitch rate)
    pitch = p.config.functions.pitch
    np.testing.assert_allclose(res.outputs["vehicle/euler"][:, 1], pitch.value(t), atol=1e-15)
    # position = exact integral of the velocity table; x after the last row:
    # sum over segments of h (v_i + v_i+1)/2 + h^2 (m_i - m_i+1)/12, + 15 m/s after 3.5 s
    f = p.config.functions.velocity_N[0]
    expect = float(f.integral(0.0, 4.0))
    np.testing.assert_allclose(res.outputs["vehicle/position_N"][400, 0], expect, rtol=0,
                               atol=1e-10)
    # a two-row smooth ramp 0 -> V over [t0, t1] covers V (t1 - t0) / 2
    ramp = PrescribedManeuver("kin", {"schedule": {
        "columns": ["t", "velocity_N.0"], "rows": [[1.0, 0.0], [3.0, 12.0]],
        "interpolation": "smooth"}})
    out = drive(ramp, steps=300, dt=0.01).outputs["vehicle/position_N"]
    np.testing.assert_allclose(out[300, 0], 12.0 * 2.0 / 2.0, rtol=0, atol=1e-12)


def _problems(config: dict) -> list[str]:
    scenario = {"case": "x", "run": {"dt": 0.1, "steps": 10},
                "plugins": {"kin": {"use": "prescribed", "config": config},
                            "log": {"enabled": False}}}
    with pytest.raises(ConfigError) as info:
        load_scenario(scenario)
    return [f"{p.path}: {p.message}" for p in info.value.problems]


KEY = "plugins.kin.config.schedule"


@pytest.mark.parametrize("schedule, expected", [
    ({"columns": ["t", "tilt.main"], "rows": [[0, 1], [0, 2]]},
     f"{KEY}: rows[1]: t = 0 s does not increase (rows[0] has t = 0 s)"),
    ({"columns": ["t", "tilt.main"], "rows": [[0, 1], [2, 2], [1, 3]]},
     f"{KEY}: rows[2]: t = 1 s does not increase (rows[1] has t = 2 s)"),
    ({"columns": ["t", "tilt.main", "rpm.main"], "rows": [[0, 1, 100], [1, 2]]},
     f"{KEY}: rows[1]: 2 values for 3 columns (t, tilt.main, rpm.main)"),
    ({"columns": ["t", "tlt.main"], "rows": [[0, 1]]},
     f"{KEY}: columns[1]: unknown target 'tlt.main': expected one of velocity_N.0|1|2"),
    ({"columns": ["t", "velocity_N.3"], "rows": [[0, 1]]},
     f"{KEY}: columns[1]: unknown target 'velocity_N.3'"),
    ({"columns": ["t", "rpm.main", "rpm.main"], "rows": [[0, 1, 1]]},
     f"{KEY}: columns[2]: 'rpm.main' is also columns[1]"),
    ({"columns": ["tilt.main", "t"], "rows": [[0, 1]]},
     f"{KEY}: columns[0] must be 't'"),
    ({"columns": ["t", "velocity_N.0", "position_N.2"], "rows": [[0, 1, 1]]},
     f"{KEY}: columns: velocity_N.* and position_N.* exclude each other"),
    ({"columns": ["t", "rpm.main"], "rows": [[0, 100], [1, -5]]},
     f"{KEY}: rows[1], column 'rpm.main': -5 rev/min is negative"),
    ({"columns": ["t", "tilt.main"], "rows": [[0, "90dg"]]},
     f"{KEY}.rows[0][1]: syntax error"),
])
def test_bad_tables_are_refused_naming_the_key_and_row(schedule, expected):
    problems = _problems({"schedule": schedule})
    assert any(p.startswith(expected) for p in problems), problems


@pytest.mark.parametrize("config, expected", [
    ({"tilt": {"main": 0.1}},
     "schedule column 'tilt.main' and the key tilt.main both give it"),
    ({"velocity_N": [1.0, 0.0, 0.0]},
     "schedule column 'velocity_N.0' and the key 'velocity_N' both give the velocity_N"),
    ({"pitch": "2deg"}, "schedule column 'pitch' and the key 'pitch' both give the pitch"),
    ({"position_N": [0.0, 0.0, 0.0]},
     "schedule columns velocity_N.* and the key 'position_N' exclude each other"),
])
def test_a_target_given_both_ways_is_refused(config, expected):
    schedule = {"columns": ["t", "tilt.main", "velocity_N.0", "pitch"],
                "rows": [[0, 0.0, 0.0, 0.0], [1, 0.5, 2.0, 0.1]]}
    problems = _problems({"schedule": schedule, **config})
    assert any(p == f"plugins.kin.config: {expected} (give it one way)"
               or p.startswith(f"plugins.kin.config: {expected}") for p in problems), problems


def test_per_key_functions_still_work_without_a_schedule():
    p = PrescribedManeuver("kin", {"tilt": {"w": "0.1*t"}, "collective": {"w": "2deg"},
                                   "rpm": {"w": 500}})
    res = drive(p, steps=10, dt=0.1)
    np.testing.assert_allclose(res.outputs["vehicle/tilt/w"], 0.1 * res.times_s, atol=1e-15)
    np.testing.assert_allclose(res.outputs["vehicle/collective/w"], 2 * DEG, atol=1e-15)
    np.testing.assert_allclose(res.outputs["vehicle/rpm/w"], 500.0)
