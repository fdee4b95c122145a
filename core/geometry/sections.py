"""Planforms other than one trapezoid: spanwise stations, and named analytic planforms.

Both classes here plug into :func:`vortexhub.core.geometry.wing.mesh_wing` as
:class:`~vortexhub.core.geometry.wing.WingGeometry` does (``validate``, ``half_nodes``,
``laws``, ``semispan``, ``area``, ``mean_aerodynamic_chord``):

- :class:`SectionedGeometry`: a list of :class:`Station` (spanwise position from the root,
  chord, twist, leading-edge x offset, height) from root to tip, interpolated ``linear`` (a
  kink at every station; the nearest mesh node is moved onto each interior station so the
  kink is a node line) or ``spline`` (natural cubic spline through the stations, per quantity).
- :class:`EllipticGeometry`: ``c(y) = c0 sqrt(1 - (y / s)^2)`` with a straight unswept
  quarter-chord line (the planform of the elliptic loading of lifting-line theory); its tip
  chord is zero.

Surface frame as in :mod:`vortexhub.core.geometry.wing`: origin at the surface's position, x
forward, y along the span (root to tip), z down. A station's leading edge lies at
``x = -le_x``, its quarter chord at ``x = -(le_x + c/4)``, ``z = -z_up``; twist is nose up about
the quarter chord.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vortexhub.core.geometry.wing import Discretisation

__all__ = ["INTERPOLATIONS", "EllipticGeometry", "SectionedGeometry", "Station"]

INTERPOLATIONS = ("linear", "spline")

# Gauss-Legendre points on [0, 1]: exact for polynomials of degree 7 (c^2 of a cubic spline)
_GL_X, _GL_W = np.polynomial.legendre.leggauss(4)
_GL_X, _GL_W = 0.5 * (_GL_X + 1.0), 0.5 * _GL_W


@dataclass(frozen=True)
class Station:
    """One spanwise station of a :class:`SectionedGeometry`.

    Parameters
    ----------
    y : float
        Spanwise distance from the root [m] (0 at the root, the semispan at the tip).
    chord : float
        [m], positive.
    twist_deg : float
        Geometric twist, nose up, about the quarter chord [deg].
    le_x : float
        Leading edge aft of the surface origin [m] (sweep back: growing outboard).
    z_up : float
        Height above the surface origin [m] (dihedral: growing outboard).
    """

    y: float
    chord: float
    twist_deg: float = 0.0
    le_x: float = 0.0
    z_up: float = 0.0


def _natural_spline(x: np.ndarray, y: np.ndarray):
    """Natural cubic spline through (x, y) (x increasing): a function of an array."""
    n = x.size
    if n < 3:
        return lambda t: np.interp(t, x, y)
    h = np.diff(x)
    A = np.zeros((n, n))
    r = np.zeros(n)
    A[0, 0] = A[-1, -1] = 1.0
    for i in range(1, n - 1):
        A[i, i - 1], A[i, i], A[i, i + 1] = h[i - 1], 2.0 * (h[i - 1] + h[i]), h[i]
        r[i] = 6.0 * ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1])
    m = np.linalg.solve(A, r)  # second derivatives at the knots

    def f(t):
        t = np.asarray(t, dtype=float)
        k = np.clip(np.searchsorted(x, t, side="right") - 1, 0, n - 2)
        hk, a, b = h[k], x[k + 1] - t, t - x[k]
        return (m[k] * a ** 3 + m[k + 1] * b ** 3) / (6.0 * hk) \
            + (y[k] / hk - m[k] * hk / 6.0) * a + (y[k + 1] / hk - m[k + 1] * hk / 6.0) * b
    return f


class _Span:
    @property
    def span(self) -> float:
        """Tip-to-tip span (symmetric) or root-to-tip length [m]."""
        return 2.0 * self.semispan if self.symmetric else self.semispan


@dataclass(frozen=True)
class SectionedGeometry(_Span, Discretisation):
    """A surface given by spanwise stations from root to tip (one half if symmetric).

    Parameters
    ----------
    name : str
    stations : tuple of Station
        At least two, ``y`` strictly increasing from 0 (the root); the last is the tip.
    interpolation : str
        ``linear`` or ``spline`` (natural cubic) between the stations, for chord, twist,
        ``le_x`` and ``z_up`` alike.
    symmetric, n_span, spacing, expansion_ratio, n_chord, position_B, orientation_deg
        As in :class:`~vortexhub.core.geometry.wing.WingGeometry`.
    """

    name: str = "surface"
    stations: tuple[Station, ...] = ()
    interpolation: str = "linear"

    @property
    def semispan(self) -> float:
        """Root-to-tip length [m] (the last station's ``y``)."""
        return float(self.stations[-1].y)

    def _arrays(self):
        st = self.stations
        return (np.array([s.y for s in st]), np.array([s.chord for s in st]),
                np.array([s.twist_deg for s in st]), np.array([s.le_x for s in st]),
                np.array([s.z_up for s in st]))

    def _interp(self, values: np.ndarray):
        y = self._arrays()[0]
        if self.interpolation == "spline":
            return _natural_spline(y, values)
        return lambda t: np.interp(t, y, values)

    def laws(self, y_abs: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Chord [m], twist [rad], quarter-chord x and z [m] (surface frame) at ``|y|`` [m]."""
        _, c, tw, le, zu = self._arrays()
        chord = self._interp(c)(y_abs)
        return (chord, np.radians(self._interp(tw)(y_abs)),
                -(self._interp(le)(y_abs) + 0.25 * chord), -self._interp(zu)(y_abs))

    def _chord_integrals(self) -> tuple[float, float]:
        """Half-surface integrals of c and c^2 over y (Gauss-Legendre per station interval)."""
        y = self._arrays()[0]
        chord = self._interp(self._arrays()[1])
        a1 = a2 = 0.0
        for y0, y1 in zip(y[:-1], y[1:], strict=True):
            c = chord(y0 + (y1 - y0) * _GL_X)
            a1 += (y1 - y0) * float(_GL_W @ c)
            a2 += (y1 - y0) * float(_GL_W @ (c * c))
        return a1, a2

    @property
    def area(self) -> float:
        """Projected planform area of the interpolated chord law [m^2] (both halves)."""
        return (2.0 if self.symmetric else 1.0) * self._chord_integrals()[0]

    @property
    def mean_aerodynamic_chord(self) -> float:
        """MAC = ∫c² dy / ∫c dy [m]."""
        a1, a2 = self._chord_integrals()
        return a2 / a1

    def validate(self) -> None:
        """Raise ``ValueError`` naming the station or parameter at fault."""
        self.check_counts(self.name)
        if self.interpolation not in INTERPOLATIONS:
            raise ValueError(f"surface {self.name!r}: interpolation must be one of "
                             f"{', '.join(INTERPOLATIONS)}, got {self.interpolation!r}")
        if len(self.stations) < 2:
            raise ValueError(f"surface {self.name!r}: sections need at least two stations "
                             f"(root and tip), got {len(self.stations)}")
        y, c, *rest = self._arrays()
        for k, arr in enumerate((y, c, *rest)):
            if not np.all(np.isfinite(arr)):
                i = int(np.flatnonzero(~np.isfinite(arr))[0])
                key = ("y", "chord", "twist_deg", "le_x", "z_up")[k]
                raise ValueError(f"surface {self.name!r}: station {i}: {key} must be finite")
        if y[0] != 0.0:
            raise ValueError(f"surface {self.name!r}: station 0 must be the root (y = 0), "
                             f"got y = {y[0]:g} m")
        bad = np.flatnonzero(np.diff(y) <= 0.0)
        if bad.size:
            i = int(bad[0]) + 1
            raise ValueError(f"surface {self.name!r}: stations must run root to tip with y "
                             f"increasing: station {i} (y = {y[i]:g} m) is not outboard of "
                             f"station {i - 1} (y = {y[i - 1]:g} m)")
        if np.any(c <= 0.0):
            i = int(np.flatnonzero(c <= 0.0)[0])
            raise ValueError(f"surface {self.name!r}: station {i}: chord must be > 0, "
                             f"got {c[i]:g} m")
        if self.interpolation == "spline":
            t = np.linspace(0.0, y[-1], 50 * y.size + 1)
            neg = t[self._interp(c)(t) <= 0.0]
            if neg.size:
                raise ValueError(f"surface {self.name!r}: the chord spline through the "
                                 f"stations drops to zero or below at y = {neg[0]:g} m; use "
                                 f"interpolation: linear or add stations")
        if self.interpolation == "linear" and y.size > 2:
            self._snapped()  # enough nodes for the stations

    def _snapped(self) -> np.ndarray:
        s = self.spaced_nodes()
        y = self._arrays()[0]
        used = set()
        for yk in y[1:-1]:
            i = int(np.argmin(np.abs(s - yk)))
            if i in used or i in (0, s.size - 1):
                raise ValueError(f"surface {self.name!r}: n_span {self.n_span} is too small "
                                 f"to put a node line at every station (station at y = "
                                 f"{yk:g} m); raise n_span")
            used.add(i)
            s[i] = yk
        if np.any(np.diff(s) <= 0.0):
            raise ValueError(f"surface {self.name!r}: n_span {self.n_span} is too small to "
                             f"put a node line at every station; raise n_span")
        return s

    def half_nodes(self) -> np.ndarray:
        """Root-to-tip node positions [m]: the spacing's nodes, with (linear interpolation)
        the nearest one moved onto each interior station, so that every kink is a node line."""
        if self.interpolation == "linear" and len(self.stations) > 2:
            return self._snapped()
        return self.spaced_nodes()


@dataclass(frozen=True)
class EllipticGeometry(_Span, Discretisation):
    """Elliptic planform ``c(y) = c0 sqrt(1 - (y/s)^2)`` (s the semispan), straight unswept
    quarter-chord line, no twist.

    Parameters
    ----------
    name : str
    span_m : float
        Tip-to-tip span of a symmetric surface, root-to-tip of a one-sided one [m].
    root_chord : float
        ``c0`` [m].
    symmetric, n_span, spacing, expansion_ratio, n_chord, position_B, orientation_deg
        As in :class:`~vortexhub.core.geometry.wing.WingGeometry`; ``cosine`` spacing puts
        the nodes at equal steps of the angle θ of ``y = s cos θ`` (the natural variable of
        an elliptic wing); the meshed area is then ``π b c0/4 · sin(π/n)/(π/n)`` for ``n``
        elements across a symmetric span.
    """

    name: str = "surface"
    span_m: float = 1.0
    root_chord: float = 1.0

    @property
    def semispan(self) -> float:
        """Root-to-tip length [m]."""
        return 0.5 * self.span_m if self.symmetric else self.span_m

    def laws(self, y_abs: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Chord [m], twist [rad], quarter-chord x and z [m] (surface frame) at ``|y|`` [m]."""
        r = np.clip(1.0 - (y_abs / self.semispan) ** 2, 0.0, None)
        chord = self.root_chord * np.sqrt(r)
        zero = np.zeros_like(chord)
        return chord, zero, zero - 0.25 * self.root_chord, zero

    @property
    def area(self) -> float:
        """π s c0 / 2 per half: π b c0 / 4 for a symmetric surface [m^2]."""
        return (2.0 if self.symmetric else 1.0) * 0.25 * np.pi * self.semispan * self.root_chord

    @property
    def mean_aerodynamic_chord(self) -> float:
        """MAC = 8 c0 / (3π) [m]."""
        return 8.0 * self.root_chord / (3.0 * np.pi)

    def validate(self) -> None:
        """Raise ``ValueError`` naming the parameter at fault."""
        self.check_counts(self.name)
        if not (np.isfinite(self.span_m) and self.span_m > 0):
            raise ValueError(f"surface {self.name!r}: planform span must be finite and > 0")
        if not (np.isfinite(self.root_chord) and self.root_chord > 0):
            raise ValueError(f"surface {self.name!r}: planform root_chord must be finite "
                             f"and > 0")

    def half_nodes(self) -> np.ndarray:
        """Root-to-tip node positions [m] of the spacing."""
        return self.spaced_nodes()
