"""The aero monitor's reference rows matched to the case's angle of attack (``alpha_column``).

References: the packaged Weber & Brebner Table 3 file itself (the rows at 4.2° must come out
exactly as the fixed filter ``where: {alpha_deg: 4.2}`` gives them; halfway between 2.1° and
4.2° the mean of the two rows), and the angle of attack of the engine's constant state,
atan2(V_z, V_x) in body axes, computed here by hand.
"""

import numpy as np
import pytest
from pydantic import ValidationError

from vortexhub.core.bus import Bus, Plugin, PluginSpec, Signal, Status
from vortexhub.core.bus.time import to_ns
from vortexhub.core.config.vehicle import resolve_data_path
from vortexhub.core.signals import shared
from vortexhub.plugins.monitors.aero import AeroMonitor
from vortexhub.plugins.monitors.reference import SpanwiseReference

TABLE = str(resolve_data_path("data/weber_table3_sectional_cl.csv"))
Y = np.linspace(-0.95, 0.95, 8)


def _ref(**kw):
    return SpanwiseReference(surface="wing", file=TABLE, x_column="y_over_semispan_2y_b",
                             y_column="cl", **kw)


def test_matched_rows_equal_the_fixed_filter():
    x, y = _ref(alpha_column="alpha_deg").points(4.2 + 1e-12)
    x0, y0 = _ref(where={"alpha_deg": 4.2}).points()
    assert np.array_equal(x, x0) and np.array_equal(y, y0) and x.size == 10


def test_interpolated_between_the_two_nearest_rows():
    ref = _ref(alpha_column="alpha_deg", alpha_match="interpolate")
    x, y = ref.points(3.15)
    x1, y1 = _ref(where={"alpha_deg": 2.1}).points()
    x2, y2 = _ref(where={"alpha_deg": 4.2}).points()
    common = np.intersect1d(x1, x2)  # 2.1 deg has a blank cell at 2y/b = 0.898
    assert np.array_equal(x, common) and 0.898 not in x
    assert y == pytest.approx(0.5 * (y1[np.isin(x1, common)] + y2[np.isin(x2, common)]),
                              rel=1e-14)
    assert np.array_equal(ref.points(4.2)[1], y2)  # a tabulated angle: the row itself


def test_unmatched_angles_are_refused_with_the_available_values():
    with pytest.raises(ValueError, match=r"weber_table3_sectional_cl.csv: no rows with "
                                         r"alpha_deg = 5 \(within 0.01 deg\); the file has "
                                         r"2.1, 4.2, 6.3, 8.4, 10.5"):
        _ref(alpha_column="alpha_deg").points(5.0)
    with pytest.raises(ValueError, match=r"alpha_deg = 12 is outside the tabulated angles "
                                         r"\(2.1, 4.2, 6.3, 8.4, 10.5\)"):
        _ref(alpha_column="alpha_deg", alpha_match="interpolate").points(12.0)
    with pytest.raises(ValueError, match="needs the case's angle of attack"):
        _ref(alpha_column="alpha_deg").points(None)
    with pytest.raises(ValidationError, match="in both 'where'"):
        _ref(alpha_column="alpha_deg", where={"alpha_deg": 4.2})
    with pytest.raises(ValueError, match="no column alpha"):
        _ref(alpha_column="alpha").points(4.2)


class Wing(Plugin):
    """Publishes a fixed cl_span over 2y/b (and, if asked, the engine's aero/alpha)."""

    def spec(self):
        outs = [Signal("aero/CL"), Signal("aero/wing/eta_span", "1", (8,)),
                Signal("aero/wing/cl_span", "1", (8,))]
        if self.config.get("alpha_rad") is not None:
            outs.append(shared("aero/alpha"))
        return PluginSpec(outputs=outs, feedthrough=False)

    def get_outputs(self):
        out = {"aero/CL": 0.2, "aero/wing/eta_span": Y, "aero/wing/cl_span": 0.25 + 0 * Y}
        if self.config.get("alpha_rad") is not None:
            out["aero/alpha"] = self.config["alpha_rad"]
        return out


def _monitor(tmp_path, ref, alpha_rad=None):
    mon = AeroMonitor("monitor", AeroMonitor.Config.model_validate(
        {"plots": False, "csv": False, "reference": [ref]}))
    bus = Bus([Wing("aero", {"alpha_rad": alpha_rad}), mon], to_ns(0.01), 4, run_dir=tmp_path)
    return bus, mon


REF = {"surface": "wing", "file": TABLE, "x_column": "y_over_semispan_2y_b", "y_column": "cl",
       "alpha_column": "alpha_deg"}


def test_monitor_matches_the_case_alpha(tmp_path):
    """The engine's aero/alpha (6.3 deg) selects the 6.3 deg row."""
    bus, mon = _monitor(tmp_path, REF, alpha_rad=np.radians(6.3))
    assert bus.run().status == Status.OK
    x, y = _ref(where={"alpha_deg": 6.3}).points()
    calc = np.interp(x, Y[Y > 0], np.full(4, 0.25))
    assert mon.summary()["wing/cl_span_rms"] == pytest.approx(
        np.sqrt(np.mean((calc - y) ** 2)), rel=1e-12)


def test_monitor_refuses_alpha_matching_without_an_engine_angle(tmp_path):
    bus, _ = _monitor(tmp_path, REF)
    report = bus.run()
    assert report.status != Status.OK
    assert "nothing publishes aero/alpha" in str(report.to_dict())


def test_monitor_logs_an_unmatched_alpha(tmp_path):
    bus, mon = _monitor(tmp_path, REF, alpha_rad=np.radians(5.0))
    assert bus.run().status == Status.OK
    assert "wing/cl_span_rms" not in mon.summary()
