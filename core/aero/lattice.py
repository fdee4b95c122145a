"""Vortex lattice of ring vortices on structured surface grids (one chordwise ring = lifting line).

Discretisation (Katz & Plotkin, Low-Speed Aerodynamics, §12.3 and §13.11), per panel (i, k) of
a grid of nodes ``P[j, k]`` (j spanwise, k from LE to TE):

- the leading segment of ring (i, k) lies on the panel's quarter line, from ``Q[i, k]`` to
  ``Q[i+1, k]`` with ``Q[j, k] = P[j, k] + (P[j, k+1] - P[j, k]) / 4``;
- its rear segment lies on the next panel's quarter line; the last ring of a strip has no rear
  segment: its two side legs run to the trailing edge and stop there (a horseshoe open at the
  trailing edge). The wake that continues them is made of vortex particles, shed every step;
- the control point is at 3/4 of the panel chord, mid-span; the normal is the cross product of
  the panel diagonals, pointing to the lifting side (``-z`` of a flat wing in ``B``).

With one chordwise panel this is the lifting line FLOWUnsteady uses: the bound vortex at the
quarter chord, the control point at the three-quarter chord, the trailing legs to the trailing
edge. The unknowns are the ring circulations Γ [m^2/s]; the bound vortex of ring (i, k) carries
``Γ[i, k] - Γ[i, k-1]`` and the trailing edge of strip i the strip circulation ``Γ[i, n_chord-1]``.

:class:`Lattice` holds every surface of a vehicle as flat arrays (AeroSandbox/PteraSoftware
style: built once per geometry update, then only numbers move).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vortexhub.core.aero.biot_savart import segments_normalwash_matrix, segments_velocity

__all__ = ["Lattice", "SurfaceSlice", "build_lattice", "te_closure_legs", "te_closure_segments",
           "with_segments", "with_straight_wake"]


@dataclass(frozen=True)
class SurfaceSlice:
    """Where one surface sits in the flat arrays of a :class:`Lattice`.

    Attributes
    ----------
    name : str
    n_span, n_chord : int
    elem0 : int
        First unknown (ring) index; ring (i, k) is ``elem0 + i * n_chord + k``.
    strip0 : int
        First strip index in the lattice's strip arrays.
    te0 : int
        First trailing-edge node index in the lattice's trailing-edge arrays.
    """

    name: str
    n_span: int
    n_chord: int
    elem0: int
    strip0: int
    te0: int

    @property
    def n_elem(self) -> int:
        """Rings of the surface."""
        return self.n_span * self.n_chord

    @property
    def elems(self) -> slice:
        """Slice of the surface's rings."""
        return slice(self.elem0, self.elem0 + self.n_elem)

    @property
    def strips(self) -> slice:
        """Slice of the surface's strips."""
        return slice(self.strip0, self.strip0 + self.n_span)

    @property
    def te_nodes(self) -> slice:
        """Slice of the surface's trailing-edge nodes (``n_span + 1``)."""
        return slice(self.te0, self.te0 + self.n_span + 1)


@dataclass
class Lattice:
    """Flat arrays of a vortex lattice in one frame (the world frame ``N`` in the engine).

    Attributes (n rings, s segments, m strips, t trailing-edge nodes)
    ----------
    cp, normal : (n, 3)
        Control points [m] and unit normals.
    seg_p1, seg_p2 : (s, 3)
        Segment end points [m]; ``seg_owner`` (s,) ring index, ``seg_coef`` (s,) ±1.
    bound_a, bound_b : (n, 3)
        Leading (bound) segment of every ring [m]; ``bound_mid`` its midpoint.
    ring_area : (n,)
        Area between the ring's bound segment and the next one (or the trailing edge) [m^2]:
        the area over which the ring's dΓ/dt acts.
    ring_strip : (n,) int
        Strip of each ring; ``ring_first`` (n,) bool: first ring of its strip.
    te : (t, 3)
        Trailing-edge nodes [m]; ``te_shed`` (t,) bool: the surface sheds a wake.
    strip_le, strip_te : (m, 3)
        Leading and trailing edge midpoints of every strip [m].
    strip_width : (m,)
        Spanwise width of every strip in the surface frame [m] (|Δη|).
    strip_chord : (m,)
        Chord at the strip centre [m].
    strip_last_ring : (m,) int
        Last ring of each strip (whose circulation leaves at the trailing edge).
    surfaces : list of SurfaceSlice
    eps : float
        Relative core size of the segments [1].
    """

    cp: np.ndarray
    normal: np.ndarray
    seg_p1: np.ndarray
    seg_p2: np.ndarray
    seg_owner: np.ndarray
    seg_coef: np.ndarray
    bound_a: np.ndarray
    bound_b: np.ndarray
    ring_area: np.ndarray
    ring_strip: np.ndarray
    ring_first: np.ndarray
    te: np.ndarray
    te_shed: np.ndarray
    strip_le: np.ndarray
    strip_te: np.ndarray
    strip_width: np.ndarray
    strip_chord: np.ndarray
    strip_last_ring: np.ndarray
    surfaces: list[SurfaceSlice]
    eps: float = 1e-6

    @property
    def n_elem(self) -> int:
        """Number of unknowns (rings)."""
        return self.cp.shape[0]

    @property
    def n_strips(self) -> int:
        """Number of spanwise strips."""
        return self.strip_le.shape[0]

    @property
    def bound_mid(self) -> np.ndarray:
        """Midpoints of the bound segments [m]."""
        return 0.5 * (self.bound_a + self.bound_b)

    def normalwash_matrix(self) -> np.ndarray:
        """Influence matrix (n, n): normal velocity at each control point per unit Γ_j."""
        return segments_normalwash_matrix(self.cp, self.normal, self.seg_p1, self.seg_p2,
                                          self.seg_owner, self.seg_coef, self.n_elem, self.eps)

    def velocity(self, targets: np.ndarray, gamma: np.ndarray) -> np.ndarray:
        """Velocity [m/s] induced by the lattice with ring circulations ``gamma`` at targets."""
        g = self.seg_coef * gamma[self.seg_owner]
        return segments_velocity(np.ascontiguousarray(targets, dtype=float), self.seg_p1,
                                 self.seg_p2, g, self.eps)

    def bound_gamma(self, gamma: np.ndarray) -> np.ndarray:
        """Net circulation on every bound segment, ``Γ[i, k] - Γ[i, k-1]`` [m^2/s]."""
        net = gamma.copy()
        prev = np.where(self.ring_first, -1, np.arange(self.n_elem) - 1)
        net[~self.ring_first] -= gamma[prev[~self.ring_first]]
        return net

    def surface_index(self, part: str) -> np.ndarray:
        """Index in :attr:`surfaces` of every ring (``part="elems"``) or trailing-edge node
        (``part="te_nodes"``), int64."""
        n = self.n_elem if part == "elems" else self.te.shape[0]
        out = np.empty(n, dtype=np.int64)
        for i, s in enumerate(self.surfaces):
            out[getattr(s, part)] = i
        return out

    def strip_gamma(self, gamma: np.ndarray) -> np.ndarray:
        """Circulation leaving every strip at its trailing edge [m^2/s]."""
        return gamma[self.strip_last_ring]

    def te_trailing_gamma(self, gamma: np.ndarray) -> np.ndarray:
        """Circulation of the trailing vortex leaving every trailing-edge node [m^2/s].

        Positive along the downstream direction: ``Γ_strip[j-1] - Γ_strip[j]`` with zero beyond
        the tips.
        """
        gs = self.strip_gamma(gamma)
        out = np.zeros(self.te.shape[0])
        for s in self.surfaces:
            g = gs[s.strips]
            node = np.zeros(s.n_span + 1)
            node[1:] += g
            node[:-1] -= g
            out[s.te_nodes] = node
        return out

    def segments_for_static_particles(self, gamma: np.ndarray):
        """Midpoints [m] and vector strengths Γ·dl [m^3/s] of every lattice segment."""
        g = self.seg_coef * gamma[self.seg_owner]
        mid = 0.5 * (self.seg_p1 + self.seg_p2)
        return mid, (self.seg_p2 - self.seg_p1) * g[:, None]


def _surface_arrays(nodes: np.ndarray):
    """Quarter points, control points, normals, areas and segments of one grid."""
    ns, nc = nodes.shape[0] - 1, nodes.shape[1] - 1
    d = nodes[:, 1:] - nodes[:, :-1]
    Q = nodes[:, :-1] + 0.25 * d  # (ns+1, nc, 3)
    R = np.concatenate([Q[:, 1:], nodes[:, -1:]], axis=1)  # rear line of every ring
    p75 = nodes[:, :-1] + 0.75 * d
    cp = 0.5 * (p75[1:] + p75[:-1])
    diag1 = nodes[1:, 1:] - nodes[:-1, :-1]
    diag2 = nodes[:-1, 1:] - nodes[1:, :-1]
    nrm = np.cross(diag2, diag1)
    nrm /= np.linalg.norm(nrm, axis=-1, keepdims=True)
    a1 = R[1:] - Q[:-1]
    a2 = R[:-1] - Q[1:]
    area = 0.5 * np.linalg.norm(np.cross(a1, a2), axis=-1)
    segs_p1, segs_p2, owner, coef = [], [], [], []
    idx = np.arange(ns * nc).reshape(ns, nc)
    # front (bound) segments
    segs_p1.append(Q[:-1].reshape(-1, 3))
    segs_p2.append(Q[1:].reshape(-1, 3))
    owner.append(idx.ravel())
    coef.append(np.ones(ns * nc))
    # right side: Q[i+1,k] -> R[i+1,k]; left side: R[i,k] -> Q[i,k]
    segs_p1.append(Q[1:].reshape(-1, 3))
    segs_p2.append(R[1:].reshape(-1, 3))
    owner.append(idx.ravel())
    coef.append(np.ones(ns * nc))
    segs_p1.append(R[:-1].reshape(-1, 3))
    segs_p2.append(Q[:-1].reshape(-1, 3))
    owner.append(idx.ravel())
    coef.append(np.ones(ns * nc))
    if nc > 1:  # rear segments of the inner rings: Q[i+1,k+1] -> Q[i,k+1]
        segs_p1.append(Q[1:, 1:].reshape(-1, 3))
        segs_p2.append(Q[:-1, 1:].reshape(-1, 3))
        owner.append(idx[:, :-1].ravel())
        coef.append(np.ones(ns * (nc - 1)))
    return dict(
        cp=cp.reshape(-1, 3), normal=nrm.reshape(-1, 3),
        bound_a=Q[:-1].reshape(-1, 3), bound_b=Q[1:].reshape(-1, 3), ring_area=area.ravel(),
        seg_p1=np.concatenate(segs_p1), seg_p2=np.concatenate(segs_p2),
        seg_owner=np.concatenate(owner), seg_coef=np.concatenate(coef),
        te=nodes[:, -1].copy(),
        strip_le=0.5 * (nodes[1:, 0] + nodes[:-1, 0]),
        strip_te=0.5 * (nodes[1:, -1] + nodes[:-1, -1]),
    )


def build_lattice(grids, names, eta_nodes, chords, shed, eps: float = 1e-6) -> Lattice:
    """Assemble the lattice of several surfaces.

    Parameters
    ----------
    grids : list of numpy.ndarray, each (n_span + 1, n_chord + 1, 3)
        Node coordinates of every surface in the working frame [m].
    names : list of str
    eta_nodes : list of numpy.ndarray, each (n_span + 1,)
        Spanwise node coordinates in the surface frame [m] (strip widths).
    chords : list of numpy.ndarray, each (n_span,)
        Strip chords [m].
    shed : list of bool
        Whether each surface sheds a wake from its trailing edge.
    eps : float
        Relative core size of the segments [1].
    """
    parts = {k: [] for k in ("cp", "normal", "bound_a", "bound_b", "ring_area", "seg_p1",
                             "seg_p2", "seg_owner", "seg_coef", "te", "strip_le", "strip_te")}
    ring_strip, ring_first, te_shed, widths, chord_l, last = [], [], [], [], [], []
    surfaces = []
    e0 = s0 = t0 = 0
    for nodes, name, eta, chord, sh in zip(grids, names, eta_nodes, chords, shed, strict=True):
        nodes = np.asarray(nodes, dtype=float)
        ns, nc = nodes.shape[0] - 1, nodes.shape[1] - 1
        arr = _surface_arrays(nodes)
        arr["seg_owner"] = arr["seg_owner"] + e0
        for k in parts:
            parts[k].append(arr[k])
        ring_strip.append(np.repeat(np.arange(ns) + s0, nc))
        first = np.zeros((ns, nc), dtype=bool)
        first[:, 0] = True
        ring_first.append(first.ravel())
        te_shed.append(np.full(ns + 1, bool(sh)))
        widths.append(np.abs(np.diff(np.asarray(eta, dtype=float))))
        chord_l.append(np.asarray(chord, dtype=float))
        last.append(e0 + np.arange(ns) * nc + nc - 1)
        surfaces.append(SurfaceSlice(name, ns, nc, e0, s0, t0))
        e0 += ns * nc
        s0 += ns
        t0 += ns + 1
    cat = {k: np.ascontiguousarray(np.concatenate(v)) for k, v in parts.items()}
    cat["seg_owner"] = cat["seg_owner"].astype(np.int64)
    return Lattice(**cat, ring_strip=np.concatenate(ring_strip),
                   ring_first=np.concatenate(ring_first), te_shed=np.concatenate(te_shed),
                   strip_width=np.concatenate(widths), strip_chord=np.concatenate(chord_l),
                   strip_last_ring=np.concatenate(last), surfaces=surfaces, eps=eps)


def with_straight_wake(lat: Lattice, direction: np.ndarray, length: float) -> Lattice:
    """Copy of ``lat`` whose open trailing legs continue as straight vortices.

    The classic steady horseshoe lattice (Katz & Plotkin §12.3): every shedding strip's legs go
    on from the trailing edge along ``direction`` for ``length`` [m] (take ~1000 spans for the
    semi-infinite limit). Used as the steady reference of the particle-wake solution.

    Parameters
    ----------
    lat : Lattice
    direction : numpy.ndarray, shape (3,)
        Downstream direction (normalised here).
    length : float
        Leg length [m].
    """
    u = np.asarray(direction, dtype=float)
    u = u / np.linalg.norm(u)
    p1, p2, owner, coef = [lat.seg_p1], [lat.seg_p2], [lat.seg_owner], [lat.seg_coef]
    for s in lat.surfaces:
        te = lat.te[s.te_nodes]
        if not lat.te_shed[s.te0]:
            continue
        ring = lat.strip_last_ring[s.strips]
        far = te + length * u
        # right leg of strip i continues aft from te[i+1]; left leg comes forward into te[i]
        p1 += [te[1:], far[:-1]]
        p2 += [far[1:], te[:-1]]
        owner += [ring, ring]
        coef += [np.ones(s.n_span), np.ones(s.n_span)]
    out = Lattice(**{**lat.__dict__})
    out.seg_p1 = np.ascontiguousarray(np.concatenate(p1))
    out.seg_p2 = np.ascontiguousarray(np.concatenate(p2))
    out.seg_owner = np.concatenate(owner).astype(np.int64)
    out.seg_coef = np.concatenate(coef)
    return out


def te_closure_segments(lat: Lattice, offset: np.ndarray | None = None):
    """Spanwise segments along the shedding trailing edges, one per strip.

    Segment i runs from ``te[i+1]`` to ``te[i]`` and belongs to the strip's last ring: with
    circulation ``Γ_i - Γ_i^prev`` it is the vortex shed at the trailing edge in the current step
    (the rear segment of Katz & Plotkin's last surface ring net of the first wake ring, §13.11),
    which makes the unsteady shedding implicit in the solve.

    Parameters
    ----------
    lat : Lattice
    offset : numpy.ndarray, shape (t, 3), optional
        Displacement of every trailing-edge node [m]: the segments run between the displaced
        nodes (the newest shed vortex a fraction of the step's gap behind the trailing edge,
        ``wake.te_offset``); the ring's legs continued from the trailing edge to them are
        :func:`te_closure_legs`.

    Returns
    -------
    p1, p2 : numpy.ndarray, shape (k, 3)
    owner : numpy.ndarray of int64, shape (k,)
    """
    te_all = lat.te if offset is None else lat.te + offset
    p1, p2, owner = [], [], []
    for s in lat.surfaces:
        if not lat.te_shed[s.te0]:
            continue
        te = te_all[s.te_nodes]
        p1.append(te[1:])
        p2.append(te[:-1])
        owner.append(lat.strip_last_ring[s.strips])
    return _stacked(p1, p2, owner)


def te_closure_legs(lat: Lattice, offset: np.ndarray):
    """The legs of every shedding strip's last ring continued from the trailing edge by
    ``offset`` (t, 3) [m], to the spanwise segments of :func:`te_closure_segments`.

    Strip i's legs: ``te[i+1] -> te[i+1] + o[i+1]`` (downstream, as the ring's leg at node
    i + 1) and ``te[i] + o[i] -> te[i]``, both owned by the strip's last ring, so that with the
    displaced spanwise segment the ring is closed.

    Returns
    -------
    p1, p2 : numpy.ndarray, shape (k, 3)
    owner : numpy.ndarray of int64, shape (k,)
    """
    p1, p2, owner = [], [], []
    for s in lat.surfaces:
        if not lat.te_shed[s.te0]:
            continue
        te = lat.te[s.te_nodes]
        o = offset[s.te_nodes]
        ring = lat.strip_last_ring[s.strips]
        p1 += [te[1:], te[:-1] + o[:-1]]
        p2 += [te[1:] + o[1:], te[:-1]]
        owner += [ring, ring]
    return _stacked(p1, p2, owner)


def _stacked(p1, p2, owner):
    if not p1:
        z = np.zeros((0, 3))
        return z, z.copy(), np.zeros(0, dtype=np.int64)
    return (np.ascontiguousarray(np.concatenate(p1)), np.ascontiguousarray(np.concatenate(p2)),
            np.concatenate(owner).astype(np.int64))


def with_segments(lat: Lattice, p1: np.ndarray, p2: np.ndarray, owner: np.ndarray) -> Lattice:
    """Copy of ``lat`` with extra segments (coefficient +1 on their owners' circulation)."""
    out = Lattice(**{**lat.__dict__})
    out.seg_p1 = np.ascontiguousarray(np.concatenate([lat.seg_p1, p1]))
    out.seg_p2 = np.ascontiguousarray(np.concatenate([lat.seg_p2, p2]))
    out.seg_owner = np.concatenate([lat.seg_owner, owner]).astype(np.int64)
    out.seg_coef = np.concatenate([lat.seg_coef, np.ones(len(owner))])
    return out
