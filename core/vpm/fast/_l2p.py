"""Evaluation of the local expansions at the targets (L2P) as velocity and velocity gradient.

The targets of a leaf are handled together, as lanes: their monomials W[t, lane] of the offsets
from the leaf centre are built row by row, and every row of the gradient and Hessian tables is
then one unit-stride (vectorised) multiply-add over the lanes, with the table coefficient times
the leaf's local coefficient as a scalar (a target at a time, the same tables run as scalar
code; the timings are in docs/theory_fast.md).
"""

import numpy as np
from numba import njit, prange

INV4PI = 1.0 / (4.0 * np.pi)


@njit(cache=True, inline="always", fastmath=True)
def _axpy(y, a, x, n):
    for lane in range(n):
        y[lane] += a * x[lane]


@njit(cache=True, inline="always", fastmath=True)
def _apply_table(out, rows_i, rows_c, W, L, c, n):
    """out[:, :, :n] = sum over table rows (k, a, w) of c_r L[c, k, comp] W[w, lanes] into
    out[a, comp]: the gradient (a = axis) or Hessian (a = pair) of the local expansion."""
    out[:, :, :n] = 0.0
    for r in range(rows_i.shape[0]):
        k = rows_i[r, 0]
        a = rows_i[r, 1]
        w = W[rows_i[r, 2]]
        f = rows_c[r]
        _axpy(out[a, 0], f * L[c, k, 0], w, n)
        _axpy(out[a, 1], f * L[c, k, 1], w, n)
        _axpy(out[a, 2], f * L[c, k, 2], w, n)


@njit(cache=True, inline="always", fastmath=True)
def monomial_lanes(W, x, i0, n, center, mono):
    """W[t, lane] = (x[i0 + lane] - center)^(multi-index t) for the points i0 .. i0 + n, row by
    row (each row one multiply over the lanes); the points of one leaf as lanes (L2P, P2M)."""
    for lane in range(n):
        W[0, lane] = 1.0
    hx = x[i0:i0 + n, 0]
    hy = x[i0:i0 + n, 1]
    hz = x[i0:i0 + n, 2]
    for t in range(1, mono.shape[0]):
        src = W[mono[t, 0]]
        dst = W[t]
        a = mono[t, 1]
        ca = center[a]
        h = hx if a == 0 else (hy if a == 1 else hz)
        for lane in range(n):
            dst[lane] = src[lane] * (h[lane] - ca)


@njit(cache=True, fastmath=True)
def _l2p_leaf(L, c, tx, i0, n, tcenter, mono, gr_i, gr_c, he_i, he_c, W, G, H, u, J):
    """u and J (M, 9) += the local expansion of leaf ``c`` at its targets i0 .. i0 + n."""
    monomial_lanes(W, tx, i0, n, tcenter[c], mono)
    _apply_table(G, gr_i, gr_c, W, L, c, n)
    _apply_table(H, he_i, he_c, W, L, c, n)
    # G[b, comp] = d_b phi_comp, H[pair, comp] (pairs xx yy zz xy xz yz)
    for lane in range(n):
        i = i0 + lane
        u[i, 0] += INV4PI * (G[1, 2, lane] - G[2, 1, lane])
        u[i, 1] += INV4PI * (G[2, 0, lane] - G[0, 2, lane])
        u[i, 2] += INV4PI * (G[0, 1, lane] - G[1, 0, lane])
        J[i, 0] += INV4PI * (H[3, 2, lane] - H[4, 1, lane])
        J[i, 1] += INV4PI * (H[1, 2, lane] - H[5, 1, lane])
        J[i, 2] += INV4PI * (H[5, 2, lane] - H[2, 1, lane])
        J[i, 3] += INV4PI * (H[4, 0, lane] - H[0, 2, lane])
        J[i, 4] += INV4PI * (H[5, 0, lane] - H[3, 2, lane])
        J[i, 5] += INV4PI * (H[2, 0, lane] - H[4, 2, lane])
        J[i, 6] += INV4PI * (H[0, 1, lane] - H[3, 0, lane])
        J[i, 7] += INV4PI * (H[3, 1, lane] - H[1, 0, lane])
        J[i, 8] += INV4PI * (H[4, 1, lane] - H[5, 0, lane])


@njit(cache=True, parallel=True, fastmath=True)
def l2p_all(L, tx, tleaves, tstart, tcount, tcenter, mono, gr_i, gr_c, he_i, he_c, nt, u, J):
    """Add u = curl(phi) / 4 pi and J = grad(u) from the local expansions to (u, J (M, 9)).

    With phi_c the potential of the c-th strength component: u_a = eps_abc d_b phi_c / 4 pi,
    J_ad = eps_abc d_b d_d phi_c / 4 pi.
    """
    nl = tleaves.shape[0]
    nchunk = min(nl, 512)
    nmax = 1
    for li in range(nl):
        nmax = max(nmax, tcount[tleaves[li]])
    for ch in prange(nchunk):
        W = np.zeros((nt + 1, nmax))
        G = np.zeros((3, 3, nmax))
        H = np.zeros((6, 3, nmax))
        for li in range(ch, nl, nchunk):
            c = tleaves[li]
            _l2p_leaf(L, c, tx, tstart[c], tcount[c], tcenter, mono, gr_i, gr_c, he_i, he_c,
                      W, G, H, u, J)
