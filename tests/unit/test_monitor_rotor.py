"""The rotor monitor on a real bus, fed by a scripted engine with known rotor histories.

References: the scripted histories themselves. The figures must equal numpy's mean/std over
the samples of the last ``average_revs`` revolutions, picked here by tick (36 ticks per
revolution, so the window is the last 72 ticks), to round-off (1e-12 relative). The loading is
linear in r/R, so linear interpolation is exact and the RMS difference against a reference
made of that line plus known offsets is the RMS of the offsets (1e-12). The copied URANS thrust
history must give the URANS CT its source reports (0.071; tolerance 2 %, the last-revolution
mean of a digitised file).
"""

import logging
import math

import numpy as np
import pytest
from pydantic import ValidationError

from vortexhub.core.bus import Bus, BusBuildError, Plugin, PluginSpec, Status
from vortexhub.core.bus.time import to_ns
from vortexhub.core.config.vehicle import resolve_data_path
from vortexhub.plugins.monitors.rotor import ARRAYS, SCALARS, RotorMonitor, rotor_signal

RPM = 600.0  # n = 10 rev/s
N_REV = RPM / 60.0
TICKS_PER_REV = 36
DT = 1.0 / (N_REV * TICKS_PER_REV)  # 10 deg of azimuth per tick
RHO, D = 1.2, 0.24
R = D / 2
R_SPAN = np.linspace(0.1, 0.95, 12) * R  # element radii [m]
A_NP, B_NP = 20.0, 1.5  # np = A x + B [N/m], x = r/R (window mean)


def ct_of(k, psi):
    return 0.07 + 0.002 * np.sin(3 * psi) + 1e-5 * k


def cq_of(k, psi):
    return 0.006 + 0.0003 * np.cos(psi) - 2e-7 * k


class ScriptedRotors(Plugin):
    """Publishes every rotor signal of the given rotors; ``asym`` modulates the blade loading
    over the revolution by (1 + asym sin psi) (a rotor at incidence)."""

    def __init__(self, name, rotors=("rotor",), asym=0.1):
        super().__init__(name)
        self.rotors, self.asym = rotors, asym

    def spec(self):
        outs = [rotor_signal(r, q) for r in self.rotors for q in (*SCALARS, *ARRAYS)]
        return PluginSpec(outputs=outs, feedthrough=False)

    def initialize(self, t_ns):
        self.k = 0

    def get_outputs(self):
        out = {}
        for i, r in enumerate(self.rotors):
            k, psi = self.k, 2 * np.pi * self.k / TICKS_PER_REV + 0.3 * i
            ct, cq = ct_of(k, psi), cq_of(k, psi)
            cp = 2 * np.pi * cq
            thrust = ct * RHO * N_REV**2 * D**4
            torque = cq * RHO * N_REV**2 * D**5
            x = R_SPAN / R
            np_span = (A_NP * x + B_NP) * (1 + self.asym * np.sin(psi))
            out |= {f"aero/{r}/{q}": v for q, v in {
                "thrust": thrust, "torque": torque, "power": torque * 2 * np.pi * N_REV,
                "CT": ct, "CQ": cq, "CP": cp, "eta": 0.01 * ct / cp,
                "FM": ct**1.5 / (cp * math.sqrt(np.pi / 2)), "J": 0.01, "rpm": RPM,
                "azimuth": psi, "r_span": R_SPAN, "np_span": np_span, "tp_span": 0.1 * np_span,
                "thrust_blades": [thrust / 2, thrust / 2]}.items()}
        return out

    def do_step(self, t_ns, dt_ns):
        self.k += 1


def _run(tmp_path, config, steps=100, rotors=("rotor",), asym=0.1):
    mon = RotorMonitor("rotor_monitor", config)
    bus = Bus([ScriptedRotors("aero", rotors, asym), mon], to_ns(DT), steps, run_dir=tmp_path,
              case="test")
    report = bus.run()
    assert report.status == Status.OK, report.to_dict()
    return mon


def _window_ticks(steps, revs=2.0):
    """Ticks of the last ``revs`` revolutions, boundary excluded (by hand, in ticks)."""
    k = np.arange(steps + 1)
    return k[k > steps - revs * TICKS_PER_REV]


def test_figures_are_mean_and_std_over_the_last_revolutions(tmp_path):
    mon = _run(tmp_path, {"rotors": ["rotor"], "plots": False, "csv": False})
    k = _window_ticks(100)
    assert k.size == 2 * TICKS_PER_REV and k[0] == 29
    psi = 2 * np.pi * k / TICKS_PER_REV
    fig = mon.summary()
    ct, cq = ct_of(k, psi), cq_of(k, psi)
    assert fig["rotor/CT"] == pytest.approx(np.mean(ct), rel=1e-12)
    assert fig["rotor/CT_std"] == pytest.approx(np.std(ct), rel=1e-12)
    assert fig["rotor/CQ"] == pytest.approx(np.mean(cq), rel=1e-12)
    assert fig["rotor/CQ_std"] == pytest.approx(np.std(cq), rel=1e-12)
    assert fig["rotor/CP"] == pytest.approx(2 * np.pi * np.mean(cq), rel=1e-12)
    thrust = ct * RHO * N_REV**2 * D**4
    assert fig["rotor/thrust"] == pytest.approx(np.mean(thrust), rel=1e-12)
    assert fig["rotor/thrust_std"] == pytest.approx(np.std(thrust), rel=1e-12)
    fm = ct**1.5 / (2 * np.pi * cq * math.sqrt(np.pi / 2))
    assert fig["rotor/FM"] == pytest.approx(np.mean(fm), rel=1e-12)
    assert fig["rotor/J"] == pytest.approx(0.01, rel=1e-14)
    assert fig["rotor/rpm"] == pytest.approx(RPM, rel=1e-14)
    assert fig["rotor/revs"] == pytest.approx(100 / TICKS_PER_REV, rel=1e-12)
    assert fig["rotor/window_revs"] == 2.0
    for q in ("CT", "CQ", "CP", "eta", "FM", "thrust", "torque", "power"):
        assert f"rotor/{q}" in fig and f"rotor/{q}_std" in fig
    # one rotor: the unprefixed figures are the rotor's
    for key in ("CT", "CT_std", "CQ", "CP", "eta", "FM", "J"):
        assert fig[key] == fig[f"rotor/{key}"]
    # the tip radius from the coefficients, D = Q CT / (T CQ)
    assert mon.tip_radius("rotor") == pytest.approx(R, rel=1e-12)


def test_short_run_averages_over_what_exists_and_says_so(tmp_path, caplog):
    with caplog.at_level(logging.WARNING):
        mon = _run(tmp_path, {"rotors": ["rotor"], "average_revs": 3, "plots": False,
                              "csv": False}, steps=50)
        fig = mon.summary()
    k = np.arange(51)
    ct = ct_of(k, 2 * np.pi * k / TICKS_PER_REV)
    assert fig["rotor/CT"] == pytest.approx(np.mean(ct), rel=1e-12)
    assert fig["rotor/window_revs"] == pytest.approx(50 / TICKS_PER_REV, rel=1e-12)
    assert "fewer than average_revs = 3" in caplog.text


def test_two_rotors_are_prefixed_only(tmp_path):
    mon = _run(tmp_path, {"rotors": ["left", "right"], "average_revs": 1, "plots": False,
                          "csv": False}, steps=40, rotors=("left", "right"))
    fig = mon.summary()
    assert "CT" not in fig and "J" not in fig
    k = _window_ticks(40, 1.0)
    for i, r in enumerate(("left", "right")):
        psi = 2 * np.pi * k / TICKS_PER_REV + 0.3 * i
        assert fig[f"{r}/CT"] == pytest.approx(np.mean(ct_of(k, psi)), rel=1e-12)


def test_loading_rms_against_a_hand_computation(tmp_path):
    # reference = the window-mean line A x + B plus known offsets at stations inside the
    # computed range, and two stations outside it (not extrapolated, so not compared)
    x_in = np.array([0.2, 0.4, 0.55, 0.75, 0.9])
    off = np.array([0.3, -0.2, 0.1, 0.5, -0.4])
    x_ref = np.concatenate([[0.05], x_in, [0.99]])
    y_ref = np.concatenate([[7.0], A_NP * x_in + B_NP + off, [3.0]])
    ref = tmp_path / "loading.csv"  # no header, ", " separated as the URANS file
    ref.write_text("".join(f"{float(x)!r}, {float(y)!r}\n"
                           for x, y in zip(x_ref, y_ref, strict=True)))
    mon = _run(tmp_path, {"rotors": ["rotor"], "plots": False,
                          "reference": {"CT": 0.07, "CT_std": 0.002, "loading_csv": str(ref)}})
    fig = mon.summary()
    rms = math.sqrt(np.mean(off**2))
    assert fig["rotor/np_rms_diff"] == pytest.approx(rms, rel=1e-12)
    y_in = A_NP * x_in + B_NP + off
    assert fig["rotor/np_rms_rel"] == pytest.approx(rms / math.sqrt(np.mean(y_in**2)),
                                                    rel=1e-12)
    assert mon.loading_rms("rotor")[2] == 5
    assert fig["rotor/CT_err"] == pytest.approx((fig["rotor/CT"] - 0.07) / 0.07, rel=1e-12)
    # blade loading at 0.75 R: mean A 0.75 + B, modulated by 1 + 0.1 sin(psi) (10 deg steps
    # sample sin = +-1 exactly)
    assert fig["rotor/np75"] == pytest.approx(A_NP * 0.75 + B_NP, rel=1e-12)
    assert fig["rotor/np75_amp_rel"] == pytest.approx(0.1, rel=1e-12)
    data = mon.loading("rotor")
    np.testing.assert_allclose(data["np_span"], A_NP * R_SPAN / R + B_NP, rtol=1e-12)
    assert (tmp_path / "rotor_history.csv").read_text().count("\n") == 102
    assert "rotor,np_span," in (tmp_path / "rotor_loading.csv").read_text()


def test_plots_written(tmp_path):
    cfg = {"rotors": ["rotor"], "csv": False,
           "reference": {"CT": 0.072, "CT_std": 0.0018, "source": "Zawodny & Boyd (2016)",
                         "loading_csv": "data/dji9443_urans_loading_schenk2020.csv",
                         "thrust_history_csv": "data/dji9443_urans_thrust_schenk2020.csv",
                         "thrust_history_rpm": 5400}}
    _run(tmp_path, cfg)
    for name in ("rotor_CT_rotor.png", "rotor_loading_rotor.png", "rotor_azimuth_rotor.png",
                 "rotor_coefficients_rotor.png"):
        png = (tmp_path / "plots" / name).read_bytes()
        assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000, name


def test_no_azimuth_plot_in_axial_flow(tmp_path):
    mon = _run(tmp_path, {"rotors": ["rotor"], "csv": False}, steps=40, asym=0.0)
    assert mon.summary()["rotor/np75_amp_rel"] == pytest.approx(0.0, abs=1e-12)
    assert (tmp_path / "plots" / "rotor_CT_rotor.png").is_file()
    assert not (tmp_path / "plots" / "rotor_azimuth_rotor.png").exists()


def test_bad_config_is_reported(tmp_path):
    with pytest.raises(ValidationError, match="rotors"):
        RotorMonitor("m", {"rotors": []})
    with pytest.raises(ValidationError, match="rotors"):
        RotorMonitor("m", {})
    with pytest.raises(ValidationError, match="rotor listed twice"):
        RotorMonitor("m", {"rotors": ["a", "a"]})
    with pytest.raises(ValidationError, match=r"loading_csv[\s\S]*not found"):
        RotorMonitor("m", {"rotors": ["a"], "reference": {"loading_csv": "nowhere.csv"}})
    with pytest.raises(ValidationError, match=r"thrust_history_csv[\s\S]*not found"):
        RotorMonitor("m", {"rotors": ["a"], "reference": {"thrust_history_csv": "no.csv"}})
    bad = tmp_path / "bad.csv"
    bad.write_text("r,np\nx,y\n")
    with pytest.raises(ValidationError, match="loading_csv .*not a CSV of numbers"):
        RotorMonitor("m", {"rotors": ["a"], "reference": {"loading_csv": str(bad)}})
    with pytest.raises(ValidationError, match="tip_radius: b is not in rotors"):
        RotorMonitor("m", {"rotors": ["a"], "tip_radius": {"b": 0.1}})
    with pytest.raises(ValidationError, match="average_revs"):
        RotorMonitor("m", {"rotors": ["a"], "average_revs": 0})
    # a rotor the engine does not have: its inputs are unconnected, a build error
    mon = RotorMonitor("m", {"rotors": ["rear"]})
    bus = Bus([ScriptedRotors("aero", ("front",)), mon], to_ns(DT), 3)
    with pytest.raises(BusBuildError, match="'aero/rear/CT' of 'm' is not connected"):
        bus.build()


def test_packaged_references_load():
    from vortexhub.plugins.monitors.rotor import RotorReference

    ref = RotorReference(loading_csv="data/dji9443_urans_loading_schenk2020.csv",
                         thrust_history_csv="data/dji9443_urans_thrust_schenk2020.csv")
    x, y = ref.loading()
    assert x.size == 15 and 0 < x[0] < x[-1] < 1 and y.max() == pytest.approx(17.61, abs=0.01)
    t, thrust = ref.thrust_history()
    last_rev = t > t[-1] - 1 / 90.0
    ct = np.mean(thrust[last_rev]) / (1.071778 * 90.0**2 * 0.24**4)
    assert ct == pytest.approx(0.071, rel=0.02)
    exp = np.genfromtxt(resolve_data_path("data/dji9443_zawodny2016_CT_hover_5400rpm.csv"),
                        delimiter=",", names=True, dtype=None, encoding="utf-8")
    assert float(exp["CT_mean"]) == 0.072 and float(exp["CT_std"]) == 0.0018


def test_checkpoint_restore_round_trip(tmp_path):
    mon = _run(tmp_path, {"rotors": ["rotor"], "plots": False, "csv": False}, steps=40)
    before = mon.summary()
    state = mon.checkpoint()
    mon._t.clear()
    mon.restore(state)
    assert mon.summary() == before


def test_registered_as_rotor_monitor():
    from vortexhub.core.bus.registry import load_plugin_class

    assert load_plugin_class("rotor_monitor") is RotorMonitor
