"""The aero monitor on a real bus, fed by a scripted engine with known histories.

Reference: the scripted histories themselves — the figures must equal numpy's mean/std over
the last ceil(0.1 * n) samples computed here independently, to round-off (1e-14).
"""

import csv
import math

import numpy as np
import pytest

from vortexhub.core.bus import Bus, Plugin, PluginSpec, Signal, Status
from vortexhub.core.bus.time import to_ns
from vortexhub.plugins.monitors.aero import AeroMonitor

N_SPAN = 8
Y = np.linspace(-1.0, 1.0, N_SPAN)


def cl_history(t):
    return 0.238 + 0.05 * np.exp(-t / 0.05) * np.cos(60 * t)


class ScriptedEngine(Plugin):
    """Publishes CL(t), CD = 0.005 + t, one surface 'wing' with an elliptic cl_span."""

    def spec(self):
        outs = [Signal("aero/CL"), Signal("aero/CD"), Signal("aero/wing/CL"),
                Signal("aero/wing/CD"), Signal("aero/tail/CL"),
                Signal("aero/force_B", "N", (3,), frame="B"),
                Signal("aero/n_particles"),
                Signal("aero/wing/y_span", "m", (N_SPAN,)),
                Signal("aero/wing/cl_span", "1", (N_SPAN,)),
                Signal("aero/wing/cd_span", "1", (N_SPAN,))]
        return PluginSpec(outputs=outs, feedthrough=False)

    def initialize(self, t_ns):
        self.t_ns = t_ns

    def get_outputs(self):
        t = self.t_ns / 1e9
        cl = cl_history(t)
        shape = np.sqrt(1 - (0.99 * Y) ** 2)
        return {"aero/CL": cl, "aero/CD": 0.005 + t, "aero/wing/CL": 0.9 * cl,
                "aero/wing/CD": 0.004, "aero/tail/CL": 0.1 * cl,
                "aero/force_B": [-t, 0.0, -100 * cl], "aero/n_particles": 10.0 * t,
                "aero/wing/y_span": Y, "aero/wing/cl_span": cl * shape * (1 + t),
                "aero/wing/cd_span": 0.01 * shape}

    def do_step(self, t_ns, dt_ns):
        self.t_ns = t_ns + dt_ns


def _run(tmp_path, steps=99, dt=0.002, config=None):
    mon = AeroMonitor("monitor", config)
    bus = Bus([ScriptedEngine("aero"), mon], to_ns(dt), steps, run_dir=tmp_path, case="test")
    report = bus.run()
    assert report.status == Status.OK, report.to_dict()
    return mon


def test_figures_are_means_over_the_last_ten_percent(tmp_path):
    mon = _run(tmp_path, config={"plots": False})
    t = np.arange(100) * 0.002  # ticks 0..99 observed
    np.testing.assert_allclose(mon.times_s, t, atol=1e-15)
    k = math.ceil(0.1 * 100)
    fig = mon.summary()
    cl = cl_history(t)[-k:]
    assert fig["CL"] == pytest.approx(np.mean(cl), abs=1e-14)
    assert fig["CL_std_last_10pct"] == pytest.approx(np.std(cl), abs=1e-14)
    assert fig["CD"] == pytest.approx(np.mean(0.005 + t[-k:]), abs=1e-14)
    assert fig["wing/CL"] == pytest.approx(0.9 * np.mean(cl), abs=1e-14)
    assert fig["wing/CD"] == pytest.approx(0.004, abs=1e-15)
    assert fig["tail/CL"] == pytest.approx(0.1 * np.mean(cl), abs=1e-14)
    assert fig["CL_min"] == pytest.approx(cl_history(t).min(), abs=1e-15)
    assert set(fig) == {"CL", "CD", "CL_std_last_10pct", "wing/CL", "wing/CD", "tail/CL",
                        "CL_min", "CL_max", "CD_min", "CD_max"}


def test_spanwise_arrays_discovered_and_averaged(tmp_path):
    mon = _run(tmp_path, config={"plots": False})
    assert mon.span_coord == {"wing": "y_span"}
    assert set(mon.sections["wing"]) == {"y_span", "cl_span", "cd_span"}
    data = mon.spanwise("wing")
    t = np.arange(100) * 0.002
    shape = np.sqrt(1 - (0.99 * Y) ** 2)
    np.testing.assert_allclose(data["last"]["cl_span"], cl_history(t[-1]) * shape * (1 + t[-1]))
    k = 10
    ref = np.mean([cl_history(s) * shape * (1 + s) for s in t[-k:]], axis=0)
    np.testing.assert_allclose(data["mean"]["cl_span"], ref, rtol=1e-13)
    np.testing.assert_allclose(data["mean"]["y_span"], Y)


def test_files_written_at_finalize(tmp_path):
    _run(tmp_path)
    with open(tmp_path / "monitor_history.csv") as fh:
        rows = list(csv.reader(fh))
    header = rows[0]
    assert header[:2] == ["tick", "t_s"]
    assert {"aero/CL", "aero/CD", "aero/wing/CL", "aero/force_B.z", "aero/n_particles"} <= set(
        header)
    assert len(rows) == 101
    i = header.index("aero/force_B.z")
    assert float(rows[-1][i]) == pytest.approx(-100 * cl_history(99 * 0.002), rel=1e-15)
    assert (tmp_path / "spanwise.csv").read_text().count("wing,cl_span") == 2
    for name in ("aero_coefficients.png", "spanwise_wing.png"):
        png = (tmp_path / "plots" / name).read_bytes()
        assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000


def test_options_and_no_run_dir():
    mon = AeroMonitor("monitor", {"last_fraction": 0.5, "plots": False, "span_coordinate": "eta"})
    bus = Bus([ScriptedEngine("aero"), mon], to_ns(0.01), 9, run_dir=None)
    assert bus.run().status == Status.OK
    t = np.arange(10) * 0.01
    assert mon.summary()["CL"] == pytest.approx(np.mean(cl_history(t[-5:])), abs=1e-14)
    assert mon.span_coord == {"wing": None}  # no array named 'eta' on this surface


def test_bad_config_is_reported():
    from pydantic import ValidationError

    with pytest.raises(ValidationError, match="last_fraction"):
        AeroMonitor("monitor", {"last_fraction": 0.0})
    with pytest.raises(ValidationError, match="Extra inputs are not permitted"):
        AeroMonitor("monitor", {"plot": True})


def test_without_aero_signals_summary_is_empty(tmp_path):
    class Nothing(Plugin):
        def spec(self):
            return PluginSpec(outputs=[Signal("other/x")], feedthrough=False)

        def get_outputs(self):
            return {"other/x": 1.0}

    mon = AeroMonitor("monitor")
    bus = Bus([Nothing("n"), mon], to_ns(0.01), 5, run_dir=tmp_path)
    assert bus.run().status == Status.OK
    assert mon.summary() == {}
    assert not (tmp_path / "plots").exists()
    assert not (tmp_path / "monitor_history.csv").exists()


def test_with_the_bus_harness():
    from vortexhub.core.bus.harness import drive

    mon = AeroMonitor("monitor", {"plots": False, "csv": False})
    res = drive(mon, inputs=lambda k, t: {"aero/CL": 0.2 + 0.001 * k, "aero/CD": 0.01},
                steps=19, dt=0.01)
    assert res.report.status == Status.OK
    assert [m for n, m, k in res.trace if k == 3] == ["observe"]
    fig = mon.summary()
    # 20 samples -> the last 2: CL = 0.218, 0.219
    assert fig["CL"] == pytest.approx(0.2185, abs=1e-14)
    assert fig["CL_std_last_10pct"] == pytest.approx(0.0005, abs=1e-14)
    assert fig["CD"] == pytest.approx(0.01, abs=1e-15)


def test_spanwise_reference_rms_and_overlay(tmp_path):
    # reference: points placed exactly on the last step's distribution plus a known offset, so
    # the RMS must equal the offset (linear interpolation is exact at the computed stations).
    t_end = 99 * 0.002
    shape = np.sqrt(1 - (0.99 * Y) ** 2)
    cl_last = cl_history(t_end) * shape * (1 + t_end)
    right = Y > 0
    rows = ["alpha,y,cl"] + [f"4.2,{float(y)!r},{float(c) + 0.01!r}"
                             for y, c in zip(Y[right], cl_last[right], strict=True)]
    rows += ["2.1,0.5,9.0"]  # another alpha: filtered out
    ref = tmp_path / "ref.csv"
    ref.write_text("\n".join(rows) + "\n")
    config = {"reference": [{"surface": "wing", "file": str(ref), "x_column": "y",
                             "y_column": "cl", "where": {"alpha": 4.2}}]}
    mon = _run(tmp_path, config=AeroMonitor.Config.model_validate(config))
    assert mon.summary()["wing/cl_span_rms"] == pytest.approx(0.01, rel=1e-9)
    assert (tmp_path / "plots" / "spanwise_wing.png").is_file()


def test_spanwise_reference_with_a_wrong_column_is_refused(tmp_path):
    ref = tmp_path / "ref.csv"
    ref.write_text("a,b\n1,2\n")
    config = AeroMonitor.Config.model_validate(
        {"reference": [{"surface": "wing", "file": str(ref), "x_column": "y", "y_column": "b"}]})
    with pytest.raises(ValueError, match="no column y"):
        config.reference[0].points()


def test_extremes_and_dominant_frequency(tmp_path):
    # CL(t) = 0.238 + 0.05 exp(-t/0.05) cos(60 t): after the transient the spectrum peaks at
    # 60/(2 pi) = 9.55 Hz; the resolution of 16x zero padding over 0.1..0.4 s is ~0.2 Hz.
    config = AeroMonitor.Config.model_validate({"spectra": [{"signal": "aero/CL",
                                                              "after": 0.1}]})
    mon = _run(tmp_path, steps=199, config=config)
    fig = mon.summary()
    t = np.arange(200) * 0.002
    assert fig["CL_max"] == pytest.approx(cl_history(t).max(), rel=1e-12)
    assert fig["CD_min"] == pytest.approx(0.005, rel=1e-12)
    assert fig["CL_dominant_hz"] == pytest.approx(60 / (2 * np.pi), abs=0.4)
