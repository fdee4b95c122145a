"""The lattice's linear system (core/aero/lattice_solve.py): one BLAS thread, factors reused.

Checks: the LU solve gives numpy.linalg.solve's bits on one thread; the factors are reused
exactly while the key holds and remade when it changes; a singular matrix raises as numpy
does; the BLAS limits are restored. In the coupling: a vehicle at rest in a wind factorises
once per closure state, a moving one every step in N; the body-axes assembly factorises once
per closure state for a rigid vehicle and gives Γ within rounding of the N assembly.
"""

import numpy as np
import pytest
from threadpoolctl import threadpool_info

from vortexhub.core.aero.lattice_solve import LatticeSystem, blas_single_thread, lattice_key
from vortexhub.core.config.engine import LatticeSettings, WakeSettings
from vortexhub.core.config.vehicle import VehicleConfig, build_vehicle
from vortexhub.core.config.vpm import VPMSettings
from vortexhub.core.engine.surfaces import SurfaceCoupling
from vortexhub.core.kinematics.frames import quat_from_euler
from vortexhub.core.kinematics.vehicle import VehicleState
from vortexhub.core.vpm.solver import VPMSolver


def test_solve_reuses_factors_and_matches_numpy():
    rng = np.random.default_rng(3)
    A = rng.normal(size=(60, 60)) + 10 * np.eye(60)
    calls = []

    def assemble():
        calls.append(1)
        return A.copy()

    sys = LatticeSystem()
    b1, b2 = rng.normal(size=60), rng.normal(size=60)
    with blas_single_thread():
        ref1, ref2 = np.linalg.solve(A, b1), np.linalg.solve(A, b2)
    assert np.array_equal(sys.solve(b"k", assemble, b1), ref1)
    assert np.array_equal(sys.solve(b"k", assemble, b2), ref2)
    assert (len(calls), sys.factorisations, sys.solves) == (1, 1, 2)
    sys.solve(b"other", assemble, b1)
    assert sys.factorisations == 2
    sys.clear()
    sys.solve(b"other", assemble, b1)
    assert sys.factorisations == 3


def test_singular_raises_and_limits_restored():
    before = [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"]
    with pytest.raises(np.linalg.LinAlgError):
        LatticeSystem().solve(b"k", lambda: np.zeros((4, 4)), np.ones(4))
    after = [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"]
    assert after == before


def _coupling(frame="N", wind=0.0):
    veh = build_vehicle(VehicleConfig(surfaces={"wing": {"span": 2.0, "chord": 0.25,
                                                         "n_span": 10, "sweep_deg": 20.0}}))
    solver = VPMSolver(VPMSettings(evaluator={"mode": "direct"}))
    return SurfaceCoupling(veh, WakeSettings(shed_starting=False),
                           LatticeSettings(matrix_frame=frame), (-wind, 0.0, 0.0), solver)


def _fly(coupling, v, steps=5, dt=0.005):
    q = quat_from_euler([0.0, np.radians(4.0), 0.0])
    out = []
    for k in range(steps):
        st = VehicleState([v * k * dt, 0.0, 0.0], q, [v, 0.0, 0.0], np.zeros(3))
        out.append(coupling.solve(k * dt, dt, st, rho=1.2).gamma)
        coupling.advance(k * dt, dt)
    return np.array(out)


def test_reuse_in_the_coupling():
    at_rest = _coupling(wind=20.0)
    _fly(at_rest, 0.0)
    assert at_rest.system.factorisations == 2  # without, then with the trailing-edge closure
    moving = _coupling("N")
    g_n = _fly(moving, 20.0)
    assert moving.system.factorisations == 5
    body = _coupling("B")
    g_b = _fly(body, 20.0)
    assert body.system.factorisations == 2
    assert np.allclose(g_b, g_n, rtol=1e-11, atol=1e-13 * np.abs(g_n).max())
    with pytest.raises(ValueError, match="matrix_frame"):
        _coupling("C")


def test_lattice_key_sees_every_input():
    c = _coupling()
    lat = c.lattice(c.vehicle.nodes_B())
    k = lattice_key(lat)
    assert lattice_key(c.lattice(c.vehicle.nodes_B())) == k
    lat.seg_p2 = lat.seg_p2.copy()
    lat.seg_p2[3, 1] = np.nextafter(lat.seg_p2[3, 1], 10.0)
    assert lattice_key(lat) != k
