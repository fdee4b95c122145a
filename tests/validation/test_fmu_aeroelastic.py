"""Scenario aeroelastic_wing: the torsional spring-mass-damper FMU twisting a wing in the loop.

Reference: the static typical section, k theta = M(theta) with M linear in the twist
(lifting line, no stall), M(theta) = M0 + M_theta theta, so theta* = M0 / (k - M_theta).
M0 and M_theta come from two rigid runs of the same wing (the FMU off, the twist fixed by the
tilting system's offset at 0 and 2 deg), so the check isolates the coupling: delay, signs, units,
convergence. Tolerance 2 %: the issue's bound; the wake of the rigid and coupled runs differs by
the twist history, which leaves a small difference at t_end.
"""

import math

import pytest

from vortexhub.core.config import load_scenario
from vortexhub.core.config.plugins import installed_plugins
from vortexhub.runner import build_bus

FMU_USE = "vortexhub.plugins.fmu.plugin:FMUPlugin"
K = 100.0  # configs/aeroelastic_wing.yaml: struct parameters k [N m/rad]


def _overrides(*more):
    base = [] if "fmu" in installed_plugins() else [f"plugins.struct.use={FMU_USE}"]
    return [*base, "plugins.log.enabled=false", *more]


def _final(overrides):
    bus = build_bus(load_scenario("aeroelastic_wing", overrides))
    report = bus.run()
    assert report.status.name == "OK", report.reason
    return bus, report


@pytest.mark.validation
def test_static_twist_solves_k_theta_equals_m_theta(tmp_path):
    rigid = []
    for deg in (0.0, 2.0):
        bus, _ = _final(_overrides("plugins.struct.enabled=false", "connect=[]",
                                   f"engine.vehicle.tilting.twist.offset_deg={deg}"))
        rigid.append(float(bus.values["aero/moment_B"][1]))
    m0, m_theta = rigid[0], (rigid[1] - rigid[0]) / math.radians(2.0)
    theta_star = m0 / (K - m_theta)
    assert 0.0 < m_theta < K  # below divergence, nose-up moment grows with twist

    bus, _ = _final(_overrides())
    figures = bus.plugins["struct"].summary()
    theta, moment = figures["struct_x_final"], float(bus.values["aero/moment_B"][1])
    print(f"M0 = {m0:.5g} N m, M_theta = {m_theta:.5g} N m/rad, theta* = {theta_star:.6g} rad, "
          f"theta = {theta:.6g} rad, k theta / M = {K * theta / moment:.5f}, "
          f"overshoot {figures['struct_x_overshoot_pct']:.3g} %, "
          f"settling {figures['struct_x_settling_time_s']:.3g} s")
    assert theta == pytest.approx(theta_star, rel=0.02)
    assert K * theta == pytest.approx(moment, rel=0.02)  # equilibrium at the end of the run
    # damped: bounded overshoot, settled within 2 % before the end (1.5 s)
    assert figures["struct_x_overshoot_pct"] < 100.0
    assert figures["struct_x_settling_time_s"] < 1.5
