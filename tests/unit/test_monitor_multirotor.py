"""The multirotor monitor against scripted signals whose figures are known by hand.

References (exact, written out here): the hover-trim speed of n isolated rotors,
``rpm = 60 sqrt(m g / (n rho CT D^4))``; the step-response definitions of
:mod:`vortexhub.plugins.fmu.metrics` applied to a scripted response y = 1 - exp(-t/tau) whose
10-90 % rise time is tau ln 9 (to the sampling interval, linear interpolation between samples);
mean speed, pitch and power over a trim window; the transition window's extremes of the
scripted altitude and pitch (written out in the test).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from vortexhub.core.bus import Bus, Plugin, PluginSpec, Signal, Status
from vortexhub.core.bus.time import to_ns
from vortexhub.core.signals import shared
from vortexhub.plugins.monitors.multirotor import G0, MultirotorMonitor

DT, STEPS = 1e-3, 2000
RHO, CT, D, MASS = 1.225, 0.07, 0.24, 1.2
TAU, T_STEP = 0.2, 0.5
ROTORS = ("r1", "r2", "r3", "r4")


class Scripted(Plugin):
    """A multirotor climbing 1 m at T_STEP (first-order response) while flying north at 3 m/s
    pitched -5 deg; rotor thrust wobbles +-2 % over the hover window."""

    def spec(self):
        outs = [shared("vehicle/position_N"), shared("vehicle/euler"), shared("vehicle/v_N"),
                Signal("ctrl/z_sp", "m", (), start=0.0),
                Signal("ctrl/pitch_sp", "rad", (), start=0.0)]
        outs += [Signal(f"aero/{r}/{q}", u, (), start=0.0) for r in ROTORS
                 for q, u in (("thrust", "N"), ("rpm", "rpm"), ("power", "W"), ("CT", "1"),
                              ("CQ", "1"), ("torque", "N*m"))]
        return PluginSpec(outputs=outs, feedthrough=False)

    def initialize(self, t_ns):
        self.k = 0

    def get_outputs(self):
        t = self.k * DT
        z = 0.0 if t < T_STEP else -(1.0 - math.exp(-(t - T_STEP) / TAU))
        n = 100.0
        thrust = CT * RHO * n ** 2 * D ** 4 * (1.0 + 0.02 * math.sin(2 * np.pi * 50 * t))
        cq = 0.004
        torque = cq * RHO * n ** 2 * D ** 5
        out = {"vehicle/position_N": np.array([3.0 * t, 0.0, z]),
               "vehicle/euler": np.array([0.0, math.radians(-5.0), 0.0]),
               "vehicle/v_N": np.array([3.0, 0.0, 0.0]),
               "ctrl/z_sp": 0.0 if t < T_STEP else -1.0,
               "ctrl/pitch_sp": 0.0 if t < T_STEP else math.radians(-2.0)}
        for r in ROTORS:
            out |= {f"aero/{r}/thrust": thrust, f"aero/{r}/rpm": 6000.0,
                    f"aero/{r}/power": 40.0, f"aero/{r}/CT": CT, f"aero/{r}/CQ": cq,
                    f"aero/{r}/torque": torque}
        return out

    def do_step(self, t_ns, dt_ns):
        self.k += 1


def _run(tmp_path, **config):
    cfg = {"rotors": list(ROTORS), "mass": MASS, "isolated_CT": CT, "rho": RHO,
           "hover": {"t0": 0.1, "t1": 0.5},
           "steps": {"alt": {"setpoint": "ctrl/z_sp", "axis": 2, "sign": -1,
                             "t_step": T_STEP, "t_end": 1.999}},
           "trim": [{"t0": 1.0, "t1": 1.5}], **config}
    mon = MultirotorMonitor("quad", cfg)
    report = Bus([Scripted("aero"), mon], to_ns(DT), STEPS, run_dir=tmp_path, case="t").run()
    assert report.status == Status.OK, report.to_dict()
    return mon, mon.summary()


def test_hover_trim_step_response_and_trim_figures(tmp_path):
    mon, fig = _run(tmp_path)
    iso = 60.0 * math.sqrt(MASS * G0 / (4 * RHO * CT * D ** 4))
    assert fig["hover_rpm"] == pytest.approx(6000.0, rel=1e-12)
    assert fig["hover_rpm_isolated"] == pytest.approx(iso, rel=1e-9)
    assert fig["hover_rpm_ratio"] == pytest.approx(6000.0 / iso, rel=1e-9)
    assert fig["hover_weight_N"] == pytest.approx(MASS * G0, rel=1e-12)
    # a 2 % sine sampled over 20 periods: std = 2 % / sqrt(2) of the mean
    assert fig["thrust_fluctuation_pct"] == pytest.approx(2.0 / math.sqrt(2.0), rel=2e-2)
    assert fig["alt_rise_time_s"] == pytest.approx(TAU * math.log(9.0), abs=2 * DT)
    assert fig["alt_overshoot_pct"] == 0.0
    assert fig["alt_steady_state_error_m"] == pytest.approx(math.exp(-(1.999 - T_STEP) / TAU),
                                                            rel=1e-2)
    assert fig["trim0_speed_mps"] == pytest.approx(3.0, rel=1e-12)
    assert fig["trim0_pitch_deg"] == pytest.approx(-5.0, rel=1e-12)
    assert fig["trim0_power_W"] == pytest.approx(160.0, rel=1e-12)
    for name in ("multirotor_position.png", "multirotor_rpm.png", "multirotor_trim.png"):
        assert (tmp_path / "plots" / name).stat().st_size > 0
    assert (tmp_path / "multirotor_history.csv").read_text().startswith("t,")


def test_a_step_after_the_run_is_left_out(tmp_path):
    _, fig = _run(tmp_path, steps={"late": {"setpoint": "ctrl/z_sp", "axis": 2, "sign": -1,
                                            "t_step": 5.0, "t_end": 6.0}})
    assert not any(k.startswith("late_") for k in fig)


def test_bad_windows_are_config_errors():
    with pytest.raises(ValueError, match="t1 = 0.1 s must be > t0 = 0.2 s"):
        MultirotorMonitor("quad", {"rotors": ["r1"], "mass": 1.0,
                                   "hover": {"t0": 0.2, "t1": 0.1}})
    with pytest.raises(ValueError, match="sign must be 1 or -1"):
        MultirotorMonitor("quad", {"rotors": ["r1"], "mass": 1.0, "steps": {
            "a": {"setpoint": "s/x", "axis": 2, "sign": 2, "t_step": 0.0, "t_end": 1.0}}})


def test_transition_window_figures(tmp_path):
    # Window [0.2, 1.999] s: the scripted altitude rises 1 - exp(-(1.999 - 0.5)/0.2) and never
    # sinks; pitch -5 deg throughout; against the set point (0, then -2 deg after T_STEP) the
    # largest |pitch - set point| is 5 deg; without a set point, against the pitch at t0: 0.
    _, fig = _run(tmp_path, transition={"t0": 0.2, "t1": 1.999,
                                        "pitch_setpoint": "ctrl/pitch_sp"})
    assert fig["transition_altitude_gain_m"] == pytest.approx(
        1.0 - math.exp(-(1.999 - T_STEP) / TAU), rel=1e-6)
    assert fig["transition_altitude_loss_m"] == 0.0
    assert fig["transition_pitch_min_deg"] == pytest.approx(-5.0, abs=1e-9)
    assert fig["transition_pitch_max_deg"] == pytest.approx(-5.0, abs=1e-9)
    assert fig["transition_peak_pitch_excursion_deg"] == pytest.approx(5.0, abs=1e-9)
    assert fig["transition_end_speed_mps"] == pytest.approx(3.0, rel=1e-12)
    assert (tmp_path / "plots" / "multirotor_transition.png").is_file()
    _, fig = _run(tmp_path, transition={"t0": 0.2, "t1": 1.999})
    assert fig["transition_peak_pitch_excursion_deg"] == pytest.approx(0.0, abs=1e-9)
