"""Velocity induced by straight vortex segments (Biot–Savart), compiled with numba.

A segment from ``p1`` to ``p2`` with circulation Γ [m^2/s] induces at ``x``

    u = Γ/(4π) (r1 × r2) / (|r1 × r2|² + (ε |r0|)²) · r0 · (r1/|r1| - r2/|r2|),

with ``r1 = x - p1``, ``r2 = x - p2``, ``r0 = p2 - p1`` (Katz & Plotkin, Low-Speed Aerodynamics,
Eq. 10.115). The term ``(ε |r0|)²`` regularises the line within a distance ``ε |r0|`` of it
(a core proportional to the segment length, as FLOWVLM and AVL do), so a control point never sees
a singular value; on the segment's own axis the velocity is zero.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

__all__ = ["segments_velocity", "segments_normalwash_matrix"]

_INV_4PI = 1.0 / (4.0 * math.pi)


@njit(cache=True, inline="always", fastmath=True)
def _segment_unit(x0, x1, x2, a0, a1, a2, b0, b1, b2, eps2):
    """Velocity per unit circulation at (x0, x1, x2) from the segment a -> b (branch free, so
    that the loops over segments vectorise; zero when x is on an end point)."""
    r1x, r1y, r1z = x0 - a0, x1 - a1, x2 - a2
    r2x, r2y, r2z = x0 - b0, x1 - b1, x2 - b2
    r0x, r0y, r0z = b0 - a0, b1 - a1, b2 - a2
    cx = r1y * r2z - r1z * r2y
    cy = r1z * r2x - r1x * r2z
    cz = r1x * r2y - r1y * r2x
    c2 = cx * cx + cy * cy + cz * cz
    l2 = r0x * r0x + r0y * r0y + r0z * r0z
    m1 = r1x * r1x + r1y * r1y + r1z * r1z
    m2 = r2x * r2x + r2y * r2y + r2z * r2z
    ok = m1 > 1e-300 and m2 > 1e-300
    i1 = 1.0 / math.sqrt(m1 if ok else 1.0)
    i2 = 1.0 / math.sqrt(m2 if ok else 1.0)
    dot = (r0x * (r1x * i1 - r2x * i2) + r0y * (r1y * i1 - r2y * i2)
           + r0z * (r1z * i1 - r2z * i2))
    f = _INV_4PI * dot / (c2 + eps2 * l2 + 1e-300)
    f = f if ok else 0.0
    return f * cx, f * cy, f * cz


@njit(cache=True)
def _columns(p1, p2):
    """The segments' end points as six contiguous columns (unit-stride loads in the loops)."""
    return (np.ascontiguousarray(p1[:, 0]), np.ascontiguousarray(p1[:, 1]),
            np.ascontiguousarray(p1[:, 2]), np.ascontiguousarray(p2[:, 0]),
            np.ascontiguousarray(p2[:, 1]), np.ascontiguousarray(p2[:, 2]))


@njit(cache=True, parallel=True, fastmath=True)
def segments_velocity(targets, p1, p2, gamma, eps):
    """Velocity [m/s] at every target from every segment.

    Parameters
    ----------
    targets : numpy.ndarray, shape (nt, 3)
        Evaluation points [m].
    p1, p2 : numpy.ndarray, shape (ns, 3)
        Segment start and end points [m].
    gamma : numpy.ndarray, shape (ns,)
        Circulation of each segment [m^2/s], positive along p1 -> p2 (right-hand rule).
    eps : float
        Core size relative to the segment length [1].

    Returns
    -------
    numpy.ndarray, shape (nt, 3)
    """
    nt = targets.shape[0]
    ax, ay, az, bx, by, bz = _columns(p1, p2)
    g = np.ascontiguousarray(gamma)
    out = np.zeros((nt, 3))
    eps2 = eps * eps
    for i in prange(nt):
        x0, x1, x2 = targets[i, 0], targets[i, 1], targets[i, 2]
        u0 = 0.0
        u1 = 0.0
        u2 = 0.0
        for s in range(ax.shape[0]):
            v0, v1, v2 = _segment_unit(x0, x1, x2, ax[s], ay[s], az[s], bx[s], by[s], bz[s],
                                       eps2)
            u0 += g[s] * v0
            u1 += g[s] * v1
            u2 += g[s] * v2
        out[i, 0] = u0
        out[i, 1] = u1
        out[i, 2] = u2
    return out


@njit(cache=True, parallel=True, fastmath=True)
def segments_normalwash_matrix(targets, normals, p1, p2, owner, coef, n_unknowns, eps):
    """Influence matrix ``A[i, j]``: normal velocity at target i per unit unknown j.

    Segment s carries the circulation ``coef[s] * Gamma[owner[s]]``.

    Parameters
    ----------
    targets, normals : numpy.ndarray, shape (nt, 3)
        Control points [m] and their unit normals.
    p1, p2 : numpy.ndarray, shape (ns, 3)
        Segment end points [m].
    owner : numpy.ndarray of int64, shape (ns,)
        Unknown each segment belongs to.
    coef : numpy.ndarray, shape (ns,)
        Multiplier of the unknown on each segment (±1 for ring sides).
    n_unknowns : int
    eps : float
        Relative core size [1].

    Returns
    -------
    numpy.ndarray, shape (nt, n_unknowns)
    """
    nt = targets.shape[0]
    ns = p1.shape[0]
    ax, ay, az, bx, by, bz = _columns(p1, p2)
    A = np.zeros((nt, n_unknowns))
    eps2 = eps * eps
    for i in prange(nt):
        x0, x1, x2 = targets[i, 0], targets[i, 1], targets[i, 2]
        n0, n1, n2 = normals[i, 0], normals[i, 1], normals[i, 2]
        wash = np.empty(ns)  # every segment's normal wash (vectorised), then scattered
        for s in range(ns):
            v0, v1, v2 = _segment_unit(x0, x1, x2, ax[s], ay[s], az[s], bx[s], by[s], bz[s],
                                       eps2)
            wash[s] = coef[s] * (v0 * n0 + v1 * n1 + v2 * n2)
        for s in range(ns):
            A[i, owner[s]] += wash[s]
    return A
