"""Impulsively started wing of large aspect ratio against Wagner's indicial lift.

Reference: Wagner's function (R. T. Jones's approximation,
φ(s) = 1 - 0.165 exp(-0.0455 s) - 0.335 exp(-0.3 s), s = 2 V t / c the distance travelled in
semichords) for the circulatory lift of a flat plate started impulsively at α: CL(s) = 2π α φ(s).
A rectangular wing of aspect ratio 40 stands in for the plate; its steady lift is 5 % below
2πα and its wake's three-dimensionality speeds the approach, and the first steps carry the
discretisation of the start (the starting vortex one step long), so the tolerance is 0.07 in
φ over 3 <= s <= 12 (measured: 0.065 at s = 3, falling to 0.03 by s = 12, with 24 elements;
0.045 at s = 3 with 40). This checks the unsteady shedding: one step late and explicit it
would be unstable at this step (V dt = c/8).
"""

import numpy as np

from vortexhub.core.config.engine import LatticeSettings, WakeSettings
from vortexhub.core.config.vehicle import VehicleConfig, build_vehicle
from vortexhub.core.config.vpm import VPMSettings
from vortexhub.core.engine.surfaces import SurfaceCoupling
from vortexhub.core.kinematics.frames import quat_from_euler
from vortexhub.core.kinematics.vehicle import VehicleState
from vortexhub.core.vpm.solver import VPMSolver


def test_impulsive_start_follows_wagner():
    c, ar, V, alpha = 1.0, 40.0, 10.0, np.radians(2.0)
    dt = c / 8 / V
    veh = build_vehicle(VehicleConfig(surfaces={"wing": {"span": ar * c, "chord": c,
                                                         "n_span": 24, "spacing": "cosine"}}))
    solver = VPMSolver(VPMSettings(evaluator={"mode": "direct"}))
    coupling = SurfaceCoupling(veh, WakeSettings(), LatticeSettings(), (0.0, 0.0, 0.0), solver)
    q = quat_from_euler([0.0, alpha, 0.0])
    s_all, phi = [], []
    for k in range(49):
        st = VehicleState([V * k * dt, 0.0, 0.0], q, [V, 0.0, 0.0], np.zeros(3))
        res = coupling.solve(k * dt, dt, st, rho=1.0)
        cl = -res.loads.f_kj.sum(0)[2] / (0.5 * V * V * ar * c * c)
        s_all.append(2 * V * k * dt / c)
        phi.append(cl / (2 * np.pi * alpha))
        coupling.advance(k * dt, dt)
    s, phi = np.array(s_all), np.array(phi)
    wagner = 1 - 0.165 * np.exp(-0.0455 * s) - 0.335 * np.exp(-0.3 * s)
    window = (s >= 3.0) & (s <= 12.0)
    assert np.max(np.abs(phi[window] - wagner[window])) < 0.07
    assert np.all(np.diff(phi[s >= 1.0]) > 0.0)  # monotonic rise, no oscillation
