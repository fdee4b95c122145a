"""Rotations of core.kinematics.frames against scipy.spatial.transform.Rotation.

Convention mapping (stated in the module docstring): our scalar-first ``q_NB`` is scipy's
``Rotation.from_quat(q, scalar_first=True)``; ``as_matrix()`` is ``C_NB``; our 3-2-1 angles
``[phi, theta, psi]`` are scipy's intrinsic ``from_euler("ZYX", [psi, theta, phi])``.
Tolerances: 1e-12 for closed-form identities (a few double-precision roundings of O(1) numbers).
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from vortexhub.core.kinematics import frames as fr

TOL = 1e-12

finite = st.floats(-1.0, 1.0, allow_nan=False)
quats = st.tuples(finite, finite, finite, finite).filter(
    lambda t: np.linalg.norm(t) > 1e-3
).map(lambda t: fr.quat_normalize(np.array(t)))
angles_321 = st.tuples(
    st.floats(-np.pi + 1e-6, np.pi - 1e-6),
    st.floats(-np.pi / 2 + 1e-3, np.pi / 2 - 1e-3),
    st.floats(-np.pi + 1e-6, np.pi - 1e-6),
).map(np.array)
vecs = st.tuples(
    st.floats(-10, 10), st.floats(-10, 10), st.floats(-10, 10)
).map(np.array)


def _scipy(q):
    return Rotation.from_quat(q, scalar_first=True)


@given(quats)
def test_dcm_matches_scipy_and_is_orthogonal(q):
    C = fr.dcm_from_quat(q)
    np.testing.assert_allclose(C, _scipy(q).as_matrix(), atol=TOL)
    np.testing.assert_allclose(C @ C.T, np.eye(3), atol=TOL)
    assert np.linalg.det(C) == pytest.approx(1.0, abs=TOL)


@given(quats)
def test_quat_dcm_round_trip(q):
    q2 = fr.quat_from_dcm(fr.dcm_from_quat(q))
    # q and -q are the same rotation; at w = 0 the canonical sign is not unique
    assert abs(np.dot(q2, q)) == pytest.approx(1.0, abs=1e-10)
    assert q2[0] >= 0.0


@given(quats, quats, vecs)
def test_multiply_composes_like_scipy(p, q, v):
    pq = fr.quat_multiply(p, q)
    np.testing.assert_allclose(
        fr.dcm_from_quat(pq), (_scipy(p) * _scipy(q)).as_matrix(), atol=TOL
    )
    # v_N = q ⊗ (0, v) ⊗ q*  equals  C_NB v
    rotated = fr.quat_multiply(fr.quat_multiply(q, np.r_[0.0, v]), fr.quat_conjugate(q))
    np.testing.assert_allclose(rotated[1:], fr.dcm_from_quat(q) @ v, atol=1e-10)
    assert rotated[0] == pytest.approx(0.0, abs=1e-10)


def test_hamilton_units():
    i, j, k = np.eye(4)[1], np.eye(4)[2], np.eye(4)[3]
    np.testing.assert_array_equal(fr.quat_multiply(i, j), k)
    np.testing.assert_array_equal(fr.quat_multiply(j, i), -k)
    np.testing.assert_array_equal(fr.quat_multiply(k, k), -np.eye(4)[0])


@given(angles_321)
def test_euler_matches_scipy_and_round_trips(e):
    phi, theta, psi = e
    ref = Rotation.from_euler("ZYX", [psi, theta, phi])
    np.testing.assert_allclose(fr.dcm_from_euler(e), ref.as_matrix(), atol=TOL)
    np.testing.assert_allclose(
        fr.dcm_from_quat(fr.quat_from_euler(e)), ref.as_matrix(), atol=TOL
    )
    np.testing.assert_allclose(fr.euler_from_dcm(fr.dcm_from_euler(e)), e, atol=1e-9)
    np.testing.assert_allclose(fr.euler_from_quat(fr.quat_from_euler(e)), e, atol=1e-9)


def test_euler_meaning_in_ned():
    # pitch up 10°: the body x axis points forward and up, i.e. negative z_N (NED)
    theta = np.radians(10.0)
    x_N = fr.rotate_B_to_N(fr.quat_from_euler([0.0, theta, 0.0]), [1.0, 0.0, 0.0])
    np.testing.assert_allclose(x_N, [np.cos(theta), 0.0, -np.sin(theta)], atol=TOL)
    # yaw 90°: nose points East (+y_N)
    x_N = fr.rotate_B_to_N(fr.quat_from_euler([0.0, 0.0, np.pi / 2]), [1.0, 0.0, 0.0])
    np.testing.assert_allclose(x_N, [0.0, 1.0, 0.0], atol=TOL)
    # roll 90° right wing down: body y points down (+z_N)
    y_N = fr.rotate_B_to_N(fr.quat_from_euler([np.pi / 2, 0.0, 0.0]), [0.0, 1.0, 0.0])
    np.testing.assert_allclose(y_N, [0.0, 0.0, 1.0], atol=TOL)


@pytest.mark.parametrize("theta", [np.pi / 2, -np.pi / 2])
def test_euler_gimbal_lock_reproduces_the_rotation(theta):
    e = np.array([0.3, theta, -0.7])
    C = fr.dcm_from_euler(e)
    e2 = fr.euler_from_dcm(C)
    assert e2[0] == 0.0
    np.testing.assert_allclose(fr.dcm_from_euler(e2), C, atol=1e-9)


@given(vecs.filter(lambda a: np.linalg.norm(a) > 1e-3), st.floats(-6.0, 6.0), vecs)
def test_axis_angle_against_scipy(axis, angle, v):
    k = axis / np.linalg.norm(axis)
    ref = Rotation.from_rotvec(k * angle)
    np.testing.assert_allclose(fr.dcm_from_axis_angle(axis, angle), ref.as_matrix(), atol=TOL)
    np.testing.assert_allclose(
        fr.dcm_from_quat(fr.quat_from_axis_angle(axis, angle)), ref.as_matrix(), atol=TOL
    )
    np.testing.assert_allclose(fr.rotate_about_axis(v, axis, angle), ref.apply(v), atol=1e-10)
    ax2, an2 = fr.axis_angle_from_quat(fr.quat_from_axis_angle(axis, angle))
    np.testing.assert_allclose(Rotation.from_rotvec(ax2 * an2).as_matrix(), ref.as_matrix(),
                               atol=1e-9)


def test_rotate_about_hinge_line_keeps_hinge_points():
    origin = np.array([1.0, 2.0, 3.0])
    axis = np.array([0.0, 1.0, 0.0])
    pts = np.array([origin, origin + 2 * axis, origin + [1.0, 0.0, 0.0]])
    out = fr.rotate_about_axis(pts, axis, np.pi / 2, origin=origin)
    np.testing.assert_allclose(out[:2], pts[:2], atol=TOL)
    # +90° about +y takes +x to -z
    np.testing.assert_allclose(out[2], origin + [0.0, 0.0, -1.0], atol=TOL)


@given(quats, vecs, st.lists(vecs, min_size=1, max_size=5))
@settings(max_examples=50)
def test_rigid_transform_round_trip(q, pos, pts):
    p_B = np.array(pts)
    p_N = fr.transform_points_B_to_N(pos, q, p_B)
    np.testing.assert_allclose(p_N, pos + _scipy(q).apply(p_B), atol=1e-10)
    np.testing.assert_allclose(fr.transform_points_N_to_B(pos, q, p_N), p_B, atol=1e-10)
    np.testing.assert_allclose(fr.rotate_N_to_B(q, fr.rotate_B_to_N(q, p_B)), p_B, atol=1e-10)


def test_stacked_inputs_broadcast():
    q = Rotation.random(5, random_state=1).as_quat(scalar_first=True)
    v = np.arange(15.0).reshape(5, 3)
    np.testing.assert_allclose(fr.dcm_from_quat(q), _scipy(q).as_matrix(), atol=TOL)
    np.testing.assert_allclose(fr.rotate_B_to_N(q, v), _scipy(q).apply(v), atol=1e-10)
    np.testing.assert_allclose(fr.quat_from_dcm(fr.dcm_from_quat(q)), fr.quat_normalize(q),
                               atol=1e-10)


@given(quats, vecs)
@settings(max_examples=50)
def test_quat_derivative_matches_finite_difference_of_exact_step(q, w):
    # d/dt [q ⊗ exp(w t / 2)] at t = 0 is 1/2 q ⊗ (0, w); central difference, h = 1e-5 s,
    # truncation O(h^2 |w|^3) ~ 1e-7, roundoff ~ 1e-11 -> tolerance 1e-6
    h = 1e-5
    fd = (fr.quat_integrate(q, w, h) - fr.quat_integrate(q, w, -h)) / (2 * h)
    np.testing.assert_allclose(fd, fr.quat_derivative(q, w), atol=1e-6)


def test_quat_integrate_constant_rate_is_exact():
    # yaw at 0.5 rad/s for 100 steps of 0.02 s = 1 rad about z_B (= z_N from level attitude)
    q = fr.quat_identity()
    for _ in range(100):
        q = fr.quat_integrate(q, [0.0, 0.0, 0.5], 0.02)
    np.testing.assert_allclose(fr.euler_from_quat(q), [0.0, 0.0, 1.0], atol=1e-12)


@given(angles_321, vecs)
def test_euler_rates_body_rates_round_trip_and_definition(e, rates):
    w = fr.omega_B_from_euler_rates(e, rates)
    np.testing.assert_allclose(fr.euler_rates_from_omega_B(e, w), rates, atol=1e-7)
    # independent check: omega from the DCM derivative, skew(w) = C^T dC/dt (central difference)
    h = 1e-6
    dC = (fr.dcm_from_euler(e + h * rates) - fr.dcm_from_euler(e - h * rates)) / (2 * h)
    W = fr.dcm_from_euler(e).T @ dC
    np.testing.assert_allclose([W[2, 1], W[0, 2], W[1, 0]], w, atol=1e-6 * (1 + np.abs(w).max()))


def test_bad_shapes_and_zero_norm_are_clear():
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 4\)"):
        fr.dcm_from_quat([1.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="zero norm"):
        fr.quat_normalize([0.0, 0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="non-zero length"):
        fr.dcm_from_axis_angle([0.0, 0.0, 0.0], 1.0)
    with pytest.raises(ValueError, match="gimbal lock"):
        fr.euler_rates_from_omega_B([0.0, np.pi / 2, 0.0], [0.0, 0.0, 1.0])


@given(vecs, vecs)
def test_cross_matrix(a, b):
    np.testing.assert_allclose(fr.cross_matrix(a) @ b, np.cross(a, b), atol=1e-12)


def test_quat_from_dcm_every_branch_and_half_turns():
    # half turns about x, y, z and the identity select each of Shepperd's four branches
    for q in ([1.0, 0, 0, 0], [0, 1.0, 0, 0], [0, 0, 1.0, 0], [0, 0, 0, 1.0],
              [0, 0.6, 0.8, 0], [0.5, 0.5, 0.5, 0.5]):
        q = np.array(q)
        q2 = fr.quat_from_dcm(_scipy(q).as_matrix())
        assert abs(np.dot(q, q2)) == pytest.approx(1.0, abs=1e-12)


def test_euler_close_to_gimbal_lock_keeps_roll_and_yaw():
    # 1e-6 rad from 90°: roll/yaw errors ~ eps / cos(theta) ~ 1e-10
    e = np.array([0.3, np.pi / 2 - 1e-6, -0.7])
    np.testing.assert_allclose(fr.euler_from_dcm(fr.dcm_from_euler(e)), e, atol=1e-9)
