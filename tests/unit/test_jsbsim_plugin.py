"""The ``jsbsim`` plugin on the bus: declared signals, the loop without delay, termination.

References: the closed-form trajectory under a constant force (x = a t^2 / 2 with the adapter's
known Adams-Bashforth-2 start-up offset), and for the aero-like feedthrough loop the exact
discrete solution of rectangular Euler under linear drag, v_n = v_0 (1 - c dt / m)^n, which a
one-step lag in the loop would break (it would follow v_{n+1} = v_n - c dt / m v_{n-1}).
"""

import numpy as np
import pytest
from pydantic import ValidationError

from vortexhub.adapters.jsbsim_aircraft import FLAT_RADIUS_FT, Units
from vortexhub.core.bus import Bus, BusBuildError, Plugin, PluginSpec, Signal, Status
from vortexhub.core.bus.harness import Recorder, drive
from vortexhub.core.bus.time import to_ns
from vortexhub.core.config.mass import MassProperties
from vortexhub.plugins.jsbsim.config import JSBSimConfig
from vortexhub.plugins.jsbsim.plugin import JSBSimPlugin

MASS = {"mass": 2.0, "principal": [0.1, 0.2, 0.3]}


def _fdm(**config):
    return JSBSimPlugin("fdm", {"mass": MASS, **config})


def test_spec_is_non_feedthrough_with_the_shared_state_signals():
    spec = _fdm(extra_forces=["prop/thrust_B"]).spec()
    assert spec.feedthrough is False
    outs = {s.name: s for s in spec.outputs}
    for name, unit, shape in [("vehicle/position_N", "m", (3,)), ("vehicle/q_NB", "1", (4,)),
                              ("vehicle/euler", "rad", (3,)), ("vehicle/v_N", "m/s", (3,)),
                              ("vehicle/omega_B", "rad/s", (3,)), ("fdm/alt", "m", ()),
                              ("fdm/v_B", "m/s", (3,)), ("fdm/airspeed", "m/s", ()),
                              ("fdm/alpha", "rad", ()), ("fdm/gamma", "rad", ()),
                              ("atmo/rho", "kg/m^3", ())]:
        assert (outs[name].unit, outs[name].shape) == (unit, shape)
    ins = {s.name: s for s in spec.inputs}
    assert ins["aero/force_B"].optional and ins["aero/moment_B"].optional
    assert not ins["prop/thrust_B"].optional and ins["prop/thrust_B"].unit == "N"


def test_constant_force_through_the_bus_gives_the_analytic_trajectory():
    m, dt, n, a = 2.0, 0.01, 100, 2.0
    fdm = _fdm(initial={"altitude": 500.0})
    res = drive(fdm, {"aero/force_B": np.array([m * a, 0.0, 0.0])}, steps=n, dt=dt)
    assert res.report.status == Status.OK
    t = res.times_s
    x = res.outputs["vehicle/position_N"][:, 0]
    v = res.outputs["vehicle/v_N"][:, 0]
    np.testing.assert_allclose(v, a * t, atol=1e-9)  # the load of t_k acts over [t_k, t_k+1]
    expected = np.where(t > 0, a * t**2 / 2 - a * dt**2 / 2, 0.0)  # AB2 start-up offset
    np.testing.assert_allclose(x, expected, atol=1e-9)
    g = res.outputs["fdm/alt"]
    # free fall in z over 1 s with the same start-up offset; g changes by 2 h / R = 1e-8 on the
    # 1e-9 ft flat-Earth sphere over the 4.9 m drop
    assert g[0] - g[-1] == pytest.approx(fdm.summary()["fdm_g_start_mps2"] / 2 * (1.0 - dt**2),
                                         rel=1e-7)


class LinearDrag(Plugin):
    """Aero-like feedthrough: force_B = -c v_B from the state at the same instant."""

    def __init__(self, name, c, g):
        super().__init__(name)
        self.c, self.g = c, g

    def spec(self):
        return PluginSpec(inputs=[Signal("fdm/v_B", "m/s", (3,), frame="B")],
                          outputs=[Signal("aero/force_B", "N", (3,), frame="B")],
                          feedthrough=True)

    def set_inputs(self, inputs):
        self.v_B = np.asarray(inputs["fdm/v_B"], dtype=float)

    def get_outputs(self):
        # drag along x only; z balances gravity so the flight stays level
        return {"aero/force_B": np.array([-self.c * self.v_B[0], 0.0, -2.0 * self.g])}


def test_aero_dynamics_loop_needs_no_delay():
    m, c, dt, n, v0 = 2.0, 0.5, 0.01, 200, 30.0
    fdm = _fdm(initial={"altitude": 500.0, "v_B": [v0, 0.0, 0.0]})
    R = FLAT_RADIUS_FT * Units.M_PER_FT
    drag = LinearDrag("aero", c, g=Units.G0 * (R / (R + 500.0)) ** 2)  # flat Earth, 500 m
    rec = Recorder("rec", [Signal("vehicle/v_N", "m/s", (3,), frame="N")])
    report = Bus([drag, fdm, rec], to_ns(dt), n).run()
    assert report.status == Status.OK, report.reason
    assert fdm.summary()["fdm_g_start_mps2"] == pytest.approx(drag.g, rel=1e-9)
    v = np.array(rec.records["vehicle/v_N"])[:, 0]
    k = np.arange(len(v))
    # Exact discrete solution of Euler with the load of t_k over [t_k, t_k+1]. A one-step lag
    # follows r^n with r^2 - r + c dt / m = 0, r = 1 - c dt/m - (c dt/m)^2: 1.3e-3 off after 200
    # steps. Tolerance 1e-6: the flat Earth's curvature tilts gravity by x / R = 2e-7 rad over
    # the 55 m flown, i.e. 2e-6 m/s^2 along the path.
    np.testing.assert_allclose(v, v0 * (1 - c * dt / m) ** k, rtol=1e-6)
    t = k * dt
    np.testing.assert_allclose(v, v0 * np.exp(-c * t / m), rtol=2e-3)  # O(dt) from Euler


def test_ground_ends_the_run_with_a_message():
    fdm = _fdm(initial={"altitude": 2.0})
    res = drive(fdm, {}, steps=1000, dt=0.01)
    assert res.report.status == Status.TERMINATE
    assert res.report.plugins["fdm"].status == Status.TERMINATE
    t_hit = np.sqrt(2 * 2.0 / 9.8066)
    assert fdm.message.startswith("ground reached at t = ")
    t_end = float(fdm.message.split("t = ")[1].split(" s")[0])
    assert t_hit <= t_end < t_hit + 0.011
    assert res.outputs["fdm/alt"][-1] <= 0.0


def test_extra_force_and_constant_moment_add_up():
    fdm = _fdm(extra_forces=["prop/thrust_B"], constant_moment_B=[0.0, 0.04, 0.0])
    res = drive(fdm, {"aero/force_B": np.array([1.0, 0.0, 0.0]),
                      "prop/thrust_B": np.array([3.0, 0.0, 0.0])}, steps=50, dt=0.01)
    v = res.outputs["vehicle/v_N"][-1]
    q = res.outputs["vehicle/omega_B"][-1, 1]
    assert q == pytest.approx(0.04 / 0.2 * 0.5, rel=1e-12)
    # 4 N on 2 kg for 0.5 s along the body x axis, which pitches up (theta = qdot t^2 / 2)
    theta = res.outputs["vehicle/euler"][:, 1]
    dv = np.sum(2.0 * np.cos(theta[:-1]) * 0.01)
    assert v[0] == pytest.approx(dv, rel=1e-3)


def test_config_errors_are_clear(tmp_path):
    with pytest.raises(ValidationError, match="give one initial velocity"):
        JSBSimConfig.model_validate({"mass": MASS, "initial": {"v_B": [1, 0, 0],
                                                                "v_N": [1, 0, 0]}})
    with pytest.raises(ValidationError, match="no such vehicle file 'nope.yaml'"):
        JSBSimConfig.model_validate({"vehicle": "nope.yaml"}, context={"base_dir": tmp_path})
    (tmp_path / "v.yaml").write_text("wings: []\n")
    with pytest.raises(ValidationError, match="has no 'mass:' block"):
        JSBSimConfig.model_validate({"vehicle": "v.yaml"}, context={"base_dir": tmp_path})
    with pytest.raises(ValidationError, match="buss2"):
        JSBSimConfig.model_validate({"integrators": {"translational_rate": "buss2"}})
    with pytest.raises(ValidationError, match="wgs84 only"):
        JSBSimConfig.model_validate({"initial": {"latitude": 0.5}})
    # no mass anywhere: refused when the bus is built (what `vortexhub check` does), not at setup
    with pytest.raises(BusBuildError, match="requires resource 'vehicle/mass'"):
        drive(JSBSimPlugin("fdm", {}), {}, steps=2, dt=0.01)


def test_mass_from_the_vehicle_mass_resource():
    """Without config.mass the plugin requires the ``vehicle/mass`` resource (the engine's
    vehicle file provides it) and flies with it: same result as the inline mass."""
    inline = drive(JSBSimPlugin("fdm", {"mass": MASS}), {}, steps=3, dt=0.01)
    resource = drive(JSBSimPlugin("fdm", {}), {}, steps=3, dt=0.01,
                     resources={"vehicle/mass": MassProperties.model_validate(MASS)})
    assert resource.report.status == Status.OK
    np.testing.assert_array_equal(resource.outputs["vehicle/v_N"], inline.outputs["vehicle/v_N"])


def test_vehicle_file_mass_and_airspeed_initial_state(tmp_path):
    (tmp_path / "v.yaml").write_text(
        "mass: {mass: 3.0, principal: [0.2, 0.3, 0.4], cg_B: [0.05, 0, 0]}\n")
    cfg = JSBSimConfig.model_validate(
        {"vehicle": "v.yaml", "initial": {"airspeed": 15.0, "alpha": "4deg", "gamma": "-3deg"}},
        context={"base_dir": tmp_path})
    assert cfg.mass.mass == 3.0
    res = drive(JSBSimPlugin("fdm", cfg), {}, steps=1, dt=0.01)
    out = {k: v[0] for k, v in res.outputs.items()}
    assert out["fdm/airspeed"] == pytest.approx(15.0, rel=1e-9)
    assert out["fdm/alpha"] == pytest.approx(np.radians(4.0), rel=1e-9)
    assert out["fdm/gamma"] == pytest.approx(np.radians(-3.0), rel=1e-9)
    assert out["vehicle/euler"][1] == pytest.approx(np.radians(1.0), rel=1e-9)
    assert out["atmo/rho"] == pytest.approx(1.1117, rel=1e-3)  # ISA at 1000 m


def test_hold_until_release_then_free_flight():
    """Before release_time the hold loads cancel gravity (unaccelerated flight, whatever the
    bus says); afterwards the bus loads and gravity act."""
    dt = 0.01
    fdm = JSBSimPlugin("fdm", {  # with a CG offset: the hold moment must cancel its torque
        "mass": {**MASS, "cg_B": [0.05, 0.0, 0.02]}, "release_time": 0.5,
        "initial": {"altitude": 500.0, "v_N": [10.0, 0.0, 1.0], "euler": [0.1, 0.2, 0.3]}})
    res = drive(fdm, {"aero/force_B": np.array([4.0, 0.0, 0.0])}, steps=100, dt=dt)
    v = res.outputs["vehicle/v_N"]
    t = res.times_s
    held = t <= 0.5 + 1e-9
    np.testing.assert_allclose(v[held], [[10.0, 0.0, 1.0]] * int(held.sum()), atol=1e-9)
    np.testing.assert_allclose(res.outputs["vehicle/euler"][held][-1], [0.1, 0.2, 0.3],
                               atol=1e-12)
    assert v[-1, 2] > 1.0 + 0.4 * 9.8  # falling freely after the release
