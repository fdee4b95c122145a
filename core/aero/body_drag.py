"""Parasite drag of a vehicle's body (fuselage, frame, landing gear): a drag area per body axis.

The body is not meshed; its drag is the quadratic law of a bluff body with one drag area
``(C_D A)_i`` [m^2] per body axis i (x forward, y right, z down):

    F_B,i = -½ ρ |V| (C_D A)_i V_B,i,        M_B = (p_B - r_B) × F_B,

with ``V_B = C_BN (v_N - u_inf_N)`` the airspeed of the reference point in B [m/s], ``p_B`` the
point where the drag acts and ``r_B`` the moment reference point. Along one axis it is the
familiar ``D = ½ ρ V² C_D A``; between axes it interpolates as the projected areas do (e.g. a
multirotor frame: small ``x``/``y`` areas, a larger ``z`` area for climb and descent). The
induced velocity of the rotors or wings at the body is not included (the body sits in the free
stream of the vehicle's own motion).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["BodyDrag", "body_drag_loads"]


@dataclass(frozen=True)
class BodyDrag:
    """Drag areas and point of application of a vehicle's body.

    Parameters
    ----------
    cd_area_B : numpy.ndarray, shape (3,)
        Drag area ``C_D A`` along the body axes x, y, z [m^2], >= 0.
    point_B : numpy.ndarray, shape (3,)
        Where the drag acts, in B [m].
    """

    cd_area_B: np.ndarray
    point_B: np.ndarray


def body_drag_loads(body: BodyDrag, airspeed_B: np.ndarray, rho: float,
                    reference_B: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Body drag force [N] and its moment about the reference point [N*m], both in B.

    Parameters
    ----------
    body : BodyDrag
    airspeed_B : numpy.ndarray, shape (3,)
        Airspeed of the reference point in B, ``C_BN (v_N - u_inf_N)`` [m/s].
    rho : float
        Air density [kg/m^3].
    reference_B : numpy.ndarray, shape (3,)
        Moment reference point in B [m].
    """
    v = np.asarray(airspeed_B, dtype=float)
    force_B = -0.5 * rho * float(np.linalg.norm(v)) * np.asarray(body.cd_area_B) * v
    moment_B = np.cross(np.asarray(body.point_B) - np.asarray(reference_B), force_B)
    return force_B, moment_B
