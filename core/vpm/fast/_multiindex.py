"""Cartesian multi-index tables for the Taylor-series fast multipole method.

A multi-index ``m = (m_x, m_y, m_z)`` labels the monomial ``h^m = h_x^m_x h_y^m_y h_z^m_z``.
All tables below are built once per expansion order ``p`` in Python and passed to the numba
kernels as flat integer/float arrays (the kernels loop over table rows).

Conventions (see docs/theory_fast.md):

- multipole of a cell about its centre ``z``:  ``M_n = sum_j q_j (y_j - z)^n``
- Taylor coefficients of ``1/|x|``:            ``a_m(R) = D^m (1/|R|) / m!``
- local expansion about ``z_A``:               ``phi(x) = sum_k L_k (x - z_A)^k``
- M2L:  ``L_k += sum_n (-1)^|n| C(n+k, k) M_n a_{n+k}(z_A - z_B)``,  ``|n| + |k| <= p``
"""

from functools import lru_cache
from math import comb

import numpy as np


def _multi_indices(p):
    """All multi-indices of total degree <= p, ordered by degree then lexicographically."""
    out = []
    for deg in range(p + 1):
        for i in range(deg, -1, -1):
            for j in range(deg - i, -1, -1):
                out.append((i, j, deg - i - j))
    return out


def n_terms(p):
    """Number of monomials of total degree <= p [1]."""
    return (p + 1) * (p + 2) * (p + 3) // 6


@lru_cache(maxsize=16)
def tables(p):
    """Return the index tables for expansion order ``p`` as a dict of numpy arrays."""
    idx = _multi_indices(p)
    pos = {m: i for i, m in enumerate(idx)}
    nt = len(idx)
    deg = np.array([sum(m) for m in idx], dtype=np.int64)

    # monomials: h^m = h^(m - e_axis) * h_axis  (row per m >= 1)
    mono = np.zeros((nt, 2), dtype=np.int64)
    # Taylor recurrence of 1/|R|: index of m - e_i and m - 2 e_i (nt = a zero slot when absent)
    rec = np.full((nt, 6), nt, dtype=np.int64)
    for t, m in enumerate(idx):
        if t == 0:
            continue
        axis = next(a for a in range(3) if m[a] > 0)
        prev = list(m)
        prev[axis] -= 1
        mono[t] = (pos[tuple(prev)], axis)
        for a in range(3):
            if m[a] >= 1:
                q = list(m)
                q[a] -= 1
                rec[t, a] = pos[tuple(q)]
            if m[a] >= 2:
                q = list(m)
                q[a] -= 2
                rec[t, 3 + a] = pos[tuple(q)]

    # M2L rows: (k, n, n+k, coefficient)
    m2l_i, m2l_c = [], []
    for k in idx:
        for n in idx:
            if sum(n) + sum(k) > p:
                continue
            nk = (n[0] + k[0], n[1] + k[1], n[2] + k[2])
            c = (-1) ** sum(n) * comb(nk[0], k[0]) * comb(nk[1], k[1]) * comb(nk[2], k[2])
            m2l_i.append((pos[k], pos[n], pos[nk]))
            m2l_c.append(float(c))

    # shift rows (big >= small componentwise): (big, small, big - small, C(big, small))
    sh_i, sh_c = [], []
    for b in idx:
        for s in idx:
            if all(s[a] <= b[a] for a in range(3)):
                d = (b[0] - s[0], b[1] - s[1], b[2] - s[2])
                sh_i.append((pos[b], pos[s], pos[d]))
                sh_c.append(float(comb(b[0], s[0]) * comb(b[1], s[1]) * comb(b[2], s[2])))

    # L2P gradient rows: (k, axis, k - e_axis, k_axis)
    gr_i, gr_c = [], []
    # L2P Hessian rows: (k, pair 0..5 = xx yy zz xy xz yz, k - e_i - e_j, factor)
    he_i, he_c = [], []
    pairs = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)]
    for k in idx:
        for a in range(3):
            if k[a] >= 1:
                q = list(k)
                q[a] -= 1
                gr_i.append((pos[k], a, pos[tuple(q)]))
                gr_c.append(float(k[a]))
        for h, (a, b) in enumerate(pairs):
            q = list(k)
            q[a] -= 1
            fa = q[a] + 1
            q[b] -= 1
            if min(q) < 0:
                continue
            f = fa * (q[b] + 1)
            he_i.append((pos[k], h, pos[tuple(q)]))
            he_c.append(float(f))

    return {
        "p": p,
        "nt": nt,
        "deg": deg,
        "mono": mono,
        "rec": rec,
        "m2l_i": np.array(m2l_i, dtype=np.int64),
        "m2l_c": np.array(m2l_c),
        "m2l_c32": np.array(m2l_c, dtype=np.float32),  # for the float32 M2L
        "m2l_kptr": np.searchsorted(np.array(m2l_i, dtype=np.int64)[:, 0], np.arange(nt + 1)),
        "sh_i": np.array(sh_i, dtype=np.int64),
        "sh_c": np.array(sh_c),
        "gr_i": np.array(gr_i, dtype=np.int64),
        "gr_c": np.array(gr_c),
        "he_i": np.array(he_i, dtype=np.int64),
        "he_c": np.array(he_c),
    }
