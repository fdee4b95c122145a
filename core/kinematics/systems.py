"""Systems of surfaces that move together: tilting systems and the kinematic velocity.

A :class:`TiltingSystem` is a group of surfaces rotating about a hinge line fixed in the body
frame by a commanded angle (a control surface, a canard, a whole tilting wing), FLOWUnsteady's
``tilting_systems``. Wake-shedding and solved systems are sets of surface names kept by the
vehicle.

The kinematic velocity of any point of the geometry comes from its displacement over the step
(Alvarez & Ning 2022, Eq. 7):

    u_kin = -(x(t) - x(t - Δt)) / Δt,

the velocity of the air relative to the moving point, so translation, rotation and tilting are
all handled the same way, whatever produced the motion.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vortexhub.core.kinematics.frames import rotate_about_axis

__all__ = ["TiltingSystem", "kinematic_velocity"]


@dataclass(frozen=True)
class TiltingSystem:
    """Surfaces that rotate together about a body-fixed hinge line.

    Parameters
    ----------
    name : str
        System name; its angle arrives on ``vehicle/tilt/<name>`` [rad].
    surfaces : tuple of str
        Names of the surfaces it carries.
    hinge_point_B : tuple of float
        A point of the hinge line in the body frame [m].
    hinge_axis_B : tuple of float
        Hinge direction in the body frame; positive angles rotate right-handed about it
        (about +y: nose up).
    offset_rad : float
        Angle added to the commanded one [rad] (a fixed incidence).
    """

    name: str
    surfaces: tuple[str, ...]
    hinge_point_B: tuple[float, float, float] = (0.0, 0.0, 0.0)
    hinge_axis_B: tuple[float, float, float] = (0.0, 1.0, 0.0)
    offset_rad: float = 0.0

    def apply(self, points_B: np.ndarray, angle_rad: float) -> np.ndarray:
        """Rotate body-frame points about the hinge by ``angle_rad + offset_rad``."""
        total = float(angle_rad) + self.offset_rad
        if total == 0.0:
            return points_B
        return rotate_about_axis(points_B, self.hinge_axis_B, total, origin=self.hinge_point_B)


def kinematic_velocity(x_now: np.ndarray, x_prev: np.ndarray, dt: float) -> np.ndarray:
    """``-(x_now - x_prev) / dt`` [m/s]: air velocity relative to moving points (still air)."""
    if dt <= 0:
        raise ValueError(f"the time step must be positive, got {dt}")
    return -(np.asarray(x_now) - np.asarray(x_prev)) / dt
