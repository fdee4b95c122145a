"""A vehicle: lifting surfaces in the body frame, tilting systems, and its placement in N.

The vehicle holds every surface mesh in the body frame ``B``; :meth:`Vehicle.place` applies the
tilting systems (in ``B``) and then the rigid transform of the vehicle state
``p_N = position_N + C_NB p_B`` (``vortexhub.core.kinematics.frames``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from vortexhub.core.geometry.wing import WingMesh
from vortexhub.core.kinematics.frames import (
    quat_integrate,
    quat_normalize,
    transform_points_B_to_N,
)
from vortexhub.core.kinematics.systems import TiltingSystem

__all__ = ["Reference", "Surface", "Vehicle", "VehicleState"]


@dataclass
class VehicleState:
    """Rigid-body state of the vehicle (docs/design.md §3 signal names).

    Parameters
    ----------
    position_N : numpy.ndarray, shape (3,)
        Reference point in the world frame [m].
    q_NB : numpy.ndarray, shape (4,)
        Attitude quaternion, scalar first, rotating B vectors into N.
    v_N : numpy.ndarray, shape (3,)
        Velocity of the reference point in N [m/s].
    omega_B : numpy.ndarray, shape (3,)
        Angular velocity of B relative to N, in B [rad/s].
    """

    position_N: np.ndarray
    q_NB: np.ndarray
    v_N: np.ndarray
    omega_B: np.ndarray

    def __post_init__(self) -> None:
        self.position_N = np.asarray(self.position_N, dtype=float).reshape(3)
        self.q_NB = quat_normalize(np.asarray(self.q_NB, dtype=float).reshape(4))
        self.v_N = np.asarray(self.v_N, dtype=float).reshape(3)
        self.omega_B = np.asarray(self.omega_B, dtype=float).reshape(3)

    def extrapolated(self, dt: float) -> VehicleState:
        """The state ``dt`` [s] later at constant velocity and body rates (negative: earlier)."""
        return VehicleState(self.position_N + self.v_N * dt,
                            quat_integrate(self.q_NB, self.omega_B, dt), self.v_N.copy(),
                            self.omega_B.copy())


@dataclass
class Surface:
    """One lifting surface of the vehicle.

    Parameters
    ----------
    mesh : WingMesh
        Body-frame mesh.
    polar : Polar or None
        Section polar for the parasitic drag (one per surface).
    shed_wake : bool
        Whether the trailing edge sheds particles.
    """

    mesh: WingMesh
    polar: object | None = None
    shed_wake: bool = True

    @property
    def name(self) -> str:
        """Surface name."""
        return self.mesh.name


@dataclass(frozen=True)
class Reference:
    """Reference values of the vehicle coefficients.

    Parameters
    ----------
    area : float
        [m^2]
    chord : float
        For pitching moments [m].
    span : float
        [m]
    point_B : tuple of float
        Moment reference point in B [m].
    """

    area: float
    chord: float
    span: float
    point_B: tuple[float, float, float] = (0.0, 0.0, 0.0)


def check_tilting(surface_names, systems) -> dict[str, str]:
    """Check that tilting systems name existing surfaces, each surface in one system at most.

    Parameters
    ----------
    surface_names : iterable of str
    systems : mapping of system name -> list of surface names

    Returns
    -------
    dict
        Surface name -> name of its tilting system.

    Raises
    ------
    ValueError
        Naming the system and the surface at fault.
    """
    names = list(surface_names)
    owner: dict[str, str] = {}
    for sys_name, members in systems.items():
        for sname in members:
            if sname not in names:
                raise ValueError(f"tilting system {sys_name!r}: unknown surface {sname!r} "
                                 f"(surfaces: {', '.join(names)})")
            if sname in owner:
                raise ValueError(f"surface {sname!r} is in two tilting systems "
                                 f"({owner[sname]!r}, {sys_name!r})")
            owner[sname] = sys_name
    return owner


@dataclass
class Vehicle:
    """Surfaces, tilting systems and reference values.

    Parameters
    ----------
    surfaces : list of Surface
    tilting : list of TiltingSystem
    reference : Reference
    """

    surfaces: list[Surface]
    tilting: list[TiltingSystem] = field(default_factory=list)
    reference: Reference | None = None

    def __post_init__(self) -> None:
        names = [s.name for s in self.surfaces]
        if len(set(names)) != len(names):
            raise ValueError(f"surface names must be unique, got {names}")
        check_tilting(names, {sys.name: sys.surfaces for sys in self.tilting})
        self._tilt_of = {sname: sys for sys in self.tilting for sname in sys.surfaces}
        if self.reference is None:
            m = self.surfaces[0].mesh
            self.reference = Reference(m.area, m.mac, 2.0 * m.semispan)

    @property
    def surface_names(self) -> list[str]:
        """Names of the surfaces, in lattice order."""
        return [s.name for s in self.surfaces]

    def nodes_B(self, tilts: dict[str, float] | None = None) -> list[np.ndarray]:
        """Surface nodes in B after tilting (angles [rad] by system name)."""
        tilts = tilts or {}
        out = []
        for s in self.surfaces:
            nodes = s.mesh.nodes_B
            sys = self._tilt_of.get(s.name)
            if sys is not None:
                nodes = sys.apply(nodes, tilts.get(sys.name, 0.0))
            out.append(nodes)
        return out

    def place(self, state: VehicleState, tilts: dict[str, float] | None = None) -> list:
        """Surface nodes in N for a vehicle state and tilt angles [rad]."""
        return [transform_points_B_to_N(state.position_N, state.q_NB, n)
                for n in self.nodes_B(tilts)]

    def reference_point_N(self, state: VehicleState) -> np.ndarray:
        """Moment reference point in N [m]."""
        return transform_points_B_to_N(state.position_N, state.q_NB,
                                       np.asarray(self.reference.point_B, dtype=float))
