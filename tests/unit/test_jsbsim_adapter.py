"""The JSBSim adapter: units, frames, property checks and the lag-free step.

References: closed-form rigid-body motion under constant loads (``x = v0 t + a t^2 / 2``,
``omega_dot = J^-1 M``), and the exact discrete solution of the chosen integrators where it
differs from the continuous one by a known start-up term (Adams-Bashforth 2 for the position
starts from a history filled with the initial velocity: offset ``-a dt^2 / 2``).
"""

import math

import numpy as np
import pytest

from vortexhub.adapters.jsbsim import Integrators, JSBSimBody, JSBSimError
from vortexhub.adapters.jsbsim_aircraft import GroundContact, RigidBody, Units
from vortexhub.adapters.jsbsim_state import InitialState, _euler_from_dcm, _quat_from_dcm
from vortexhub.core.kinematics.frames import dcm_from_euler, euler_from_dcm, quat_from_dcm

J_FULL = np.array([[2.0, -0.1, -0.3], [-0.1, 3.0, -0.05], [-0.3, -0.05, 4.0]])


@pytest.fixture
def body():
    sim = JSBSimBody(RigidBody(mass=5.0, inertia_B=J_FULL, cg_B=(0.1, -0.02, 0.03)), dt=0.01)
    yield sim
    sim.close()


def test_units_are_the_exact_definitions():
    assert Units.N_PER_LBF == pytest.approx(4.4482216152605, rel=1e-15)
    assert Units.KG_PER_SLUG == pytest.approx(14.593902937206364, rel=1e-15)
    assert Units.KGM2_PER_SLUGFT2 == pytest.approx(1.3558179483314004, rel=1e-15)


def test_mass_inertia_and_cg_reach_jsbsim_unchanged(body):
    body.initialize(InitialState(altitude=500.0))
    mass, J = body.mass_properties()
    assert mass == pytest.approx(5.0, rel=1e-14)
    np.testing.assert_allclose(J, J_FULL, rtol=0, atol=1e-13)  # products keep their sign
    # CG in the structural frame (x aft, z up, inches) from cg_B (x forward, z down, m)
    assert body.get("inertia/cg-x-in") == pytest.approx(-0.1 / 0.0254, rel=1e-12)
    assert body.get("inertia/cg-y-in") == pytest.approx(-0.02 / 0.0254, rel=1e-12)
    assert body.get("inertia/cg-z-in") == pytest.approx(-0.03 / 0.0254, rel=1e-12)


def test_misspelt_and_read_only_properties_are_refused(body):
    with pytest.raises(JSBSimError, match="no property 'external_reactions/vh_forse/x'.*"
                                          "did you mean external_reactions/vh_force/x"):
        body.set("external_reactions/vh_forse/x", 1.0)
    with pytest.raises(JSBSimError, match="'simulation/dt' is read-only"):
        body.set("simulation/dt", 0.1)
    body.set_dt(0.02)
    assert body.get("simulation/dt") == 0.02


def test_integrator_choice_is_checked_and_applied():
    with pytest.raises(ValueError, match="buss2 only for the rotational position"):
        Integrators(translational_rate="buss2").codes()
    with pytest.raises(ValueError, match="expected one of"):
        Integrators(rotational_rate="rk4").codes()
    sim = JSBSimBody(RigidBody(1.0, np.eye(3)), dt=0.01,
                     integrators=Integrators(translational_position="ab3"))
    assert sim.get("simulation/integrator/position/translational") == 4.0
    assert sim.get("simulation/integrator/position/rotational") == 7.0  # buss2
    sim.close()


def test_initial_conditions_come_back_in_our_frames(body):
    euler = (0.1, -0.2, 2.5)
    v_N = (12.0, -3.0, 1.5)
    s = body.initialize(InitialState(altitude=800.0, euler=euler, v_N=v_N,
                                     omega_B=(0.01, 0.02, -0.03)))
    np.testing.assert_allclose(s.euler, euler, atol=1e-12)
    np.testing.assert_allclose(s.q_NB, quat_from_dcm(dcm_from_euler(euler)), atol=1e-12)
    np.testing.assert_allclose(s.omega_B, (0.01, 0.02, -0.03), atol=1e-14)
    C = dcm_from_euler(euler)
    np.testing.assert_allclose(s.v_B, C.T @ np.array(v_N), atol=1e-12)  # CG velocity
    np.testing.assert_allclose(s.position_N, 0.0, atol=1e-9)
    assert s.altitude == pytest.approx(800.0 + (C @ body.cg_B)[2], abs=1e-6)
    assert s.gamma == pytest.approx(math.atan2(-s.v_N[2], math.hypot(*s.v_N[:2])))


def test_scalar_rotation_helpers_match_the_frames_module():
    rng = np.random.default_rng(3)
    for e in rng.uniform([-3, -1.5, -3], [3, 1.5, 3], size=(50, 3)):
        C = dcm_from_euler(e)
        np.testing.assert_allclose(_quat_from_dcm(C.tolist()), quat_from_dcm(C), atol=1e-14)
        np.testing.assert_allclose(_euler_from_dcm(C.tolist()), euler_from_dcm(C), atol=1e-12)


def _fly(sim, n, force, moment):
    for _ in range(n):
        sim.set_loads(force, moment)
        s = sim.step()
    return s


def test_constant_force_is_lag_free_and_matches_the_analytic_trajectory():
    """A load set at t_k acts over [t_k, t_k+1]: x_n = v0 t + a t^2/2 - a dt^2/2 (AB2 start).

    A one-step lag would give v_n = a (n - 1) dt and x off by a t dt = 2e-2 m here, 2e4 times
    the tolerance. Tolerances: the flat Earth's curvature tilts gravity by x / R = 7e-8 rad over
    21 m, i.e. 3.3e-7 m/s and < 2e-7 m after 1 s; 1e-6 bounds both.
    """
    m, dt, n = 5.0, 0.01, 100
    sim = JSBSimBody(RigidBody(m, np.diag([1.0, 2.0, 3.0])), dt=dt)
    s0 = sim.initialize(InitialState(altitude=500.0, v_B=(20.0, 0.0, 0.0)))
    a = 2.0  # [m/s^2] along x; the z force cancels JSBSim's gravity at the start point
    s = _fly(sim, n, (m * a, 0.0, -m * s0.g), (0.0, 0.0, 0.0))
    t = n * dt
    assert s.t == pytest.approx(t, abs=1e-12)
    assert s.v_N[0] == pytest.approx(20.0 + a * t, abs=1e-6)  # Euler: exact for held loads
    assert s.position_N[0] == pytest.approx(20.0 * t + a * t * t / 2 - a * dt * dt / 2, abs=1e-6)
    assert abs(s.position_N[2]) < 1e-6
    np.testing.assert_allclose(s.omega_B, 0.0, atol=1e-14)
    sim.close()


def test_raw_run_shows_the_lag_the_adapter_removes():
    """Calling FGFDMExec.run() directly after writing a load applies it one frame late."""
    m, dt = 5.0, 0.01
    sim = JSBSimBody(RigidBody(m, np.eye(3)), dt=dt)
    s0 = sim.initialize(InitialState(altitude=500.0))
    sim.set_loads((m * 2.0, 0.0, -m * s0.g), (0.0, 0.0, 0.0))
    sim.fdm.run()  # bypasses the adapter's re-evaluation of the forces at t_0
    assert sim.state().v_N[0] == 0.0  # the first frame still used the loads of t = 0-
    sim.close()


def test_pure_pitch_moment_gives_qdot_M_over_Iyy():
    Iyy, M, dt, n = 2.0, 0.6, 0.01, 100
    sim = JSBSimBody(RigidBody(5.0, np.diag([1.0, Iyy, 3.0])), dt=dt)
    sim.initialize(InitialState(altitude=500.0))
    s = _fly(sim, n, (0.0, 0.0, 0.0), (0.0, M, 0.0))
    t = n * dt
    assert s.omega_B[1] == pytest.approx(M / Iyy * t, rel=1e-12)
    assert s.euler[1] == pytest.approx(M / Iyy * t * t / 2, rel=1e-9)  # Buss2: exact here
    assert abs(s.omega_B[0]) < 1e-15 and abs(s.omega_B[2]) < 1e-15
    sim.close()


def test_products_of_inertia_and_cg_offset_enter_the_rotational_dynamics(body):
    """At rest, omega_dot = J^-1 (M_ref - cg x F): the force acts at the reference point."""
    body.initialize(InitialState(altitude=500.0))
    F, M = np.array([3.0, -1.0, 2.0]), np.array([0.3, 0.6, -0.2])
    body.set_dt(1e-3)
    s = _fly(body, 1, F, M)
    expected = np.linalg.solve(J_FULL, M - np.cross(body.cg_B, F))
    np.testing.assert_allclose(s.omega_B / 1e-3, expected, rtol=1e-10)


def test_flat_earth_has_standard_gravity_and_no_rotation():
    sim = JSBSimBody(RigidBody(1.0, np.eye(3)), dt=0.01)
    s0 = sim.initialize(InitialState(altitude=1.0e-3, v_N=(50.0, 0.0, 0.0)))
    assert s0.g == pytest.approx(Units.G0, rel=1e-9)
    s = _fly(sim, 100, (0.0, 0.0, -s0.g), (0.0, 0.0, 0.0))  # hover force, straight flight
    assert abs(s.position_N[1]) < 1e-9  # no Coriolis drift
    # gravity tilts by x / R = 1.6e-7 rad over 50 m on the 1e9 ft sphere: 2.6e-7 m short
    assert s.position_N[0] == pytest.approx(50.0, abs=1e-6)
    sim.close()


def test_wgs84_earth_rotates():
    """On JSBSim's rotating Earth a body thrown north at 45 deg drifts east by Coriolis:
    y = Omega sin(lat) v t^2 from the northward speed plus Omega cos(lat) g t^3 / 3 from the
    fall (first order in Omega), 2.75e-3 m after 1 s at 50 m/s; 1 % covers the higher orders."""
    sim = JSBSimBody(RigidBody(1.0, np.eye(3)), dt=0.01, earth="wgs84")
    s0 = sim.initialize(InitialState(altitude=1000.0, latitude=math.radians(45.0),
                                     v_N=(50.0, 0.0, 0.0)))
    assert 9.78 < s0.g < 9.84
    s = _fly(sim, 100, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    omega, lat = 7.292115e-5, math.radians(45.0)
    drift = omega * math.sin(lat) * 50.0 + omega * math.cos(lat) * s0.g / 3.0
    assert s.position_N[1] == pytest.approx(drift, rel=0.01)
    sim.close()


def test_ground_contact_holds_the_body_at_its_static_deflection():
    k, m = 2.0e4, 2.0
    contact = GroundContact((0.0, 0.0, 0.0), spring=k, damping=400.0)
    sim = JSBSimBody(RigidBody(m, np.eye(3) * 0.1, ground_contacts=(contact,)), dt=0.002)
    s0 = sim.initialize(InitialState(altitude=0.05))
    s = _fly(sim, 1500, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    assert s.altitude == pytest.approx(-m * s0.g / k, rel=0.02)
    assert abs(s.v_N[2]) < 1e-3
    sim.close()


def test_bad_body_is_refused():
    with pytest.raises(ValueError, match="positive definite"):
        RigidBody(1.0, np.diag([1.0, -1.0, 1.0]))
    with pytest.raises(ValueError, match="flat Earth starts at latitude 0"):
        sim = JSBSimBody(RigidBody(1.0, np.eye(3)), dt=0.01)
        try:
            sim.initialize(InitialState(latitude=0.3))
        finally:
            sim.close()
