"""Vortex lattice: Biot–Savart, steady lattice limits, loads, shedding, kinematics.

References: the Biot–Savart law of a straight segment (closed form, Katz & Plotkin Eq. 2.68,
checked against numerical quadrature); thin-airfoil theory cl = 2πα for a flat plate in the
large-aspect-ratio limit, which the 1/4-3/4 lattice reproduces for any number of chordwise
panels (Katz & Plotkin §12.1); an independent vortex-lattice code, AeroSandbox 4.2's
``VortexLatticeMethod`` (horseshoes, 30 spanwise panels per half, linear spacing), whose values
are pinned below: rectangular AR 8 at 3° CL 0.24224, CD 0.002362; Weber & Brebner's 45° swept
AR 5 wing at 4.2° with 50 panels per half CL 0.23345 (1 chordwise) and 0.23416 (4 chordwise).
"""

import numpy as np
import pytest

from vortexhub.core.aero.biot_savart import segments_velocity
from vortexhub.core.aero.forces import lattice_loads
from vortexhub.core.aero.lattice import (
    build_lattice,
    te_closure_legs,
    te_closure_segments,
    with_segments,
    with_straight_wake,
)
from vortexhub.core.aero.shedding import trailing_particles, unsteady_particles, wake_gap
from vortexhub.core.geometry.wing import WingGeometry, mesh_wing
from vortexhub.core.kinematics.frames import dcm_from_euler, quat_from_euler
from vortexhub.core.kinematics.systems import TiltingSystem, kinematic_velocity
from vortexhub.core.kinematics.vehicle import Surface, Vehicle, VehicleState


def _quadrature(x, a, b, n=20000):
    s = (np.arange(n) + 0.5) / n
    p = a + s[:, None] * (b - a)
    dl = (b - a) / n
    r = x - p
    return (np.cross(dl, r) / np.linalg.norm(r, axis=1)[:, None] ** 3).sum(0) / (4 * np.pi)


def test_segment_against_quadrature_and_infinite_line():
    a, b = np.array([0.0, -1.0, 0.0]), np.array([0.3, 2.0, 0.1])
    x = np.array([[0.4, 0.2, 0.5], [-1.0, 3.0, -0.2]])
    u = segments_velocity(x, a[None], b[None], np.array([1.0]), 1e-9)
    for i in range(2):
        assert u[i] == pytest.approx(_quadrature(x[i], a, b), rel=1e-6)
    # a long straight vortex: |u| = Γ / (2 π r)
    u = segments_velocity(np.array([[0.0, 0.0, 0.5]]), np.array([[0.0, -1e4, 0.0]]),
                          np.array([[0.0, 1e4, 0.0]]), np.array([2.0]), 1e-9)
    assert np.linalg.norm(u) == pytest.approx(2.0 / (2 * np.pi * 0.5), rel=1e-7)


def _steady(geom, alpha_deg, V=10.0, rho=1.2):
    m = mesh_wing(geom)
    nodes = m.nodes_B @ dcm_from_euler([0.0, np.radians(alpha_deg), 0.0]).T
    lat = build_lattice([nodes], [m.name], [m.eta_nodes], [m.chord_strip], [True])
    u = np.array([-V, 0.0, 0.0])
    lw = with_straight_wake(lat, u, 1000 * geom.span)
    gamma = np.linalg.solve(lw.normalwash_matrix(), -(lat.normal @ u))
    v_loc = u + lw.velocity(lat.bound_mid, gamma)
    loads = lattice_loads(lat, gamma, None, 0.0, v_loc, rho, None)
    F = loads.force.sum(0)
    q = 0.5 * rho * V * V
    return -F[2] / (q * m.area), -F[0] / (q * m.area), lat, gamma


@pytest.mark.parametrize("n_chord", [1, 4])
def test_flat_plate_two_dimensional_limit(n_chord):
    g = WingGeometry("w", span=2000.0, root_chord=1.0, n_span=40, n_chord=n_chord)
    cl, _, _, _ = _steady(g, 2.0)
    assert cl == pytest.approx(2 * np.pi * np.radians(2.0) * np.cos(np.radians(2.0)), rel=5e-3)


def test_rectangular_wing_against_aerosandbox():
    g = WingGeometry("w", span=8.0, root_chord=1.0, n_span=60, n_chord=4)
    cl, cd, _, _ = _steady(g, 3.0)
    # same discretisation as the pinned AeroSandbox run; the force evaluation differs
    # (local velocity here), hence 0.5% on CL and 3% on the near-field induced drag
    assert cl == pytest.approx(0.24224, rel=5e-3)
    assert cd == pytest.approx(0.002362, rel=0.03)


@pytest.mark.parametrize(("n_chord", "reference"), [(1, 0.23345), (4, 0.23416)])
def test_weber_wing_against_aerosandbox(n_chord, reference):
    g = WingGeometry("w", span=2.489, root_chord=0.4978, sweep_deg=45.0, n_span=100,
                     n_chord=n_chord)
    cl, _, _, _ = _steady(g, 4.2, V=49.7, rho=0.93)
    assert cl == pytest.approx(reference, rel=3e-3)


def test_symmetry_and_trailing_vorticity():
    g = WingGeometry("w", span=2.489, root_chord=0.4978, sweep_deg=45.0, n_span=20)
    _, _, lat, gamma = _steady(g, 4.2)
    gs = lat.strip_gamma(gamma)
    assert gs == pytest.approx(gs[::-1], rel=1e-9)
    node = lat.te_trailing_gamma(gamma)
    assert node.sum() == pytest.approx(0.0, abs=1e-12)  # vortex lines do not end
    assert node[0] == pytest.approx(-gs[0]) and node[-1] == pytest.approx(gs[-1])
    gap = wake_gap(lat.te, lat.te + np.array([0.1, 0, 0]), np.zeros(3), 1.0)
    x, gam, ln, surf = trailing_particles(lat, gamma, gap)
    shedding = node != 0.0  # the root node of the symmetric wing carries no trailing vortex
    assert x.shape == (int(shedding.sum()), 3) and ln == pytest.approx(0.1)
    assert np.all(surf == 0)  # one surface
    assert gam[:, 0] == pytest.approx(node[shedding] * 0.1)  # Γ d along the downstream gap
    x, gam, _, _ = unsteady_particles(lat, gamma, np.zeros_like(gamma))
    # the starting vortex: -Γ along the trailing edge, spanwise
    seg = lat.te[1:] - lat.te[:-1]
    assert gam == pytest.approx(-gs[:, None] * seg)


def test_shed_vortex_behind_the_trailing_edge_closes_every_ring():
    """``wake.te_offset``: the solve's shed segment a fraction of the gap behind the trailing
    edge, the last rings' legs continued to it. Reference: Kelvin, every ring a closed loop
    (its segments' vectors sum to zero), and the particles of the gap starting at the offset."""
    g = WingGeometry("w", span=2.489, root_chord=0.4978, sweep_deg=45.0, n_span=12)
    _, _, lat, gamma = _steady(g, 4.2)
    gap = np.tile([0.1, 0.0, 0.02], (lat.te.shape[0], 1))
    off = 0.25 * gap
    closed = with_segments(with_segments(lat, *te_closure_segments(lat, off)),
                           *te_closure_legs(lat, off))
    vec = closed.seg_coef[:, None] * (closed.seg_p2 - closed.seg_p1)
    loop = np.zeros((lat.n_elem, 3))
    np.add.at(loop, closed.seg_owner, vec)
    assert np.abs(loop).max() < 1e-12
    p1, p2, _ = te_closure_segments(lat, off)
    assert p1 == pytest.approx(lat.te[1:] + off[1:]) and p2 == pytest.approx(lat.te[:-1] + off[:-1])
    x0, _, _, _ = trailing_particles(lat, gamma, gap)
    x1, g1, ln1, _ = trailing_particles(lat, gamma, gap, offset=off)
    assert x1 - x0 == pytest.approx(np.tile(off[0], (x0.shape[0], 1)))
    xu, _, _, _ = unsteady_particles(lat, gamma, np.zeros_like(gamma), offset=off)
    assert xu == pytest.approx(0.5 * (lat.te[1:] + lat.te[:-1]) + off[0])


def test_unsteady_term_is_three_quarters_of_chord():
    g = WingGeometry("w", span=10.0, root_chord=1.0, n_span=2, n_chord=1)
    m = mesh_wing(g)
    lat = build_lattice([m.nodes_B], ["w"], [m.eta_nodes], [m.chord_strip], [True])
    gamma, prev = np.full(2, 2.0), np.full(2, 1.0)
    loads = lattice_loads(lat, gamma, prev, 0.5, np.zeros((2, 3)), 1.0, None)
    # lumped vortex: d/dt of Γ (c - c/4) per unit span, along the lifting-side normal (-z)
    assert loads.f_unsteady.sum(0) == pytest.approx([0.0, 0.0, -2.0 * 0.75 * 10.0])


def test_kinematic_velocity_of_rotating_vehicle():
    g = WingGeometry("w", span=4.0, root_chord=1.0, n_span=4)
    veh = Vehicle([Surface(mesh_wing(g))])
    st = VehicleState([1.0, 2.0, 3.0], quat_from_euler([0.1, 0.2, 0.3]), [10.0, -2.0, 1.0],
                      [0.5, -0.3, 0.8])
    dt = 1e-5
    now = veh.place(st)[0]
    prev = veh.place(st.extrapolated(-dt))[0]
    u = kinematic_velocity(now, prev, dt)
    C = dcm_from_euler([0.1, 0.2, 0.3])
    r_N = now - st.position_N
    expect = -(st.v_N + np.cross(C @ st.omega_B, r_N))
    assert u == pytest.approx(expect, rel=1e-4, abs=1e-4)


def test_tilting_system_rotates_about_hinge():
    sys = TiltingSystem("canard", ("c",), hinge_point_B=(1.0, 0.0, 0.0),
                        hinge_axis_B=(0.0, 1.0, 0.0))
    p = np.array([[1.0, 5.0, 0.0], [0.0, 0.0, 0.0]])
    out = sys.apply(p, np.radians(10.0))
    assert out[0] == pytest.approx(p[0])  # on the hinge line
    # nose up about +y: a point aft of the hinge goes down (+z in B)
    assert out[1] == pytest.approx([1.0 - np.cos(np.radians(10)), 0.0, np.sin(np.radians(10))])


def test_the_continued_legs_are_embedded_with_the_surface():
    """Step 7 embeds the last rings' legs continued to the shed segment (``wake.te_offset``)
    as static particles with the lattice's segments, so the particle step sees unbroken
    trailing vortex lines (reference: the segment count of the lattice plus two legs per
    shedding strip, and the legs' strengths Γ of their ring times their vector)."""
    from vortexhub.core.config.engine import LatticeSettings, WakeSettings
    from vortexhub.core.config.vehicle import VehicleConfig, build_vehicle
    from vortexhub.core.config.vpm import VPMSettings
    from vortexhub.core.engine.surfaces import SurfaceCoupling
    from vortexhub.core.vpm.solver import VPMSolver

    veh = build_vehicle(VehicleConfig(surfaces={"wing": {"span": 2.0, "chord": 0.25,
                                                         "n_span": 6}}))
    solver = VPMSolver(VPMSettings(evaluator={"mode": "direct"}))
    seen = []
    step = solver.step

    def spy(dt, t=None, hold=None):
        f = solver.field
        seen.append((int(f.static.sum()), f.x[f.static].copy(), f.gamma[f.static].copy()))
        step(dt, t, hold=hold)

    solver.step = spy
    c = SurfaceCoupling(veh, WakeSettings(), LatticeSettings(), (0.0, 0.0, 0.0), solver)
    q = quat_from_euler([0.0, np.radians(4.0), 0.0])
    for k in range(2):
        c.solve(k * 0.01, 0.01, VehicleState([10.0 * k * 0.01, 0, 0], q, [10.0, 0, 0],
                                             np.zeros(3)), rho=1.2)
        c.advance(k * 0.01, 0.01)
    lat, gamma, off = c.last.lattice, c.last.gamma, c.last.te_offset
    assert off is not None and np.linalg.norm(off, axis=1).max() == pytest.approx(0.025)
    n_seg = int(np.count_nonzero(np.linalg.norm(lat.segments_for_static_particles(gamma)[1],
                                                axis=1)))
    n, x, g = seen[-1]
    assert n == n_seg + 2 * lat.n_strips
    p1, p2, owner = te_closure_legs(lat, off)
    assert g[n_seg:] == pytest.approx(gamma[owner][:, None] * (p2 - p1))
    assert x[n_seg:] == pytest.approx(0.5 * (p1 + p2))
