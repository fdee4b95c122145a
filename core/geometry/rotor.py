"""Rotor blade geometry: FLOWUnsteady's rotor tables, their discretisation, section polars.

Data only (no solver): a rotor is read into :class:`RotorTables` (the tabulated blade, as in
FLOWUnsteady's ``database/rotors``), then :func:`discretise_rotor` cuts one blade into elements
(:class:`RotorGeometry`). Imports numpy, scipy and ``vortexhub.core.geometry`` only.

The tables, their file layout and their readers (:class:`RotorTables`,
:class:`AirfoilStation`, :func:`read_rotor_csv`, :func:`rotor_tables_from_mapping`,
:func:`check_distribution`) are in :mod:`vortexhub.core.geometry.rotor_tables` and are
re-exported here.

Discretisation follows FLOWUnsteady ``generate_rotor`` + FLOWVLM ``_generate_blade``: each table
is first interpolated linearly onto ``n_elements + 1`` equally spaced radii from ``Rhub`` to
``Rtip`` (FLOWMath ``linear``: beyond the ends of a table, the end segment is extended, i.e.
linear extrapolation), the collective is added to the twist, and a FITPACK smoothing spline of
order ``min(spl_k, n_elements)`` and smoothing ``spl_s`` (in the data's units: m for chord, sweep
and height, deg for twist; scipy's ``UnivariateSpline`` is the same FITPACK ``curfit`` as Julia's
Dierckx) through those samples is evaluated at the element edges and midpoints. Where FITPACK
stops at its iteration limit (``ier = 3``, an error in Dierckx), the spline it returns is kept
(for the database rotors its residual is below ``s``: it fits closer than asked).

Hub frame H (every rotor module uses it): ``x_H`` is the thrust direction, blade 0 at azimuth 0
lies along ``+y_H``, ``z_H = x_H × y_H``; rotation sense ``+1`` (CW seen from behind, angular
velocity along ``+x_H``) or ``-1`` (CCW). Blade 0 at azimuth 0 moves towards ``sense · z_H``;
its leading edge is ``LE_H = (height, r, sense · sweep)`` and its trailing edge
``TE_H = LE_H + c · (-sin θ, 0, -sense · cos θ)``.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from vortexhub.core.geometry.airfoil import Polar
from vortexhub.core.geometry.rotor_tables import (
    AirfoilStation,
    RotorTables,
    check_distribution,
    read_rotor_csv,
    rotor_tables_from_mapping,
)

__all__ = ["AirfoilStation", "DEFAULT_SPLINE_K", "DEFAULT_SPLINE_S", "RotorGeometry",
           "RotorTables", "SPACINGS", "check_distribution", "discretise_rotor", "read_rotor_csv",
           "rotor_node_fractions", "rotor_tables_from_mapping", "section_polars"]

SPACINGS = ("uniform", "cosine", "tip", "linear")
"""Element spacings of :func:`rotor_node_fractions`."""

DEFAULT_SPLINE_K = 5
"""Spline order when neither the blade file nor the caller gives one (FLOWUnsteady's default)."""

DEFAULT_SPLINE_S = 1.0e-8
"""Spline smoothing when neither gives one: near interpolation, as every database rotor uses
(FLOWUnsteady's ``generate_rotor`` default 0.001 is in m² and would flatten a small blade's
chord into one polynomial)."""


# ----------------------------------------------------------------------------- polars


def _blend(a: Polar, b: Polar, weight: float) -> Polar:
    """``(1 - weight) a + weight b`` on the union of their angles, within both tables' range
    (AirfoilPrep.py ``Polar.blend``, which FLOWVLM calls)."""
    lo, hi = max(a.alpha_deg[0], b.alpha_deg[0]), min(a.alpha_deg[-1], b.alpha_deg[-1])
    alpha = np.union1d(a.alpha_deg, b.alpha_deg)
    alpha = alpha[(alpha >= lo) & (alpha <= hi)]
    if alpha.size < 2:
        raise ValueError(f"polars {a.name!r} and {b.name!r} share no range of angles to blend "
                         f"({a.alpha_deg[0]:g}..{a.alpha_deg[-1]:g} deg and "
                         f"{b.alpha_deg[0]:g}..{b.alpha_deg[-1]:g} deg)")

    def mix(key: str) -> np.ndarray:
        va = np.interp(alpha, a.alpha_deg, getattr(a, key))
        return va + weight * (np.interp(alpha, b.alpha_deg, getattr(b, key)) - va)

    re = None
    if a.reynolds is not None and b.reynolds is not None:
        re = a.reynolds + weight * (b.reynolds - a.reynolds)
    return Polar(f"{a.name}|{b.name}@{weight:.4f}", alpha, mix("cl"), mix("cd"), mix("cm"),
                 reynolds=re)


def section_polars(stations: Sequence[float], polars: Sequence[Polar],
                   positions: Sequence[float]) -> tuple[Polar, ...]:
    """The polar at each position, blended linearly between the two stations around it.

    FLOWVLM ``_calc_airfoils``: with ``s_i < p <= s_{i+1}`` the weight is
    ``w = (p - s_i) / (s_{i+1} - s_i)`` and ``cl, cd, cm = (1 - w) · polar_i + w · polar_{i+1}``
    on the union of the two tables' angles, cut to the range both cover. A position on a station
    takes that station's polar unchanged; one before the first (after the last) station takes the
    first (last) polar (FLOWUnsteady requires stations at 0 and 1, so never needs this).

    Parameters
    ----------
    stations : sequence of float
        Strictly increasing station positions (any coordinate; the rotor uses
        ``(r - Rhub) / (Rtip - Rhub)``).
    polars : sequence of Polar
        One per station.
    positions : sequence of float
        Where the polars are wanted, in the stations' coordinate.

    Returns
    -------
    tuple of Polar
        One per position.

    Raises
    ------
    ValueError
        For mismatched lengths, stations not increasing, or two neighbouring polars with no
        common angle range.
    """
    s = np.asarray(stations, dtype=float)
    if s.ndim != 1 or s.size < 1 or s.size != len(polars):
        raise ValueError(f"need one polar per station, got {s.size} stations and {len(polars)} "
                         "polars")
    if np.any(np.diff(s) <= 0):
        raise ValueError(f"stations must increase strictly, got {s.tolist()}")
    out: list[Polar] = []
    cache: dict[tuple[int, float], Polar] = {}
    for p in np.asarray(positions, dtype=float):
        if p <= s[0]:
            out.append(polars[0])
            continue
        if p >= s[-1]:
            out.append(polars[-1])
            continue
        j = int(np.searchsorted(s, p, side="left"))  # first station with s >= p
        w = float((p - s[j - 1]) / (s[j] - s[j - 1]))
        if w >= 1.0 - 1e-12:
            out.append(polars[j])
            continue
        key = (j, round(w, 12))
        if key not in cache:
            cache[key] = _blend(polars[j - 1], polars[j], w)
        out.append(cache[key])
    return tuple(out)


# ---------------------------------------------------------------------------- discretisation


def rotor_node_fractions(n_elements: int, spacing: str = "uniform",
                         ratio: float = 1.0) -> np.ndarray:
    """Element edges as fractions ``(r - Rhub) / (Rtip - Rhub)`` from 0 to 1.

    Parameters
    ----------
    n_elements : int
        ``>= 1``.
    spacing : {'uniform', 'cosine', 'tip', 'linear'}
        ``uniform``; ``cosine``: ``(1 - cos(π i/n)) / 2``, fine at hub and tip; ``tip``:
        half cosine ``sin(π/2 · i/n)``, fine at the tip; ``linear``: element lengths growing
        linearly from hub to tip, the tip element ``ratio`` times the hub element (FLOWVLM's
        ``r_lat`` / FLOWUnsteady's ``blade_r``: 1/5 refines towards the tip).
    ratio : float
        Tip over hub element length for ``linear`` [1], > 0.

    Raises
    ------
    ValueError
        For an unknown spacing, ``n_elements < 1`` or ``ratio <= 0``.
    """
    if int(n_elements) != n_elements or n_elements < 1:
        raise ValueError(f"need at least one blade element, got n_elements={n_elements}")
    t = np.linspace(0.0, 1.0, int(n_elements) + 1)
    if spacing == "uniform":
        return t
    if spacing == "cosine":
        s = 0.5 * (1.0 - np.cos(np.pi * t))
    elif spacing == "tip":
        s = np.sin(0.5 * np.pi * t)
    elif spacing == "linear":
        if not (np.isfinite(ratio) and ratio > 0):
            raise ValueError(f"spacing 'linear' needs a ratio > 0, got {ratio}")
        lengths = np.linspace(1.0, ratio, int(n_elements))
        s = np.concatenate([[0.0], np.cumsum(lengths)]) / lengths.sum()
    else:
        raise ValueError(f"unknown spacing {spacing!r}; expected one of {', '.join(SPACINGS)}")
    s[0], s[-1] = 0.0, 1.0
    return s


def _linear_extrapolating(x: np.ndarray, y: np.ndarray, xq: np.ndarray) -> np.ndarray:
    """FLOWMath ``linear``: piecewise linear, the end segments extended beyond the data."""
    i = np.clip(np.searchsorted(x, xq, side="right") - 1, 0, x.size - 2)
    return y[i] + (xq - x[i]) * (y[i + 1] - y[i]) / (x[i + 1] - x[i])


def _sense(sense: int | str) -> int:
    if isinstance(sense, str):
        if sense.upper() in ("CW", "CCW"):
            return 1 if sense.upper() == "CW" else -1
    elif sense in (1, -1):
        return int(sense)
    raise ValueError(f"sense must be 'CW' (+1) or 'CCW' (-1), got {sense!r}")


@dataclass(frozen=True)
class RotorGeometry:
    """One blade cut into elements, and what it takes to build the rotor from it.

    Parameters
    ----------
    name : str
    r_tip, r_hub : float
        [m]
    n_blades : int
    r_nodes : numpy.ndarray, shape (n + 1,)
        Element edges from ``r_hub`` to ``r_tip`` [m].
    r_mid : numpy.ndarray, shape (n,)
        Element midpoints (control points) [m].
    chord_nodes, chord_mid : numpy.ndarray
        Chord at edges and midpoints [m].
    twist_nodes_deg, twist_mid_deg : numpy.ndarray
        Chord-line angle to the rotor plane, collective included [deg]; > 0 raises the LE
        towards ``+x_H``.
    sweep_nodes, sweep_mid : numpy.ndarray
        LE ahead of the blade axis along the motion [m].
    height_nodes, height_mid : numpy.ndarray
        LE along the thrust axis ``+x_H`` [m].
    polars : tuple of Polar
        One per element (``()`` if the rotor was built without polars).
    collective_deg : float
        The collective included in the twist [deg].
    spline_k : int
        Spline order used.
    spline_s : float
        Spline smoothing used (data units).
    """

    name: str
    r_tip: float
    r_hub: float
    n_blades: int
    r_nodes: np.ndarray
    r_mid: np.ndarray
    chord_nodes: np.ndarray
    chord_mid: np.ndarray
    twist_nodes_deg: np.ndarray
    twist_mid_deg: np.ndarray
    sweep_nodes: np.ndarray
    sweep_mid: np.ndarray
    height_nodes: np.ndarray
    height_mid: np.ndarray
    polars: tuple[Polar, ...] = field(default=())
    collective_deg: float = 0.0
    spline_k: int = DEFAULT_SPLINE_K
    spline_s: float = DEFAULT_SPLINE_S

    def __post_init__(self) -> None:
        n = np.asarray(self.r_mid).size
        for key in ("r_nodes", "chord_nodes", "twist_nodes_deg", "sweep_nodes", "height_nodes",
                    "r_mid", "chord_mid", "twist_mid_deg", "sweep_mid", "height_mid"):
            arr = np.array(getattr(self, key), dtype=float)
            want = n + 1 if key.endswith(("nodes", "nodes_deg")) else n
            if arr.shape != (want,):
                raise ValueError(f"rotor {self.name!r}: {key} has shape {arr.shape}, expected "
                                 f"({want},)")
            arr.setflags(write=False)
            object.__setattr__(self, key, arr)
        if self.polars and len(self.polars) != n:
            raise ValueError(f"rotor {self.name!r}: {len(self.polars)} polars for {n} elements")
        object.__setattr__(self, "polars", tuple(self.polars))

    @property
    def n_elements(self) -> int:
        """Elements per blade."""
        return int(self.r_mid.size)

    @property
    def dr(self) -> np.ndarray:
        """Element lengths along the radius [m], shape (n,)."""
        return np.diff(self.r_nodes)

    @property
    def diameter(self) -> float:
        """``2 r_tip`` [m]."""
        return 2.0 * self.r_tip

    @property
    def disk_area(self) -> float:
        """The full disk ``π r_tip²`` [m²] (hub included, as the coefficients' reference)."""
        return float(np.pi * self.r_tip**2)

    @property
    def solidity(self) -> float:
        """``B Σ c_mid dr / (π r_tip²)`` [1]: blade area over disk area."""
        return float(self.n_blades * np.sum(self.chord_mid * self.dr) / self.disk_area)

    def blade_nodes_H(self, sense: int | str, pitch_rad: float = 0.0) -> np.ndarray:
        """Leading and trailing edge of blade 0 at azimuth 0, in the hub frame H.

        Parameters
        ----------
        sense : {+1, -1, 'CW', 'CCW'}
            ``+1``/``CW``: angular velocity along ``+x_H``; ``-1``/``CCW``: along ``-x_H``.
        pitch_rad : float
            Collective pitch added to the twist θ [rad] (the blade turns about its leading
            edge, like the twist itself); the geometry's own ``collective_deg`` is already in
            θ.

        Returns
        -------
        numpy.ndarray, shape (n + 1, 2, 3)
            ``[:, 0]`` LE ``(height, r, sense · sweep)``, ``[:, 1]`` TE
            ``LE + c · (-sin θ, 0, -sense · cos θ)`` [m]; x_H thrust, y_H along blade 0.
        """
        sg = _sense(sense)
        th = np.radians(self.twist_nodes_deg) + float(pitch_rad)
        le = np.stack([self.height_nodes, self.r_nodes, sg * self.sweep_nodes], axis=1)
        te = le + self.chord_nodes[:, None] * np.stack(
            [-np.sin(th), np.zeros_like(th), -sg * np.cos(th)], axis=1)
        return np.stack([le, te], axis=1)


def discretise_rotor(tables: RotorTables, n_elements: int, spacing: str = "uniform",
                     collective_deg: float = 0.0, spline_k: int | None = None,
                     spline_s: float | None = None, name: str | None = None,
                     spacing_ratio: float = 1.0, polar: Polar | None = None) -> RotorGeometry:
    """Cut the blade of ``tables`` into ``n_elements`` elements (FLOWUnsteady's procedure).

    Each distribution is interpolated linearly onto ``n_elements + 1`` equal radii from
    ``r_hub`` to ``r_tip``, extending a table's end segments where it does not reach the hub or
    tip (FLOWMath ``linear``); a FITPACK smoothing spline (order ``min(k, n_elements)``,
    smoothing ``s`` in the data's units) through these samples gives the values at the element
    edges (spaced by ``spacing``) and midpoints.

    Parameters
    ----------
    tables : RotorTables
    n_elements : int
        Elements per blade, ``>= 1``.
    spacing : {'uniform', 'cosine', 'tip', 'linear'}
        See :func:`rotor_node_fractions`.
    collective_deg : float
        Added to the twist [deg].
    spline_k, spline_s : optional
        Override the blade file's ``spl_k`` / ``spl_s``; defaults :data:`DEFAULT_SPLINE_K`,
        :data:`DEFAULT_SPLINE_S` if neither gives one.
    name : str, optional
        The tables' name by default.
    spacing_ratio : float
        Tip over hub element length for ``spacing='linear'``.
    polar : Polar, optional
        One polar for every element, replacing the tables' airfoils; without it and without
        airfoils in the tables the geometry has no polars.

    Raises
    ------
    ValueError
        Bad spacing or counts, a chord <= 0 after extrapolation, or polars that cannot be
        blended.
    """
    from scipy.interpolate import UnivariateSpline

    name = name or tables.name
    frac = rotor_node_fractions(n_elements, spacing, spacing_ratio)
    n = int(n_elements)
    k = spline_k if spline_k is not None else tables.spl_k
    k = DEFAULT_SPLINE_K if k is None else int(k)
    s = spline_s if spline_s is not None else tables.spl_s
    s = DEFAULT_SPLINE_S if s is None else float(s)
    if not 1 <= k <= 5:
        raise ValueError(f"rotor {name!r}: spline order must be 1..5, got {k}")
    if not (np.isfinite(s) and s >= 0):
        raise ValueError(f"rotor {name!r}: spline smoothing must be >= 0, got {s}")
    k = min(k, n)
    R, r_hub = tables.r_tip, tables.r_hub
    r_samples = np.linspace(r_hub, R, n + 1)
    r_nodes = r_hub + (R - r_hub) * frac
    r_nodes[-1] = R
    r_mid = 0.5 * (r_nodes[1:] + r_nodes[:-1])

    def evaluate(key: str, scale: float, offset: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        tab = getattr(tables, key)
        y = _linear_extrapolating(tab[:, 0] * R, tab[:, 1] * scale + offset, r_samples)
        with warnings.catch_warnings():
            # FITPACK's ier = 3 (iteration limit, "s too small") still returns a spline (for
            # the database rotors closer than s asks); Julia's Dierckx makes it an error, we
            # keep the spline
            warnings.simplefilter("ignore", UserWarning)
            spl = UnivariateSpline(r_samples, y, k=k, s=s)
        return spl(r_nodes), spl(r_mid)

    chord = evaluate("chord", R)
    twist = evaluate("twist_deg", 1.0, collective_deg)
    sweep = evaluate("sweep", R)
    height = evaluate("height", R)
    for where, vals, rr in (("edge", chord[0], r_nodes), ("midpoint", chord[1], r_mid)):
        bad = np.flatnonzero(vals <= 0)
        if bad.size:
            i = bad[0]
            raise ValueError(f"rotor {name!r}: chord {vals[i]:.3g} m <= 0 at element {where} "
                             f"r/R = {rr[i] / R:.4f} after extrapolating/splining the chord "
                             f"table; extend the table to r/R = {r_hub / R:.4f} and 1")
    if polar is not None:
        polars: tuple[Polar, ...] = (polar,) * n
    elif tables.airfoils:
        try:
            polars = section_polars([a.position for a in tables.airfoils],
                                    [a.polar for a in tables.airfoils], frac[:-1] * 0.5
                                    + frac[1:] * 0.5)
        except ValueError as exc:
            raise ValueError(f"rotor {name!r}: airfoil table: {exc}") from None
    else:
        polars = ()
    return RotorGeometry(
        name=name, r_tip=R, r_hub=r_hub, n_blades=tables.n_blades, r_nodes=r_nodes,
        r_mid=r_mid, chord_nodes=chord[0], chord_mid=chord[1], twist_nodes_deg=twist[0],
        twist_mid_deg=twist[1], sweep_nodes=sweep[0], sweep_mid=sweep[1],
        height_nodes=height[0], height_mid=height[1], polars=polars,
        collective_deg=float(collective_deg), spline_k=k, spline_s=s)
