"""A rotor on the vehicle: its hub frame in the body frame, its blades at an azimuth.

Hub frame H (docs/theory_rotor.md "Geometry"): ``x_H`` along the rotor axis in the thrust
direction, blade 0 at azimuth 0 along ``+y_H``, ``z_H = x_H × y_H``. The hub frame's ``y_H``
is the body direction ``+y_B`` made orthogonal to the axis (``+x_B`` where the axis is within
25° of ``y_B``), so a rotor with ``axis_B = [0, 0, -1]`` (lifting, thrust up) has
``y_H = y_B`` and ``z_H = x_B``.

Rotation sense, seen from behind (looking along the thrust direction): ``CW`` turns about
``+x_H`` (sense +1), ``CCW`` about ``-x_H`` (sense -1); blade b sits at azimuth
``ψ + index + 2π b / B`` and blade points are rotated about ``x_H`` by ``sense · azimuth``.

The azimuth ψ itself is the engine's state (integrated from the rotor system's RPM); this
module only places the geometry.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from vortexhub.core.geometry.rotor import RotorGeometry

__all__ = ["RPM_TO_RAD_S", "Rotor", "hub_frame_B"]

RPM_TO_RAD_S = 2.0 * np.pi / 60.0  # [rad/s per rev/min]


def hub_frame_B(axis_B) -> np.ndarray:
    """Rotation matrix (3, 3) whose columns are ``x_H, y_H, z_H`` in B (module docstring)."""
    x = np.asarray(axis_B, dtype=float)
    x = x / np.linalg.norm(x)
    ref = np.array([0.0, 1.0, 0.0])
    if abs(x @ ref) > np.cos(np.radians(25.0)):
        ref = np.array([1.0, 0.0, 0.0])
    y = ref - (ref @ x) * x
    y /= np.linalg.norm(y)
    return np.column_stack([x, y, np.cross(x, y)])


@dataclass
class Rotor:
    """One rotor of the vehicle.

    Parameters
    ----------
    name : str
        Rotor name (its signals are ``aero/<name>/*``).
    geometry : RotorGeometry
        Blade geometry in the hub frame, with its per-element polars.
    sense : int
        +1 ``CW`` or -1 ``CCW`` seen from behind.
    position_B : numpy.ndarray, shape (3,)
        Hub centre in B [m].
    axis_B : numpy.ndarray, shape (3,)
        Thrust direction in B (normalised here).
    system : str
        Rotor system; its speed is ``vehicle/rpm/<system>`` [rev/min].
    index_rad : float
        Azimuth of blade 0 at t = 0 [rad].
    shed_hub : bool
        Whether the hub-end node sheds its trailing vortex.
    coefficients : callable
        ``coefficients(alpha_rad) -> (cl, cd, cm)`` of the elements (a PolarTable's).
    hub_tip_loss : tuple or None
        ``((hub t1..t4), (tip t1..t4))`` of the loss factor, or None.
    compressible : bool
        Prandtl–Glauert factor on the section lift.
    """

    name: str
    geometry: RotorGeometry  # noqa: F821 (type only)
    sense: int
    position_B: np.ndarray
    axis_B: np.ndarray
    system: str
    index_rad: float = 0.0
    shed_hub: bool = False
    coefficients: object = None
    hub_tip_loss: tuple | None = None
    compressible: bool = True
    C_BH: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        if self.sense not in (1, -1):
            raise ValueError(f"rotor {self.name!r}: sense must be +1 (CW) or -1 (CCW)")
        self.position_B = np.asarray(self.position_B, dtype=float).reshape(3)
        self.C_BH = hub_frame_B(self.axis_B)
        self.axis_B = self.C_BH[:, 0].copy()
        self._blade_H = self.geometry.blade_nodes_H(self.sense)
        self._pitch_H = (0.0, self._blade_H)  # (collective [rad], blade nodes at it)

    @property
    def n_blades(self) -> int:
        """Number of blades."""
        return int(self.geometry.n_blades)

    @property
    def n_elements(self) -> int:
        """Elements per blade."""
        return int(self.geometry.r_mid.size)

    @property
    def blade_names(self) -> list[str]:
        """Lattice names of the blades, ``<rotor>#b<k>``."""
        return [f"{self.name}#b{k}" for k in range(self.n_blades)]

    def blade_azimuths(self, azimuth_rad: float) -> np.ndarray:
        """Azimuth of every blade [rad] for the rotor azimuth ψ (blade 0)."""
        return (azimuth_rad + self.index_rad
                + 2.0 * np.pi * np.arange(self.n_blades) / self.n_blades)

    def blade_H(self, collective_rad: float = 0.0) -> np.ndarray:
        """Nodes (n+1, 2, 3) of blade 0 in H at a collective pitch [rad] added to the twist."""
        if collective_rad == 0.0:
            return self._blade_H
        if self._pitch_H[0] != collective_rad:
            self._pitch_H = (collective_rad,
                             self.geometry.blade_nodes_H(self.sense, collective_rad))
        return self._pitch_H[1]

    def blade_nodes_B(self, azimuth_rad: float,
                      collective_rad: float = 0.0) -> list[np.ndarray]:
        """Nodes (n+1, 2, 3) of every blade in B [m] at the rotor azimuth ψ [rad] and a
        collective pitch [rad] added to the twist (positive raises the leading edge)."""
        blade = self.blade_H(collective_rad)
        out = []
        for psi in self.blade_azimuths(azimuth_rad):
            a = self.sense * psi
            c, s = np.cos(a), np.sin(a)
            R_x = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
            out.append(self.position_B + blade @ (self.C_BH @ R_x).T)
        return out

    def omega_H(self, rpm: float) -> float:
        """Signed spin rate about ``+x_H`` [rad/s] for a speed [rev/min] (>= 0)."""
        return self.sense * float(rpm) * RPM_TO_RAD_S
