"""Wing geometry: a trapezoidal lifting surface meshed into a structured grid of nodes.

A :class:`WingGeometry` describes the planform (span, chord and taper, sweep, dihedral, linear
twist), its discretisation (spanwise spacing, chordwise panels) and its placement in the body
frame. :func:`mesh_wing` turns it into a :class:`WingMesh`: node coordinates in the body frame
``B`` (x forward, y right, z down) on a grid of ``n_span + 1`` spanwise by ``n_chord + 1``
chordwise nodes, ordered from the left tip (or the root of a one-sided surface) to the right tip
and from the leading edge to the trailing edge. The geometry knows nothing about solvers.

Surface frame: origin at the root leading edge, axes parallel to ``B`` before the placement
rotation. A station at spanwise distance ``eta`` [m] from the root has its quarter-chord point at
``x = -c_root/4 - eta tan(sweep_c/4)``, ``y = eta``, ``z = -eta tan(dihedral)``; the section is
twisted nose-up by ``twist(eta)`` about that point. The mean line is flat (camber is carried by
the polar only).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from vortexhub.core.geometry.spacing import spacing_nodes
from vortexhub.core.kinematics.frames import dcm_from_euler

__all__ = ["Discretisation", "WingGeometry", "WingMesh", "mesh_wing"]


@dataclass(frozen=True, kw_only=True)
class Discretisation:
    """Spanwise and chordwise elements and placement, shared by every planform (keyword-only
    fields; meanings as in :class:`WingGeometry`)."""

    symmetric: bool = True
    n_span: int = 40
    spacing: str = "uniform"
    expansion_ratio: float = 1.0
    n_chord: int = 1
    position_B: tuple[float, float, float] = (0.0, 0.0, 0.0)
    orientation_deg: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def check_counts(self, name: str) -> None:
        """Raise ``ValueError`` for an odd ``n_span`` of a symmetric surface or no elements."""
        if self.symmetric and self.n_span % 2:
            raise ValueError(f"surface {name!r}: a symmetric surface needs an even n_span, "
                             f"got {self.n_span}")
        if self.n_span < 1 or self.n_chord < 1:
            raise ValueError(f"surface {name!r}: n_span and n_chord must be >= 1")

    def spaced_nodes(self) -> np.ndarray:
        """Root-to-tip node positions [m] of one half by ``spacing`` (needs ``semispan``)."""
        n_half = self.n_span // 2 if self.symmetric else self.n_span
        s = spacing_nodes(self.spacing, n_half, self.expansion_ratio)
        return s * self.semispan


@dataclass(frozen=True)
class WingGeometry(Discretisation):
    """Planform, discretisation and placement of one lifting surface.

    Parameters
    ----------
    name : str
        Surface name (used in signal names ``aero/<name>/CL``).
    span : float
        Tip-to-tip span of a symmetric surface, root-to-tip of a one-sided one [m].
    root_chord : float
        Chord at the root [m].
    taper : float
        Tip chord over root chord [1].
    sweep_deg : float
        Sweep angle [deg] of the line given by ``sweep_ref``.
    sweep_ref : str
        ``"leading_edge"`` or ``"quarter_chord"``.
    dihedral_deg : float
        Dihedral [deg], tips up for positive values.
    twist_root_deg, twist_tip_deg : float
        Geometric twist [deg], nose up positive, linear along the span, about the quarter chord.
    symmetric : bool
        Two mirrored halves (True) or one side from the root along +y (False).
    n_span : int
        Spanwise elements across the whole surface (even for a symmetric one).
    spacing : str
        ``uniform``, ``cosine`` (fine at the tips) or ``geometric``.
    expansion_ratio : float
        For ``geometric``: root element length over tip element length [1].
    n_chord : int
        Chordwise panels (1 = lifting line).
    position_B : tuple of float
        Root leading edge in the body frame [m].
    orientation_deg : tuple of float
        Roll, pitch, yaw (3-2-1) [deg] of the surface frame relative to ``B`` (a fin: roll -90).
    """

    name: str
    span: float
    root_chord: float
    taper: float = 1.0
    sweep_deg: float = 0.0
    sweep_ref: str = "leading_edge"
    dihedral_deg: float = 0.0
    twist_root_deg: float = 0.0
    twist_tip_deg: float = 0.0

    @property
    def semispan(self) -> float:
        """Root-to-tip length along y [m]."""
        return 0.5 * self.span if self.symmetric else self.span

    @property
    def tip_chord(self) -> float:
        """Tip chord [m]."""
        return self.root_chord * self.taper

    @property
    def area(self) -> float:
        """Projected planform area [m^2] (both halves of a symmetric surface)."""
        halves = 2.0 if self.symmetric else 1.0
        return halves * 0.5 * (self.root_chord + self.tip_chord) * self.semispan

    @property
    def mean_aerodynamic_chord(self) -> float:
        """MAC of a trapezoid, 2/3 c_r (1 + λ + λ²)/(1 + λ) [m]."""
        lam = self.taper
        return 2.0 / 3.0 * self.root_chord * (1.0 + lam + lam * lam) / (1.0 + lam)

    def tan_sweep_quarter(self) -> float:
        """tan of the quarter-chord sweep [1]."""
        t = np.tan(np.radians(self.sweep_deg))
        if self.sweep_ref == "quarter_chord":
            return float(t)
        # x_LE = -eta tan(L_LE); x_qc = x_LE - c(eta)/4 with c linear in eta
        dc = (self.tip_chord - self.root_chord) / self.semispan
        return float(t + 0.25 * dc)

    def validate(self) -> None:
        """Raise ``ValueError`` naming the first inconsistent parameter."""
        if self.span <= 0 or self.root_chord <= 0:
            raise ValueError(f"surface {self.name!r}: span and root_chord must be positive")
        if self.taper <= 0:
            raise ValueError(f"surface {self.name!r}: taper must be positive")
        if self.sweep_ref not in ("leading_edge", "quarter_chord"):
            raise ValueError(f"surface {self.name!r}: sweep_ref must be 'leading_edge' or "
                             f"'quarter_chord', got {self.sweep_ref!r}")
        self.check_counts(self.name)

    def half_nodes(self) -> np.ndarray:
        """Root-to-tip spanwise node positions [m] of one half."""
        return self.spaced_nodes()

    def laws(self, y_abs: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Chord [m], twist [rad], quarter-chord x and z [m] (surface frame) at ``|y|`` [m]."""
        a = y_abs / self.semispan  # 0 at root, 1 at tip
        chord = self.root_chord * (1.0 + (self.taper - 1.0) * a)
        twist = np.radians(self.twist_root_deg + (self.twist_tip_deg - self.twist_root_deg) * a)
        x_qc = -0.25 * self.root_chord - y_abs * self.tan_sweep_quarter()
        z_qc = -y_abs * np.tan(np.radians(self.dihedral_deg))
        return chord, twist, x_qc, z_qc


@dataclass
class WingMesh:
    """Structured grid of one surface in the body frame.

    Attributes
    ----------
    name : str
    nodes_B : numpy.ndarray, shape (n_span + 1, n_chord + 1, 3)
        Node coordinates [m]; axis 0 spanwise (left to right), axis 1 LE to TE.
    eta_nodes : numpy.ndarray, shape (n_span + 1,)
        Signed spanwise coordinate of the node lines in the surface frame [m] (negative on the
        left half).
    chord_strip : numpy.ndarray, shape (n_span,)
        Chord at the middle of each strip [m].
    semispan : float
        Root-to-tip length [m] (``2y/b = eta / semispan``).
    area : float
        Projected planform area [m^2].
    mac : float
        Mean aerodynamic chord [m].
    """

    name: str
    nodes_B: np.ndarray
    eta_nodes: np.ndarray
    chord_strip: np.ndarray
    semispan: float
    area: float
    mac: float
    extra: dict = field(default_factory=dict)

    @property
    def n_span(self) -> int:
        """Spanwise strips."""
        return self.nodes_B.shape[0] - 1

    @property
    def n_chord(self) -> int:
        """Chordwise panels per strip."""
        return self.nodes_B.shape[1] - 1

    @property
    def eta_strip(self) -> np.ndarray:
        """Signed spanwise coordinate of the strip centres [m]."""
        return 0.5 * (self.eta_nodes[1:] + self.eta_nodes[:-1])


def mesh_wing(geom, chord_spacing: str = "uniform") -> WingMesh:
    """Mesh a planform into a :class:`WingMesh` (body-frame nodes).

    Parameters
    ----------
    geom : WingGeometry, SectionedGeometry or EllipticGeometry
        Any planform with ``validate()``, ``half_nodes()``, ``laws(|y|)``, ``semispan``,
        ``area``, ``mean_aerodynamic_chord``, ``symmetric``, ``n_chord``, ``position_B`` and
        ``orientation_deg`` (:mod:`vortexhub.core.geometry.sections` has the other two).
    chord_spacing : str
        ``uniform`` or ``cosine`` chordwise node distribution.

    Returns
    -------
    WingMesh
    """
    geom.validate()
    half = geom.half_nodes()
    eta = np.concatenate([-half[::-1], half[1:]]) if geom.symmetric else half
    chord, twist, x_qc, z_qc = geom.laws(np.abs(eta))
    if chord_spacing == "uniform":
        xi = np.linspace(0.0, 1.0, geom.n_chord + 1)
    elif chord_spacing == "cosine":
        xi = 0.5 * (1.0 - np.cos(np.pi * np.linspace(0.0, 1.0, geom.n_chord + 1)))
    else:
        raise ValueError(f"chord_spacing must be 'uniform' or 'cosine', got {chord_spacing!r}")
    rel = (xi[None, :] - 0.25) * chord[:, None]  # distance aft of the quarter chord [m]
    local = np.empty((eta.size, xi.size, 3))
    local[..., 0] = x_qc[:, None] - rel * np.cos(twist)[:, None]
    local[..., 1] = eta[:, None]
    local[..., 2] = z_qc[:, None] + rel * np.sin(twist)[:, None]
    C = dcm_from_euler(np.radians(np.asarray(geom.orientation_deg, dtype=float)))
    nodes_B = local @ C.T + np.asarray(geom.position_B, dtype=float)
    chord_strip = 0.5 * (chord[1:] + chord[:-1])
    return WingMesh(name=geom.name, nodes_B=nodes_B, eta_nodes=eta, chord_strip=chord_strip,
                    semispan=geom.semispan, area=geom.area, mac=geom.mean_aerodynamic_chord)
