"""Signals of the aero engine's lifting-surface part (names and units: docs/design.md §3)."""

from __future__ import annotations

import numpy as np

from vortexhub.core.bus import Signal
from vortexhub.core.kinematics.vehicle import Vehicle, VehicleState

__all__ = ["STATE_INPUTS", "surface_inputs", "surface_outputs"]

STATE_INPUTS = ("vehicle/position_N", "vehicle/q_NB", "vehicle/v_N", "vehicle/omega_B")


def surface_inputs(vehicle: Vehicle, default: VehicleState) -> list[Signal]:
    """Optional vehicle-state and tilt inputs; unconnected ones hold the engine's default."""
    return [
        Signal("vehicle/position_N", "m", (3,), frame="N", start=default.position_N,
               optional=True, doc="reference point in the world frame"),
        Signal("vehicle/q_NB", "1", (4,), start=default.q_NB, optional=True,
               doc="attitude quaternion, scalar first, B -> N"),
        Signal("vehicle/v_N", "m/s", (3,), frame="N", start=default.v_N, optional=True,
               doc="velocity of the reference point"),
        Signal("vehicle/omega_B", "rad/s", (3,), frame="B", start=default.omega_B,
               optional=True, doc="body rates"),
    ] + [Signal(f"vehicle/tilt/{s.name}", "rad", (), start=0.0, optional=True,
                doc=f"tilt angle of system {s.name}") for s in vehicle.tilting]


def surface_outputs(vehicle: Vehicle) -> list[Signal]:
    """Loads, coefficients, sectional arrays and lifting lines of every surface."""
    out = [
        Signal("aero/force_B", "N", (3,), frame="B", doc="aerodynamic force on the vehicle"),
        Signal("aero/moment_B", "N*m", (3,), frame="B",
               doc="aerodynamic moment about the reference point"),
        Signal("aero/CL", doc="lift coefficient, whole vehicle (wind axes)"),
        Signal("aero/CD", doc="drag coefficient, whole vehicle (wind axes)"),
        Signal("aero/CY", doc="side-force coefficient, whole vehicle (wind axes)"),
        Signal("aero/Cm", doc="pitching-moment coefficient about the reference point"),
    ]
    n_seg = 0
    for s in vehicle.surfaces:
        n, nm = s.mesh.n_span, s.name
        n_seg += n * s.mesh.n_chord
        out += [Signal(f"aero/{nm}/{c}", doc=f"{c} of surface {nm} (its own area and MAC)")
                for c in ("CL", "CD", "CY", "Cm")]
        zeros = np.zeros(n)
        out += [
            Signal(f"aero/{nm}/cl_span", "1", (n,), start=zeros,
                   doc=f"sectional lift coefficient of {nm} (per unit span, q c)"),
            Signal(f"aero/{nm}/cd_span", "1", (n,), start=zeros,
                   doc=f"sectional drag coefficient of {nm} (induced + parasitic)"),
            Signal(f"aero/{nm}/y_span", "m", (n,), start=s.mesh.eta_strip,
                   doc=f"spanwise coordinate of the strip centres of {nm}"),
            Signal(f"aero/{nm}/eta_span", "1", (n,), start=s.mesh.eta_strip / s.mesh.semispan,
                   doc=f"strip centres of {nm} as 2y/b"),
            Signal(f"aero/{nm}/gamma_span", "m^2/s", (n,), start=zeros,
                   doc=f"circulation leaving each strip of {nm} at the trailing edge"),
        ]
    out.append(Signal("aero/lifting_lines_N", "m", (-1, 2, 3), frame="N", start=None,
                      doc="bound-vortex segments (ends a, b) of every ring"))
    return out
