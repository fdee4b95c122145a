"""What goes into and comes out of the JSBSim wrapper, in SI and our frames.

:class:`InitialState` (the initial conditions the wrapper sets) and :class:`State` (what it
reads back each step), with the per-step conversions of JSBSim's direction-cosine matrix to a
quaternion and 3-2-1 angles. Frames as in ``vortexhub.adapters.jsbsim``: ``N`` North-East-Down
of the start point, ``B`` x forward, y right, z down. Plain Python and numpy only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["InitialState", "State"]


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b for two 3-vectors (cheaper than ``numpy.cross`` on the hot path)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


def _quat_from_dcm(c: list) -> np.ndarray:
    """Scalar-first unit quaternion (w >= 0) of one DCM given as nested lists (Shepperd).

    Same convention as :func:`vortexhub.core.kinematics.frames.quat_from_dcm` (checked by the
    tests); written out for one matrix because it runs every step.
    """
    tr = c[0][0] + c[1][1] + c[2][2]
    if tr >= c[0][0] and tr >= c[1][1] and tr >= c[2][2]:
        s = 2.0 * math.sqrt(1.0 + tr)
        q = [0.25 * s, (c[2][1] - c[1][2]) / s, (c[0][2] - c[2][0]) / s, (c[1][0] - c[0][1]) / s]
    elif c[0][0] >= c[1][1] and c[0][0] >= c[2][2]:
        s = 2.0 * math.sqrt(1.0 + c[0][0] - c[1][1] - c[2][2])
        q = [(c[2][1] - c[1][2]) / s, 0.25 * s, (c[0][1] + c[1][0]) / s, (c[0][2] + c[2][0]) / s]
    elif c[1][1] >= c[2][2]:
        s = 2.0 * math.sqrt(1.0 - c[0][0] + c[1][1] - c[2][2])
        q = [(c[0][2] - c[2][0]) / s, (c[0][1] + c[1][0]) / s, 0.25 * s, (c[1][2] + c[2][1]) / s]
    else:
        s = 2.0 * math.sqrt(1.0 - c[0][0] - c[1][1] + c[2][2])
        q = [(c[1][0] - c[0][1]) / s, (c[0][2] + c[2][0]) / s, (c[1][2] + c[2][1]) / s, 0.25 * s]
    n = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    if q[0] < 0.0:
        n = -n
    return np.array(q) / n


def _euler_from_dcm(c: list) -> np.ndarray:
    """3-2-1 angles of one DCM (as :func:`vortexhub.core.kinematics.frames.euler_from_dcm`)."""
    s_theta = min(1.0, max(-1.0, -c[2][0]))
    if abs(s_theta) > 1.0 - 1e-12:
        return np.array([0.0, math.asin(s_theta), math.atan2(-c[0][1], c[1][1])])
    return np.array([math.atan2(c[2][1], c[2][2]), math.asin(s_theta),
                     math.atan2(c[1][0], c[0][0])])


@dataclass(frozen=True)
class InitialState:
    """Initial conditions (SI, our frames).

    Attributes
    ----------
    altitude : float
        Altitude of the CG above sea level [m].
    latitude, longitude : float
        Geodetic latitude and longitude of the start point [rad] (round Earth only; the flat
        Earth starts at 0, 0).
    euler : tuple of 3 float
        Roll, pitch, yaw (3-2-1) of B relative to N [rad].
    v_B, v_N : tuple of 3 float, optional
        Velocity of the CG relative to the ground, in B or in N [m/s]; give at most one.
    omega_B : tuple of 3 float
        Body rates relative to N [rad/s].
    """

    altitude: float = 1000.0
    latitude: float = 0.0
    longitude: float = 0.0
    euler: tuple[float, float, float] = (0.0, 0.0, 0.0)
    v_B: tuple[float, float, float] | None = None
    v_N: tuple[float, float, float] | None = None
    omega_B: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        if self.v_B is not None and self.v_N is not None:
            raise ValueError("initial state: give v_B or v_N, not both")


@dataclass
class State:
    """The vehicle state in SI and our frames (see the module docstring).

    Attributes
    ----------
    t : float
        JSBSim's simulation time [s].
    position_N, v_N : numpy.ndarray (3,)
        Reference point relative to the start point [m]; its velocity [m/s], in N.
    v_B : numpy.ndarray (3,)
        Velocity of the CG relative to the ground, in B [m/s].
    q_NB : numpy.ndarray (4,)
        Attitude quaternion, scalar first, rotating B vectors into N.
    euler : numpy.ndarray (3,)
        Roll, pitch, yaw (3-2-1) [rad].
    omega_B : numpy.ndarray (3,)
        Body rates relative to N [rad/s].
    altitude : float
        Altitude of the reference point above sea level [m].
    airspeed, alpha, beta : float
        True airspeed [m/s], angle of attack and sideslip [rad] (JSBSim's).
    gamma : float
        Flight-path angle, positive climbing, from ``v_N`` [rad].
    rho : float
        Standard-atmosphere density at the CG [kg/m^3].
    g : float
        Gravitational acceleration at the CG [m/s^2].
    """

    t: float
    position_N: np.ndarray
    v_N: np.ndarray
    v_B: np.ndarray
    q_NB: np.ndarray
    euler: np.ndarray
    omega_B: np.ndarray
    altitude: float
    airspeed: float
    alpha: float
    beta: float
    gamma: float
    rho: float
    g: float
