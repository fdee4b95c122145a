"""A steady glide through the bus: the jsbsim plugin with a closed-form aero model.

Reference: the analytic trim of a glider with a linear lift curve, a parabolic drag polar and
a linear pitching moment (Cm = 0 fixes alpha; then gamma = -atan(CD / CL) and
V = sqrt(2 m g cos(gamma) / (rho S CL))). Released exactly at trim, the JSBSim-flown glider
must stay there: this checks the frames and signs of the whole aero <-> dynamics loop and the
plugin's glide figures, independently of the aero engine.
"""

import math

import numpy as np
import pytest

from vortexhub.core.bus import Bus, Plugin, PluginSpec, Signal, Status
from vortexhub.core.bus.time import to_ns
from vortexhub.plugins.jsbsim.plugin import JSBSimPlugin

S, C, M, IYY = 0.4, 0.2, 2.0, 0.1  # [m^2], [m], [kg], [kg m^2]
A, ALPHA0, CD0, K = 5.5, math.radians(-2.0), 0.02, 0.04
CM0, CMA, CMQ = 0.05, -1.0, -15.0


class LinearAero(Plugin):
    """Loads of a linear-aero glider from the JSBSim state (feedthrough, like the engine)."""

    def spec(self):
        return PluginSpec(
            inputs=[Signal("fdm/alpha", "rad"), Signal("fdm/airspeed", "m/s"),
                    Signal("vehicle/omega_B", "rad/s", (3,), frame="B"),
                    Signal("atmo/rho", "kg/m^3")],
            outputs=[Signal("aero/force_B", "N", (3,), frame="B"),
                     Signal("aero/moment_B", "N*m", (3,), frame="B"),
                     Signal("aero/CL"), Signal("aero/CD")], feedthrough=True)

    def set_inputs(self, inputs):
        self.x = {k: np.asarray(v, dtype=float) for k, v in inputs.items()}

    def get_outputs(self):
        a, V, rho = float(self.x["fdm/alpha"]), float(self.x["fdm/airspeed"]), \
            float(self.x["atmo/rho"])
        q_hat = float(self.x["vehicle/omega_B"][1]) * C / (2 * V)
        CL = A * (a - ALPHA0)
        CD = CD0 + K * CL * CL
        Cm = CM0 + CMA * a + CMQ * q_hat
        qS = 0.5 * rho * V * V * S
        L, D = qS * CL, qS * CD
        force = np.array([-D * math.cos(a) + L * math.sin(a), 0.0,
                          -D * math.sin(a) - L * math.cos(a)])
        return {"aero/force_B": force, "aero/moment_B": np.array([0.0, qS * C * Cm, 0.0]),
                "aero/CL": CL, "aero/CD": CD}


def trim(rho, g):
    alpha = -CM0 / CMA
    CL = A * (alpha - ALPHA0)
    CD = CD0 + K * CL * CL
    gamma = -math.atan(CD / CL)
    V = math.sqrt(2 * M * g * math.cos(gamma) / (rho * S * CL))
    return alpha, gamma, V, CL, CD


def test_glider_released_at_trim_glides_steadily_at_atan_CD_over_CL():
    rho, g = 1.111642, 9.806586  # ISA density and JSBSim's g at 1000 m (flat Earth)
    alpha, gamma, V, CL, CD = trim(rho, g)
    fdm = JSBSimPlugin("fdm", {
        "mass": {"mass": M, "principal": [0.2, IYY, 0.25]},
        "initial": {"altitude": 1000.0, "airspeed": V, "alpha": alpha, "gamma": gamma},
        "summary_window": 2.0})
    bus = Bus([LinearAero("aero"), fdm], to_ns(0.01), 1000)
    report = bus.run()
    assert report.status == Status.OK, report.reason
    fig = fdm.summary()
    # density falls by 0.2 % over the 30 m lost in 10 s: V rises by 0.1 %, the angles stay
    assert fig["glide_angle_rad"] == pytest.approx(-gamma, rel=2e-3)
    assert fig["glide_airspeed_mps"] == pytest.approx(V, rel=3e-3)
    assert fig["glide_CL"] == pytest.approx(CL, rel=2e-3)
    assert fig["glide_alpha_deg"] == pytest.approx(math.degrees(alpha), rel=2e-3)
    # the figure the glider_freeflight case exists for: -gamma = atan(CD / CL) in a steady glide
    assert abs(fig["glide_angle_rel_diff"]) < 1e-3
    assert fig["glide_angle_std_rad"] < 1e-4
