"""The aero engine with a lifting surface on the bus, short runs.

Reference for the converged lift: the steady lattice with straight legs 1000 spans long
(``with_straight_wake``) at the same discretisation. Without a starting vortex the particle
solution settles within ~1.5 spans of travel; the free, relaxed particle wake (deflected and
with cores of two step lengths) gives about 1 % more lift than the straight flat wake
(measured: +1.0 % at 40 and +1.1 % at 100 elements, docs/theory_wing.md), hence 2 %.
"""

import numpy as np
import pytest

from vortexhub.core.aero.lattice import build_lattice, with_straight_wake
from vortexhub.core.bus.harness import FixedInputs, Recorder
from vortexhub.core.bus.scheduler import Bus
from vortexhub.core.bus.time import to_ns
from vortexhub.core.engine.node import AeroEngine
from vortexhub.core.kinematics.frames import dcm_from_euler, quat_from_euler

V, RHO, ALPHA, DT = 49.7, 0.93, 4.2, 0.0025
WING = {"span": 2.489, "chord": 0.4978, "sweep_deg": 45.0, "n_span": 12}


def drive(plugin, inputs, steps, dt):
    """Like ``core.bus.harness.drive`` but recording the fixed-shape outputs only (the
    harness stacks every output over the ticks, which the particle cloud cannot be)."""
    spec = plugin.spec()
    others = []
    if inputs is not None:
        names = set(inputs(0, 0.0))
        others.append(FixedInputs("inputs", [s for s in spec.inputs if s.name in names],
                                  inputs, dt))
    rec = Recorder("recorder", [s for s in spec.outputs if not s.variable])
    Bus(others + [plugin, rec], to_ns(dt), steps).run()
    return {k: np.array(v) for k, v in rec.records.items()}


def _engine(**over):
    cfg = {"rho": RHO, "state": {"v_N": [V, 0.0, 0.0], "euler_deg": [0.0, ALPHA, 0.0]},
           "vehicle": {"surfaces": {"wing": dict(WING)}}, "wake": {"shed_starting": False},
           "vpm": {"evaluator": {"mode": "direct"}}}
    cfg.update(over)
    return AeroEngine("aero", cfg)


def _steady_cl(n_span):
    eng = _engine()
    m = eng.vehicle.surfaces[0].mesh
    nodes = m.nodes_B @ dcm_from_euler([0.0, np.radians(ALPHA), 0.0]).T
    lat = build_lattice([nodes], ["wing"], [m.eta_nodes], [m.chord_strip], [True])
    u = np.array([-V, 0.0, 0.0])
    lw = with_straight_wake(lat, u, 2500.0)
    g = np.linalg.solve(lw.normalwash_matrix(), -(lat.normal @ u))
    f = RHO * lat.bound_gamma(g)[:, None] * np.cross(u + lw.velocity(lat.bound_mid, g),
                                                    lat.bound_b - lat.bound_a)
    return -f.sum(0)[2] / (0.5 * RHO * V * V * m.area)


@pytest.fixture(scope="module")
def free_run():
    return drive(_engine(), None, steps=30, dt=DT)


def test_signals_and_convergence(free_run):
    out = free_run
    cl = out["aero/CL"]
    assert cl.shape == (31,)  # ticks 0 .. 30
    assert out["aero/wing/cl_span"].shape == (31, 12)
    y = out["aero/wing/y_span"][-1]
    assert y == pytest.approx(-y[::-1])
    span = out["aero/wing/cl_span"][-1]
    assert span == pytest.approx(span[::-1], rel=1e-6)  # symmetric flight, symmetric load
    assert abs(out["aero/CY"][-1]) < 1e-8
    assert out["aero/wing/CL"][-1] == pytest.approx(cl[-1])  # one surface: same reference
    # the steady straight-wake lattice on the same mesh: the lift settles onto it from above
    # as the wake grows (its influence falls off as 1/length): measured +0.16 % at 30 steps
    # (0.15 % change over the last 5), with the near wake as filaments (before: ~1.5 % above
    # it, the blobs' cut downwash)
    assert cl[-1] == pytest.approx(_steady_cl(12), rel=0.005)
    assert 0.0 <= cl[-6] - cl[-1] < 2e-3 * cl[-1]  # settling, monotonically
    assert 0.0 < out["aero/CD"][-1] < 0.02
    # particles (counted after the solve of each tick): none on the first tick (no starting
    # vortex), then per tick up to 13 trailing nodes (the root node's strength is zero to
    # round-off) + 12 unsteady
    n = out["aero/n_particles"]
    assert n[0] == 0
    assert 24 <= n[2] - n[1] <= 25


def test_driven_state_matches_default_flight(free_run):
    def inputs(tick, t):
        return {"vehicle/position_N": np.array([V * t, 0.0, 0.0]),
                "vehicle/q_NB": quat_from_euler([0.0, np.radians(ALPHA), 0.0]),
                "vehicle/v_N": np.array([V, 0.0, 0.0]), "vehicle/omega_B": np.zeros(3)}

    res = drive(_engine(), inputs, steps=10, dt=DT)
    assert res["aero/CL"] == pytest.approx(free_run["aero/CL"][:11], rel=1e-9)


def test_tilted_wing_equals_pitched_vehicle():
    level = _engine(state={"v_N": [V, 0.0, 0.0]},
                    vehicle={"surfaces": {"wing": dict(WING)},
                             "tilting": {"whole": {"surfaces": ["wing"],
                                                   "offset_deg": ALPHA}}})
    res_t = drive(level, None, steps=4, dt=DT)
    # the two routes (axis-angle tilt, quaternion attitude) agree to ~1e-8 after the solve
    res_p = drive(_engine(), None, steps=4, dt=DT)
    # same geometry relative to the flight path: same loads (wind axes)
    assert res_t["aero/CL"] == pytest.approx(res_p["aero/CL"], rel=1e-6)
    assert res_t["aero/CD"] == pytest.approx(res_p["aero/CD"], rel=1e-5)
