"""Rotations and rigid-body transforms between the world frame N and the body frame B.

Conventions (docs/design.md §4)
-------------------------------
- World frame ``N``: local North-East-Down. Body frame ``B``: x forward, y right, z down.
- Quaternions are scalar first, ``q = [w, x, y, z]``, Hamilton product (``i*j = k``).
- ``q_NB`` rotates body-frame vectors into the world frame:
  ``v_N = q_NB ⊗ (0, v_B) ⊗ q_NB*`` and ``v_N = C_NB @ v_B`` with ``C_NB = dcm_from_quat(q_NB)``.
  ``C_BN = C_NB.T`` takes world vectors into the body frame.
- Euler angles are the aerospace 3-2-1 sequence ``euler = [phi, theta, psi]`` (roll, pitch, yaw)
  [rad]: starting from N, yaw ``psi`` about z, then pitch ``theta`` about the new y, then roll
  ``phi`` about the new x, so ``C_NB = Rz(psi) @ Ry(theta) @ Rx(phi)`` with the active elementary
  rotations ``R*``.
- Body rates ``omega_B`` [rad/s] are the angular velocity of B relative to N, resolved in B; the
  quaternion kinematics are ``q_dot = 1/2 q_NB ⊗ (0, omega_B)``.

Mapping onto ``scipy.spatial.transform.Rotation`` (used only by the tests):
``Rotation.from_quat(q, scalar_first=True).as_matrix() == dcm_from_quat(q)`` and
``Rotation.from_euler("ZYX", [psi, theta, phi]).as_matrix() == dcm_from_euler([phi, theta, psi])``.

All functions accept stacks: a quaternion argument has shape ``(..., 4)``, a DCM ``(..., 3, 3)``,
a vector ``(..., 3)``; leading dimensions broadcast.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "quat_multiply",
    "quat_conjugate",
    "quat_normalize",
    "quat_identity",
    "dcm_from_quat",
    "quat_from_dcm",
    "dcm_from_euler",
    "euler_from_dcm",
    "quat_from_euler",
    "euler_from_quat",
    "dcm_from_axis_angle",
    "quat_from_axis_angle",
    "axis_angle_from_quat",
    "rotate_about_axis",
    "rotate_B_to_N",
    "rotate_N_to_B",
    "transform_points_B_to_N",
    "transform_points_N_to_B",
    "cross_matrix",
    "quat_derivative",
    "quat_integrate",
    "omega_B_from_euler_rates",
    "euler_rates_from_omega_B",
]

_EPS = 1e-12


def _as_quat(q) -> np.ndarray:
    q = np.asarray(q, dtype=float)
    if q.shape[-1:] != (4,):
        raise ValueError(f"a quaternion must have shape (..., 4) [w, x, y, z]; got {q.shape}")
    return q


def _as_vec(v, name: str = "vector") -> np.ndarray:
    v = np.asarray(v, dtype=float)
    if v.shape[-1:] != (3,):
        raise ValueError(f"{name} must have shape (..., 3); got {v.shape}")
    return v


def _as_dcm(c) -> np.ndarray:
    c = np.asarray(c, dtype=float)
    if c.shape[-2:] != (3, 3):
        raise ValueError(f"a direction cosine matrix must have shape (..., 3, 3); got {c.shape}")
    return c


# --------------------------------------------------------------------------- quaternion algebra


def quat_identity() -> np.ndarray:
    """The identity rotation ``[1, 0, 0, 0]``."""
    return np.array([1.0, 0.0, 0.0, 0.0])


def quat_multiply(p, q) -> np.ndarray:
    """Hamilton product ``p ⊗ q`` (apply ``q`` first, then ``p``).

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Scalar-first quaternions.

    Returns
    -------
    numpy.ndarray, shape (..., 4)
        ``q_NC = quat_multiply(q_NB, q_BC)`` composes frame rotations.
    """
    p = _as_quat(p)
    q = _as_quat(q)
    pw, px, py, pz = np.moveaxis(p, -1, 0)
    qw, qx, qy, qz = np.moveaxis(q, -1, 0)
    return np.stack(
        [
            pw * qw - px * qx - py * qy - pz * qz,
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw,
        ],
        axis=-1,
    )


def quat_conjugate(q) -> np.ndarray:
    """Conjugate ``[w, -x, -y, -z]``; the inverse rotation of a unit quaternion (``q_BN``)."""
    q = _as_quat(q)
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def quat_normalize(q) -> np.ndarray:
    """Unit quaternion with a non-negative scalar part (the canonical sign of ``±q``).

    Raises
    ------
    ValueError
        If a quaternion has (near) zero norm.
    """
    q = _as_quat(q)
    n = np.linalg.norm(q, axis=-1, keepdims=True)
    if np.any(n < _EPS):
        raise ValueError("cannot normalise a quaternion of zero norm")
    q = q / n
    sign = np.where(q[..., :1] < 0.0, -1.0, 1.0)
    return q * sign


# ----------------------------------------------------------------------------- DCM <-> quaternion


def dcm_from_quat(q_NB) -> np.ndarray:
    """Direction cosine matrix ``C_NB`` (``v_N = C_NB @ v_B``) of a quaternion.

    The quaternion is normalised first, so a slightly drifted integrator state still gives an
    orthogonal matrix.

    Parameters
    ----------
    q_NB : array_like, shape (..., 4)

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)
    """
    q = _as_quat(q_NB)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = np.moveaxis(q, -1, 0)
    c = np.empty(q.shape[:-1] + (3, 3))
    c[..., 0, 0] = 1.0 - 2.0 * (y * y + z * z)
    c[..., 0, 1] = 2.0 * (x * y - w * z)
    c[..., 0, 2] = 2.0 * (x * z + w * y)
    c[..., 1, 0] = 2.0 * (x * y + w * z)
    c[..., 1, 1] = 1.0 - 2.0 * (x * x + z * z)
    c[..., 1, 2] = 2.0 * (y * z - w * x)
    c[..., 2, 0] = 2.0 * (x * z - w * y)
    c[..., 2, 1] = 2.0 * (y * z + w * x)
    c[..., 2, 2] = 1.0 - 2.0 * (x * x + y * y)
    return c


def quat_from_dcm(C_NB) -> np.ndarray:
    """Unit quaternion ``q_NB`` (scalar part >= 0) of a rotation matrix ``C_NB``.

    Shepperd's method: the largest of the four squared components is taken from the diagonal,
    the others from off-diagonal sums, which is well conditioned for every rotation.

    Parameters
    ----------
    C_NB : array_like, shape (..., 3, 3)
        A proper orthogonal matrix (not checked; use :func:`numpy.linalg.det` upstream).
    """
    c = _as_dcm(C_NB)
    batch = c.shape[:-2]
    m = c.reshape(-1, 3, 3)
    m00, m01, m02 = m[:, 0, 0], m[:, 0, 1], m[:, 0, 2]
    m10, m11, m12 = m[:, 1, 0], m[:, 1, 1], m[:, 1, 2]
    m20, m21, m22 = m[:, 2, 0], m[:, 2, 1], m[:, 2, 2]
    d = np.stack([m00 + m11 + m22, m00, m11, m22], axis=1)
    k = np.argmax(d, axis=1)
    # 4 |q_k| = s_k for the largest component k; s_k^2 >= 1 there, so no division by ~0
    with np.errstate(invalid="ignore", divide="ignore"):
        s = 2.0 * np.sqrt(np.maximum(np.stack([
            1.0 + m00 + m11 + m22, 1.0 + m00 - m11 - m22,
            1.0 - m00 + m11 - m22, 1.0 - m00 - m11 + m22], axis=1), 0.0))
        cand = np.stack([
            np.stack([0.25 * s[:, 0], (m21 - m12) / s[:, 0], (m02 - m20) / s[:, 0],
                      (m10 - m01) / s[:, 0]], axis=1),
            np.stack([(m21 - m12) / s[:, 1], 0.25 * s[:, 1], (m01 + m10) / s[:, 1],
                      (m02 + m20) / s[:, 1]], axis=1),
            np.stack([(m02 - m20) / s[:, 2], (m01 + m10) / s[:, 2], 0.25 * s[:, 2],
                      (m12 + m21) / s[:, 2]], axis=1),
            np.stack([(m10 - m01) / s[:, 3], (m02 + m20) / s[:, 3], (m12 + m21) / s[:, 3],
                      0.25 * s[:, 3]], axis=1),
        ], axis=1)
    q = cand[np.arange(len(k)), k]
    return quat_normalize(q).reshape(batch + (4,))


# ------------------------------------------------------------------------------ 3-2-1 Euler angles


def dcm_from_euler(euler) -> np.ndarray:
    """``C_NB = Rz(psi) @ Ry(theta) @ Rx(phi)`` from 3-2-1 angles ``[phi, theta, psi]`` [rad]."""
    e = _as_vec(euler, "euler [phi, theta, psi]")
    cf, sf = np.cos(e[..., 0]), np.sin(e[..., 0])
    ct, st = np.cos(e[..., 1]), np.sin(e[..., 1])
    cp, sp = np.cos(e[..., 2]), np.sin(e[..., 2])
    c = np.empty(e.shape[:-1] + (3, 3))
    c[..., 0, 0] = ct * cp
    c[..., 0, 1] = sf * st * cp - cf * sp
    c[..., 0, 2] = cf * st * cp + sf * sp
    c[..., 1, 0] = ct * sp
    c[..., 1, 1] = sf * st * sp + cf * cp
    c[..., 1, 2] = cf * st * sp - sf * cp
    c[..., 2, 0] = -st
    c[..., 2, 1] = sf * ct
    c[..., 2, 2] = cf * ct
    return c


def euler_from_dcm(C_NB) -> np.ndarray:
    """3-2-1 angles ``[phi, theta, psi]`` [rad] of ``C_NB``.

    Ranges: ``phi, psi`` in (-pi, pi], ``theta`` in [-pi/2, pi/2]. At gimbal lock
    (``|theta| = pi/2``) roll and yaw are not separable; ``phi`` is then set to 0 and ``psi``
    carries the whole rotation about the vertical (below ``cos(theta) = 1e-9``).
    """
    c = _as_dcm(C_NB)
    cos_theta = np.hypot(c[..., 0, 0], c[..., 1, 0])
    theta = np.arctan2(-c[..., 2, 0], cos_theta)  # well conditioned also near ±90°
    phi = np.arctan2(c[..., 2, 1], c[..., 2, 2])
    psi = np.arctan2(c[..., 1, 0], c[..., 0, 0])
    lock = cos_theta < 1e-9
    if np.any(lock):
        # C[0,1] = sin(theta) cos(psi) sin(phi) - cos(phi) sin(psi) with phi = 0 -> -sin(psi)
        psi_lock = np.arctan2(-c[..., 0, 1], c[..., 1, 1])
        phi = np.where(lock, 0.0, phi)
        psi = np.where(lock, psi_lock, psi)
    return np.stack([phi, theta, psi], axis=-1)


def quat_from_euler(euler) -> np.ndarray:
    """``q_NB`` from 3-2-1 angles: ``q_z(psi) ⊗ q_y(theta) ⊗ q_x(phi)``, scalar part >= 0."""
    e = _as_vec(euler, "euler [phi, theta, psi]")
    hf, ht, hp = 0.5 * e[..., 0], 0.5 * e[..., 1], 0.5 * e[..., 2]
    cf, sf = np.cos(hf), np.sin(hf)
    ct, st = np.cos(ht), np.sin(ht)
    cp, sp = np.cos(hp), np.sin(hp)
    q = np.stack(
        [
            cp * ct * cf + sp * st * sf,
            cp * ct * sf - sp * st * cf,
            cp * st * cf + sp * ct * sf,
            sp * ct * cf - cp * st * sf,
        ],
        axis=-1,
    )
    return quat_normalize(q)


def euler_from_quat(q_NB) -> np.ndarray:
    """3-2-1 angles ``[phi, theta, psi]`` [rad] of a quaternion (see :func:`euler_from_dcm`)."""
    return euler_from_dcm(dcm_from_quat(q_NB))


def omega_B_from_euler_rates(euler, euler_rates) -> np.ndarray:
    """Body rates from 3-2-1 angle rates.

    ``p = phi_dot - psi_dot sin(theta)``,
    ``q = theta_dot cos(phi) + psi_dot cos(theta) sin(phi)``,
    ``r = -theta_dot sin(phi) + psi_dot cos(theta) cos(phi)``.

    Parameters
    ----------
    euler : array_like, shape (..., 3)
        ``[phi, theta, psi]`` [rad].
    euler_rates : array_like, shape (..., 3)
        ``[phi_dot, theta_dot, psi_dot]`` [rad/s].

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        ``omega_B = [p, q, r]`` [rad/s].
    """
    e = _as_vec(euler, "euler")
    r = _as_vec(euler_rates, "euler_rates")
    cf, sf = np.cos(e[..., 0]), np.sin(e[..., 0])
    ct, st = np.cos(e[..., 1]), np.sin(e[..., 1])
    dphi, dtheta, dpsi = r[..., 0], r[..., 1], r[..., 2]
    return np.stack(
        [dphi - dpsi * st, dtheta * cf + dpsi * ct * sf, -dtheta * sf + dpsi * ct * cf], axis=-1
    )


def euler_rates_from_omega_B(euler, omega_B) -> np.ndarray:
    """3-2-1 angle rates ``[phi_dot, theta_dot, psi_dot]`` [rad/s] from body rates [rad/s].

    Raises
    ------
    ValueError
        At gimbal lock (``cos(theta)`` below 1e-9), where the rates are undefined.
    """
    e = _as_vec(euler, "euler")
    w = _as_vec(omega_B, "omega_B")
    cf, sf = np.cos(e[..., 0]), np.sin(e[..., 0])
    ct, tt = np.cos(e[..., 1]), np.tan(e[..., 1])
    if np.any(np.abs(ct) < 1e-9):
        raise ValueError("Euler angle rates are undefined at pitch = ±90° (gimbal lock)")
    p, q, r = w[..., 0], w[..., 1], w[..., 2]
    return np.stack(
        [p + (q * sf + r * cf) * tt, q * cf - r * sf, (q * sf + r * cf) / ct], axis=-1
    )


# ------------------------------------------------------------------------------------ axis-angle


def _unit_axis(axis) -> np.ndarray:
    a = _as_vec(axis, "axis")
    n = np.linalg.norm(a, axis=-1, keepdims=True)
    if np.any(n < _EPS):
        raise ValueError("a rotation axis must have non-zero length")
    return a / n


def dcm_from_axis_angle(axis, angle) -> np.ndarray:
    """Rodrigues' formula ``R = I + sin(a) K + (1 - cos(a)) K^2`` (active, right-handed).

    Parameters
    ----------
    axis : array_like, shape (..., 3)
        Rotation axis (normalised here).
    angle : array_like, shape (...)
        Rotation angle [rad], positive counter-clockwise looking down the axis.
    """
    k = _unit_axis(axis)
    a = np.asarray(angle, dtype=float)
    k, a = np.broadcast_arrays(k, a[..., None])
    a = a[..., 0]
    kx, ky, kz = k[..., 0], k[..., 1], k[..., 2]
    zero = np.zeros_like(kx)
    K = np.stack(
        [np.stack([zero, -kz, ky], -1), np.stack([kz, zero, -kx], -1),
         np.stack([-ky, kx, zero], -1)],
        axis=-2,
    )
    s = np.sin(a)[..., None, None]
    c = (1.0 - np.cos(a))[..., None, None]
    return np.eye(3) + s * K + c * (K @ K)


def quat_from_axis_angle(axis, angle) -> np.ndarray:
    """``[cos(a/2), sin(a/2) k]`` for a unit axis ``k`` and angle ``a`` [rad]."""
    k = _unit_axis(axis)
    h = 0.5 * np.asarray(angle, dtype=float)[..., None]
    return np.concatenate([np.cos(h), np.sin(h) * k], axis=-1)


def axis_angle_from_quat(q) -> tuple[np.ndarray, np.ndarray]:
    """Unit axis (shape (..., 3)) and angle in [0, pi] [rad] of a quaternion.

    For the identity rotation the axis is returned as ``[1, 0, 0]``.
    """
    q = quat_normalize(q)
    v = q[..., 1:]
    s = np.linalg.norm(v, axis=-1)
    angle = 2.0 * np.arctan2(s, q[..., 0])
    safe = s > _EPS
    axis = np.where(safe[..., None], v / np.where(safe, s, 1.0)[..., None], [1.0, 0.0, 0.0])
    return axis, angle


def rotate_about_axis(v, axis, angle, origin=None) -> np.ndarray:
    """Rotate vectors (or points about ``origin``) by ``angle`` [rad] about ``axis`` (Rodrigues).

    Parameters
    ----------
    v : array_like, shape (..., 3)
        Vectors or points.
    axis : array_like, shape (3,)
        Rotation axis (a hinge line direction).
    angle : float
        [rad], right-handed about ``axis``.
    origin : array_like, shape (3,), optional
        A point on the hinge line; points are rotated about it. ``None`` rotates vectors.
    """
    v = _as_vec(v, "v")
    R = dcm_from_axis_angle(axis, angle)
    if origin is None:
        return v @ R.T
    o = _as_vec(origin, "origin")
    return (v - o) @ R.T + o


# ------------------------------------------------------------------------------ frame transforms


def rotate_B_to_N(q_NB, v_B) -> np.ndarray:
    """``v_N = C_NB @ v_B`` for one attitude (shape (4,)) and vectors of shape (..., 3)."""
    v = _as_vec(v_B, "v_B")
    C = dcm_from_quat(q_NB)
    if C.ndim == 2:
        return v @ C.T
    return np.einsum("...ij,...j->...i", C, v)


def rotate_N_to_B(q_NB, v_N) -> np.ndarray:
    """``v_B = C_NB.T @ v_N`` for one attitude (shape (4,)) and vectors of shape (..., 3)."""
    v = _as_vec(v_N, "v_N")
    C = dcm_from_quat(q_NB)
    if C.ndim == 2:
        return v @ C
    return np.einsum("...ji,...j->...i", C, v)


def transform_points_B_to_N(position_N, q_NB, p_B) -> np.ndarray:
    """Rigid transform of body-fixed points: ``p_N = position_N + C_NB @ p_B``.

    Parameters
    ----------
    position_N : array_like, shape (3,)
        Position of the body origin in N [m].
    q_NB : array_like, shape (4,)
    p_B : array_like, shape (..., 3)
        Points in body coordinates [m].
    """
    return _as_vec(position_N, "position_N") + rotate_B_to_N(q_NB, p_B)


def transform_points_N_to_B(position_N, q_NB, p_N) -> np.ndarray:
    """Inverse rigid transform: ``p_B = C_NB.T @ (p_N - position_N)``."""
    return rotate_N_to_B(q_NB, _as_vec(p_N, "p_N") - _as_vec(position_N, "position_N"))


# ------------------------------------------------------------------------------------ kinematics


def cross_matrix(v) -> np.ndarray:
    """Skew-symmetric matrix ``[v]x`` with ``[v]x @ u = v x u``, shape (..., 3, 3)."""
    v = _as_vec(v, "v")
    z = np.zeros(v.shape[:-1])
    x, y, w = v[..., 0], v[..., 1], v[..., 2]
    return np.stack([np.stack([z, -w, y], -1), np.stack([w, z, -x], -1),
                     np.stack([-y, x, z], -1)], axis=-2)


def quat_derivative(q_NB, omega_B) -> np.ndarray:
    """Quaternion kinematics ``q_dot = 1/2 q_NB ⊗ (0, omega_B)`` [1/s].

    Parameters
    ----------
    q_NB : array_like, shape (..., 4)
    omega_B : array_like, shape (..., 3)
        Angular velocity of B relative to N, in B [rad/s].
    """
    w = _as_vec(omega_B, "omega_B")
    pure = np.concatenate([np.zeros(w.shape[:-1] + (1,)), w], axis=-1)
    return 0.5 * quat_multiply(q_NB, pure)


def quat_integrate(q_NB, omega_B, dt: float) -> np.ndarray:
    """Advance ``q_NB`` over ``dt`` [s] with constant body rates (exact exponential map).

    ``q(t + dt) = q(t) ⊗ [cos(|w| dt / 2), sin(|w| dt / 2) w / |w|]``, renormalised but
    without flipping the sign (so a history of quaternions stays continuous).
    """
    w = _as_vec(omega_B, "omega_B")
    rate = np.linalg.norm(w, axis=-1)
    half = 0.5 * rate * dt
    # sin(half)/rate with its limit dt/2 at zero rate
    scale = np.where(rate > _EPS, np.sin(half) / np.where(rate > _EPS, rate, 1.0), 0.5 * dt)
    dq = np.concatenate([np.cos(half)[..., None], scale[..., None] * w], axis=-1)
    q = quat_multiply(q_NB, dq)
    return q / np.linalg.norm(q, axis=-1, keepdims=True)
