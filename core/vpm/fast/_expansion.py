"""Numba kernels of the Cartesian Taylor FMM for the Laplace potential of three charges.

The three charges of a vortex particle are the components of its strength Gamma [m^3/s];
``phi_c(x) = sum_j Gamma_jc / |x - y_j|`` and the velocity is ``u = curl(phi) / (4 pi)``.
Multipoles ``M[cell, n, c]`` and locals ``L[cell, k, c]`` use the conventions and the tables
of :mod:`vortexhub.core.vpm.fast._multiindex`. Rows of a table with a missing index point at
slot ``nt`` of a scratch vector, which is kept at zero.
"""

import numpy as np
from numba import njit, prange

from vortexhub.core.vpm.fast._dealing import dealt, n_chunks
from vortexhub.core.vpm.fast._l2p import monomial_lanes


@njit(cache=True, inline="always")
def _monomials(h0, h1, h2, mono, out):
    out[0] = 1.0
    for t in range(1, mono.shape[0]):
        a = mono[t, 1]
        h = h0 if a == 0 else (h1 if a == 1 else h2)
        out[t] = out[mono[t, 0]] * h


@njit(cache=True, inline="always")
def _taylor(r0, r1, r2, rec, deg, out):
    """Taylor coefficients a_m(R) = D^m(1/|R|)/m! for all |m| <= p into out[:nt]."""
    rr = r0 * r0 + r1 * r1 + r2 * r2
    inv_rr = 1.0 / rr
    out[0] = np.sqrt(inv_rr)
    for t in range(1, rec.shape[0]):
        m = deg[t]
        s1 = r0 * out[rec[t, 0]] + r1 * out[rec[t, 1]] + r2 * out[rec[t, 2]]
        s2 = out[rec[t, 3]] + out[rec[t, 4]] + out[rec[t, 5]]
        out[t] = (-(2.0 * m - 1.0) * s1 - (m - 1.0) * s2) * inv_rr / m


@njit(cache=True, parallel=True, fastmath=True)
def upward(x, gam, start, count, child0, nchild, center, leaves, level_start, mono, sh_i, sh_c,
           nt):
    """P2M at the leaves (parallel), then M2M to the parents level by level (parallel).

    Returns the multipoles ``M`` (ncell, nt, 3).
    """
    nc = start.shape[0]
    M = np.zeros((nc, nt, 3))
    nl = leaves.shape[0]
    g0 = np.ascontiguousarray(gam[:, 0])
    g1 = np.ascontiguousarray(gam[:, 1])
    g2 = np.ascontiguousarray(gam[:, 2])
    nmax = 1
    for li in range(nl):
        nmax = max(nmax, count[leaves[li]])
    nchunk = n_chunks(nl)
    for ch in prange(nchunk):
        W = np.zeros((nt, nmax))
        for li in dealt(ch, nchunk, nl):
            # the leaf's points as lanes: monomials row by row, then one dot product over
            # the lanes per multipole coefficient (the whole upward pass 0.275 -> 0.24 s at
            # 1M, against a point at a time accumulating into M's rows)
            c = leaves[li]
            i0 = start[c]
            n = count[c]
            monomial_lanes(W, x, i0, n, center[c], mono)
            for t in range(nt):
                m0, m1, m2 = _dot3(W[t], g0[i0:i0 + n], g1[i0:i0 + n], g2[i0:i0 + n], n)
                M[c, t, 0] = m0
                M[c, t, 1] = m1
                M[c, t, 2] = m2
    _m2m_all(M, child0, nchild, center, level_start, mono, sh_i, sh_c, nt)
    return M


@njit(cache=True, parallel=True, fastmath=True)
def _m2m_all(M, child0, nchild, center, level_start, mono, sh_i, sh_c, nt):
    """M2M from the children to every parent, a level at a time from the deepest (the cells
    of a level are contiguous and their children lie one level down), the parents of a level
    in parallel: each writes its own multipoles only."""
    for lev in range(level_start.shape[0] - 3, -1, -1):
        c0 = level_start[lev]
        for c in prange(c0, level_start[lev + 1]):
            w = np.empty(nt + 1)
            w[nt] = 0.0
            for k in range(child0[c], child0[c] + nchild[c]):
                _monomials(center[k, 0] - center[c, 0], center[k, 1] - center[c, 1],
                           center[k, 2] - center[c, 2], mono, w)
                for r in range(sh_i.shape[0]):
                    big = sh_i[r, 0]
                    f = sh_c[r] * w[sh_i[r, 2]]
                    sm = sh_i[r, 1]
                    M[c, big, 0] += f * M[k, sm, 0]
                    M[c, big, 1] += f * M[k, sm, 1]
                    M[c, big, 2] += f * M[k, sm, 2]


@njit(cache=True, parallel=True, fastmath=True, error_model="numpy")
def m2l(tcenter, scenter, M, L, ptr, src, rec, deg, m2l_i, m2l_c, m2l_kptr, nt):
    """L[a] += M2L(M[b]) for every target cell ``a`` and source ``b`` in src[ptr[a]:ptr[a+1]].

    All sources of a target are handled together: their Taylor coefficients and multipoles
    are laid out with the source as the fastest index, so that every table row is one
    unit-stride (vectorised) operation over the sources.
    """
    na = ptr.shape[0] - 1
    nmax = 1
    for a in range(na):
        nmax = max(nmax, ptr[a + 1] - ptr[a])
    nchunk = n_chunks(na)
    for ch in prange(nchunk):
        A = np.zeros((nt + 1, nmax))
        Mb = np.zeros((nt, 3, nmax))
        R = np.zeros((3, nmax))
        inv = np.zeros(nmax)
        for a in dealt(ch, nchunk, na):
            q0 = ptr[a]
            nb = ptr[a + 1] - q0
            if nb == 0:
                continue
            for lane in range(nb):
                b = src[q0 + lane]
                for d in range(3):
                    R[d, lane] = tcenter[a, d] - scenter[b, d]
                for t in range(nt):
                    Mb[t, 0, lane] = M[b, t, 0]
                    Mb[t, 1, lane] = M[b, t, 1]
                    Mb[t, 2, lane] = M[b, t, 2]
            for lane in range(nb):
                inv[lane] = 1.0 / (R[0, lane] ** 2 + R[1, lane] ** 2 + R[2, lane] ** 2)
                A[0, lane] = np.sqrt(inv[lane])
            for t in range(1, nt):
                m = deg[t]
                _taylor_row(A[t], A[rec[t, 0]], A[rec[t, 1]], A[rec[t, 2]], A[rec[t, 3]],
                            A[rec[t, 4]], A[rec[t, 5]], R[0], R[1], R[2], inv,
                            -(2.0 * m - 1.0) / m, -(m - 1.0) / m, nb)
            for k in range(nt):
                s0 = 0.0
                s1 = 0.0
                s2 = 0.0
                for r in range(m2l_kptr[k], m2l_kptr[k + 1]):
                    n = m2l_i[r, 1]
                    d0, d1, d2 = _dot3(A[m2l_i[r, 2]], Mb[n, 0], Mb[n, 1], Mb[n, 2], nb)
                    c = m2l_c[r]
                    s0 += c * d0
                    s1 += c * d1
                    s2 += c * d2
                L[a, k, 0] += s0
                L[a, k, 1] += s1
                L[a, k, 2] += s2


@njit(cache=True, inline="always", fastmath=True)
def _taylor_row(out, a0, a1, a2, a3, a4, a5, r0, r1, r2, inv, c1, c2, nb):
    for lane in range(nb):
        out[lane] = (c1 * (r0[lane] * a0[lane] + r1[lane] * a1[lane] + r2[lane] * a2[lane])
                     + c2 * (a3[lane] + a4[lane] + a5[lane])) * inv[lane]


@njit(cache=True, inline="always", fastmath=True)
def _dot3(a, m0, m1, m2, nb):
    """(a . m0, a . m1, a . m2) over the first nb lanes: sums in registers, no store traffic
    (an axpy into accumulator rows is bound by their loads and stores)."""
    d0 = 0.0
    d1 = 0.0
    d2 = 0.0
    for lane in range(nb):
        d0 += a[lane] * m0[lane]
        d1 += a[lane] * m1[lane]
        d2 += a[lane] * m2[lane]
    return d0, d1, d2


@njit(cache=True, parallel=True, fastmath=True)
def downward(L, parent, center, level_start, mono, sh_i, sh_c, nt):
    """L2L from every parent to its children, a level at a time from the root (parents
    first), the cells of a level in parallel: each writes its own locals only."""
    for lev in range(1, level_start.shape[0] - 1):
        for c in prange(level_start[lev], level_start[lev + 1]):
            w = np.empty(nt + 1)
            w[nt] = 0.0
            pa = parent[c]
            _monomials(center[c, 0] - center[pa, 0], center[c, 1] - center[pa, 1],
                       center[c, 2] - center[pa, 2], mono, w)
            for r in range(sh_i.shape[0]):
                big = sh_i[r, 0]
                sm = sh_i[r, 1]
                f = sh_c[r] * w[sh_i[r, 2]]
                L[c, sm, 0] += f * L[pa, big, 0]
                L[c, sm, 1] += f * L[pa, big, 1]
                L[c, sm, 2] += f * L[pa, big, 2]


@njit(cache=True, parallel=True, fastmath=True, error_model="numpy")
def m2l_f32(tcenter, scenter, M, L, ptr, src, rec, deg, m2l_i, m2l_c32, m2l_kptr, nt):
    """:func:`m2l` with the Taylor coefficients, multipoles and table sums in float32 (8 lanes
    per AVX2 vector, half the bytes of the rows through the cache); ``L`` stays float64.

    Per target cell, the distance ``s`` [m] to its nearest far source cell scales the terms to
    O(1) whatever the units (``a_m(R) = s^-(|m|+1) a_m(R/s)``, multipoles ``M_n / s^|n|``,
    local ``L_k`` times ``s^-(|k|+1)``): with the opening criterion the scaled coefficients are
    at most a few units and the scaled multipoles at most |Γ|, so float32 neither overflows nor
    underflows, and each term keeps float32's relative precision (~6e-8; the sums over the
    sources and rows of a target cell stay near 1e-6, docs/theory_fast.md).
    """
    f32 = np.float32
    na = ptr.shape[0] - 1
    nmax = 1
    for a in range(na):
        nmax = max(nmax, ptr[a + 1] - ptr[a])
    pmax = 0
    for t in range(nt):
        pmax = max(pmax, deg[t])
    c1 = np.empty(nt, f32)
    c2 = np.empty(nt, f32)
    for t in range(1, nt):
        m = deg[t]
        c1[t] = f32(-(2.0 * m - 1.0) / m)
        c2[t] = f32(-(m - 1.0) / m)
    nchunk = n_chunks(na)
    for ch in prange(nchunk):
        A = np.zeros((nt + 1, nmax), f32)
        Mb = np.zeros((nt, 3, nmax), f32)
        R = np.zeros((3, nmax), f32)
        inv = np.zeros(nmax, f32)
        sp = np.empty(pmax + 2)
        for a in dealt(ch, nchunk, na):
            q0 = ptr[a]
            nb = ptr[a + 1] - q0
            if nb == 0:
                continue
            s2 = np.inf
            for lane in range(nb):
                b = src[q0 + lane]
                s2 = min(s2, (tcenter[a, 0] - scenter[b, 0]) ** 2
                         + (tcenter[a, 1] - scenter[b, 1]) ** 2
                         + (tcenter[a, 2] - scenter[b, 2]) ** 2)
            inv_s = 1.0 / np.sqrt(s2)
            sp[0] = 1.0
            for d in range(1, pmax + 2):
                sp[d] = sp[d - 1] * inv_s
            for lane in range(nb):
                b = src[q0 + lane]
                for d in range(3):
                    R[d, lane] = f32((tcenter[a, d] - scenter[b, d]) * inv_s)
                for t in range(nt):
                    w = sp[deg[t]]
                    Mb[t, 0, lane] = f32(M[b, t, 0] * w)
                    Mb[t, 1, lane] = f32(M[b, t, 1] * w)
                    Mb[t, 2, lane] = f32(M[b, t, 2] * w)
            for lane in range(nb):
                inv[lane] = f32(1.0) / (R[0, lane] ** 2 + R[1, lane] ** 2 + R[2, lane] ** 2)
                A[0, lane] = np.sqrt(inv[lane])
            for t in range(1, nt):
                _taylor_row(A[t], A[rec[t, 0]], A[rec[t, 1]], A[rec[t, 2]], A[rec[t, 3]],
                            A[rec[t, 4]], A[rec[t, 5]], R[0], R[1], R[2], inv, c1[t], c2[t], nb)
            for k in range(nt):
                s0 = f32(0.0)
                s1 = f32(0.0)
                s2k = f32(0.0)
                for r in range(m2l_kptr[k], m2l_kptr[k + 1]):
                    n = m2l_i[r, 1]
                    d0, d1, d2 = _dot3_f32(A[m2l_i[r, 2]], Mb[n, 0], Mb[n, 1], Mb[n, 2], nb)
                    c = m2l_c32[r]
                    s0 += c * d0
                    s1 += c * d1
                    s2k += c * d2
                w = sp[deg[k] + 1]
                L[a, k, 0] += np.float64(s0) * w
                L[a, k, 1] += np.float64(s1) * w
                L[a, k, 2] += np.float64(s2k) * w


@njit(cache=True, inline="always", fastmath=True)
def _dot3_f32(a, m0, m1, m2, nb):
    """:func:`_dot3` of float32 rows, summed in float32 (8 lanes per vector)."""
    d0 = np.float32(0.0)
    d1 = np.float32(0.0)
    d2 = np.float32(0.0)
    for lane in range(nb):
        d0 += a[lane] * m0[lane]
        d1 += a[lane] * m1[lane]
        d2 += a[lane] * m2[lane]
    return d0, d1, d2
