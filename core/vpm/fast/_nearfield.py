"""Near field (P2P): the exact regularised kernel between particles of neighbouring leaves.

For a pair at distance r with pair core sigma and rho = r / sigma, the velocity and its gradient
are written with two radial functions of rho^2,

    u_a  += -1/(4 pi) f (d x Gamma)_a,
    J_ab += -1/(4 pi) [h d_b (d x Gamma)_a + f eps_abc Gamma_c],
    f = G3(rho) / sigma^3 = g(rho) / r^3,   h = (1/r) df/dr = H(rho) / sigma^5,

with d = x - y. For the Gaussian-erf kernel (g = erf(rho/sqrt2) - sqrt(2/pi) rho exp(-rho^2/2))
both are entire functions of rho^2: below rho = 1 they are summed from their Taylor series (no
cancellation at small rho), above from erfc(x) = exp(-x^2) erfcx(x), with erfcx from a degree-12
Chebyshev fit in t = 1/(1 + x/2) (relative error 1.6e-12 on rho in [1, 8]) and
exp(-y) = (Taylor_7(y/512))^512 (relative error < 1e-11 for y <= 32). Beyond rho = 8 the
exponential is set to zero (g = 1 to 1e-14). Everything is branch free, so the inner loop
vectorises (AVX2). The pair core is sigma^2 = alpha sigma_i^2 + beta sigma_j^2.
"""

from math import erfc, exp, factorial, pi, sqrt

import numpy as np
from numba import njit, prange

from vortexhub.core.vpm._approx import _estrin16
from vortexhub.core.vpm._single import (
    RHO2_SERIES_MAX,
    add_terms,
    pair_terms,
    row_erfcorr_f32,
    row_near_f32,
    row_scratch,
)
from vortexhub.core.vpm.fast._dealing import dealt, n_chunks
from vortexhub.core.vpm.kernels import GAUSSIAN_ERF, SINGULAR, pair_qh

SQ2PI = sqrt(2.0 / pi)
INV4PI = 1.0 / (4.0 * pi)
# pairs at least this many cores apart take the float32 kernel's tail form only
RHO_TAIL = sqrt(RHO2_SERIES_MAX)
# the key bounds of the float32 leaf's bisections, widened against the rounding of the keys
_KEY_MARGIN = 1.0 + 1e-6
# series of G3 = g / rho^3 and H = (sqrt(2/pi) rho^3 E - 3 g) / rho^5 in rho^2 (rho < 1)
_G3S = np.array([SQ2PI * (-0.5) ** k / (factorial(k) * (2 * k + 3)) for k in range(12)])
_HS = np.array([SQ2PI * (-0.5) ** k * 2 * k / (factorial(k) * (2 * k + 3)) for k in range(1, 13)])
# erfcx(x) = sum_k _ERFCX[k] u^k, u = (t - _TM) * _ITH, t = 1 / (1 + x / 2), rho in [1, 8]:
# a Chebyshev least-squares fit to math.erfc(x) exp(x^2), converted to the monomial basis in u.
_T0 = 1.0 / (1.0 + 8.0 / sqrt(2.0) / 2.0)
_T1 = 1.0 / (1.0 + 1.0 / sqrt(2.0) / 2.0)
_TM = 0.5 * (_T0 + _T1)
_ITH = 2.0 / (_T1 - _T0)


def _fit_erfcx(deg=12, n=4000):
    t = np.linspace(_T0, _T1, n)
    x = 2.0 * (1.0 / t - 1.0)
    f = np.array([erfc(v) * exp(v * v) for v in x])
    u = (t - _TM) * _ITH
    return np.polynomial.chebyshev.cheb2poly(np.polynomial.chebyshev.chebfit(u, f, deg))


_ERFCX = _fit_erfcx()
# the three polynomials as 16-tuples (low first, zero-padded) for ``_approx._estrin16``
_ERFCX16 = tuple(float(c) for c in _ERFCX) + (0.0,) * (16 - _ERFCX.size)
_G3S16 = tuple(float(c) for c in _G3S) + (0.0,) * (16 - _G3S.size)
_HS16 = tuple(float(c) for c in _HS) + (0.0,) * (16 - _HS.size)


@njit(cache=True, inline="always", fastmath=True, error_model="numpy")
def _erf_fh(rho2, is1, is2):
    """(f, h) of the Gaussian-erf kernel at rho^2 for a pair with 1/sigma = is1, 1/sigma^2 = is2."""
    rho = np.sqrt(rho2)
    bq = 1.0 + rho * (0.5 / sqrt(2.0))
    q = 1.0 / (rho * bq + 1e-30)
    inv_rho = q * bq
    t = q * rho
    y = min(rho2, 64.0) * (0.5 / 512.0)
    e = 1.0 - y * (1.0 - y * (1.0 / 2.0) * (1.0 - y * (1.0 / 3.0) * (1.0 - y * (1.0 / 4.0) * (
        1.0 - y * (1.0 / 5.0) * (1.0 - y * (1.0 / 6.0) * (1.0 - y * (1.0 / 7.0)))))))
    e = e * e
    e = e * e
    e = e * e
    e = e * e
    e = e * e
    e = e * e
    e = e * e
    e = e * e
    e = e * e
    ee = e if rho2 < 64.0 else 0.0
    uu = (t - _TM) * _ITH
    pe = _estrin16(uu, _ERFCX16)
    g = 1.0 - ee * (pe + SQ2PI * rho)
    ir2 = inv_rho * inv_rho
    ir3 = ir2 * inv_rho
    g3l = g * ir3
    hl = (SQ2PI * rho2 * rho * ee - 3.0 * g) * ir3 * ir2
    g3s = _estrin16(rho2, _G3S16)
    hs = _estrin16(rho2, _HS16)
    small = rho2 < 1.0
    g3 = g3s if small else g3l
    hh = hs if small else hl
    is3 = is1 * is2
    return g3 * is3, hh * is3 * is2


# The float64 rows: sums over sources j0..j1 of one target of the 12 pair terms
# (``_single.pair_terms``: u and ∇u, unscaled). Arrays are sliced and the loops run from 0, so
# that numba's negative-index wraparound does not turn the loads into gathers (see _single).
_ZERO12 = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


@njit(cache=True, inline="always", fastmath=True, error_model="numpy")
def _row_erf(xi, yi, zi, ai, sx, sy, sz, sgx, sgy, sgz, ss2, beta, j0, j1, skip):
    """Gaussian-erf row with the pair core sigma^2 = ai + beta ss2[j]."""
    acc = _ZERO12
    sx, sy, sz, sgx, sgy, sgz, ss2 = (
        sx[j0:j1], sy[j0:j1], sz[j0:j1], sgx[j0:j1], sgy[j0:j1], sgz[j0:j1], ss2[j0:j1])
    for j in range(sx.shape[0]):
        dx = xi - sx[j]
        dy = yi - sy[j]
        dz = zi - sz[j]
        r2 = dx * dx + dy * dy + dz * dz
        is2 = 1.0 / (ai + beta * ss2[j])
        f, h = _erf_fh(r2 * is2, np.sqrt(is2), is2)
        f = 0.0 if (skip and r2 == 0.0) else f
        acc = add_terms(acc, pair_terms(f, h, dx, dy, dz, sgx[j], sgy[j], sgz[j]))
    return acc


@njit(cache=True, inline="always", fastmath=True, error_model="numpy")
def _row_erf_src(xi, yi, zi, sx, sy, sz, sgx, sgy, sgz, sis1, sis2, j0, j1, skip):
    """As ``_row_erf`` with the source core (sigma_ij = sigma_j, 1/sigma precomputed)."""
    acc = _ZERO12
    sx, sy, sz, sgx, sgy, sgz, sis1, sis2 = (
        sx[j0:j1], sy[j0:j1], sz[j0:j1], sgx[j0:j1], sgy[j0:j1], sgz[j0:j1], sis1[j0:j1],
        sis2[j0:j1])
    for j in range(sx.shape[0]):
        dx = xi - sx[j]
        dy = yi - sy[j]
        dz = zi - sz[j]
        r2 = dx * dx + dy * dy + dz * dz
        is2 = sis2[j]
        f, h = _erf_fh(r2 * is2, sis1[j], is2)
        f = 0.0 if (skip and r2 == 0.0) else f
        acc = add_terms(acc, pair_terms(f, h, dx, dy, dz, sgx[j], sgy[j], sgz[j]))
    return acc


@njit(cache=True, inline="always", fastmath=True, error_model="numpy")
def _row_singular(xi, yi, zi, sx, sy, sz, sgx, sgy, sgz, j0, j1):
    """Singular-kernel row (zero-distance pairs give nothing)."""
    acc = _ZERO12
    sx, sy, sz, sgx, sgy, sgz = (
        sx[j0:j1], sy[j0:j1], sz[j0:j1], sgx[j0:j1], sgy[j0:j1], sgz[j0:j1])
    for j in range(sx.shape[0]):
        dx = xi - sx[j]
        dy = yi - sy[j]
        dz = zi - sz[j]
        r2 = dx * dx + dy * dy + dz * dz
        ok = r2 > 0.0
        ir2 = 1.0 / (r2 if ok else 1.0)
        f = np.sqrt(ir2) * ir2 if ok else 0.0
        acc = add_terms(acc, pair_terms(f, -3.0 * f * ir2, dx, dy, dz, sgx[j], sgy[j], sgz[j]))
    return acc


@njit(cache=True, inline="always", fastmath=True, error_model="numpy")
def _row_generic(xi, yi, zi, ai, sx, sy, sz, sgx, sgy, sgz, ss2, beta, j0, j1, skip, kid):
    """Any kernel (``kernels.pair_qh``) with the pair core sigma^2 = ai + beta ss2[j]."""
    acc = _ZERO12
    sx, sy, sz, sgx, sgy, sgz, ss2 = (
        sx[j0:j1], sy[j0:j1], sz[j0:j1], sgx[j0:j1], sgy[j0:j1], sgz[j0:j1], ss2[j0:j1])
    for j in range(sx.shape[0]):
        dx = xi - sx[j]
        dy = yi - sy[j]
        dz = zi - sz[j]
        r2 = dx * dx + dy * dy + dz * dz
        s2 = ai + beta * ss2[j]
        f, h = pair_qh(kid, r2, s2, 1.0 / np.sqrt(s2))
        f = 0.0 if (skip and r2 == 0.0) else f
        acc = add_terms(acc, pair_terms(f, h, dx, dy, dz, sgx[j], sgy[j], sgz[j]))
    return acc


@njit(cache=True)
def source_blocks(x, sigma, start, count, nchild, size):
    """Split every leaf into blocks of ``size`` consecutive (Morton-sorted) sources.

    Returns ``(bptr, bse, bc, bs2)``: blocks of cell c are bptr[c]..bptr[c + 1]; bse[k] the
    source range, bc[k] = (centre, radius) [m] and bs2[k] the largest sigma^2 [m^2] of block k.
    """
    nc = start.shape[0]
    bptr = np.zeros(nc + 1, np.int64)
    for c in range(nc):
        nb = (count[c] + size - 1) // size if nchild[c] == 0 else 0
        bptr[c + 1] = bptr[c] + nb
    nbt = bptr[nc]
    bse = np.empty((nbt, 2), np.int64)
    bc = np.empty((nbt, 4))
    bs2 = np.empty(nbt)
    for c in range(nc):
        for k in range(bptr[c + 1] - bptr[c]):
            kb = bptr[c] + k
            j0 = start[c] + k * size
            j1 = min(j0 + size, start[c] + count[c])
            bse[kb, 0] = j0
            bse[kb, 1] = j1
            lo = np.full(3, np.inf)
            hi = np.full(3, -np.inf)
            s2 = 0.0
            for j in range(j0, j1):
                for a in range(3):
                    lo[a] = min(lo[a], x[j, a])
                    hi[a] = max(hi[a], x[j, a])
                s2 = max(s2, sigma[j] * sigma[j])
            r2 = 0.0
            for a in range(3):
                bc[kb, a] = 0.5 * (lo[a] + hi[a])
            for j in range(j0, j1):
                d2 = 0.0
                for a in range(3):
                    d2 += (x[j, a] - bc[kb, a]) ** 2
                r2 = max(r2, d2)
            bc[kb, 3] = np.sqrt(r2)
            bs2[kb] = s2
    return bptr, bse, bc, bs2


@njit(cache=True, inline="always")
def _leaf_row_order(a, kernel_id, alpha, beta, ts2, tstart, tcount, tcenter, scount, ptr, src,
                    blocks):
    """Order of the near source blocks of target leaf ``a`` in its scratch row (see ``p2p``).

    Returns ``(key, blk, perm, bend, ns)``: block m of the row is ``blk[perm[m]]``, its sort key
    (distance from the leaf in pair cores; 1e300 for singular leaves) ``key[perm[m]]``, it ends
    at ``bend[m]`` in the row, and the row holds ``ns`` sources.
    """
    bptr, bse, bc, bs2 = blocks
    ns = 0
    nbk = 0
    for q in range(ptr[a], ptr[a + 1]):
        b = src[q]
        b = -b - 1 if b < 0 else b
        ns += scount[b]
        nbk += bptr[b + 1] - bptr[b]
    amax = 0.0
    for i in range(tstart[a], tstart[a] + tcount[a]):
        amax = max(amax, alpha * ts2[i])
    key = np.empty(nbk)
    blk = np.empty(nbk, np.int64)
    m = 0
    for q in range(ptr[a], ptr[a + 1]):
        b = src[q]
        whole_far = b < 0 or kernel_id == SINGULAR
        b = -b - 1 if b < 0 else b
        for kb in range(bptr[b], bptr[b + 1]):
            d = np.sqrt((tcenter[a, 0] - bc[kb, 0]) ** 2 + (tcenter[a, 1] - bc[kb, 1]) ** 2
                        + (tcenter[a, 2] - bc[kb, 2]) ** 2) - bc[kb, 3]
            key[m] = 1e300 if whole_far else d / np.sqrt(amax + beta * bs2[kb] + 1e-300)
            blk[m] = kb
            m += 1
    perm = np.argsort(key)
    bend = np.empty(nbk, np.int64)
    k = 0
    for m in range(nbk):
        kb = blk[perm[m]]
        k += bse[kb, 1] - bse[kb, 0]
        bend[m] = k
    return key, blk, perm, bend, ns


@njit(cache=True, inline="always")
def _n_regularised(xi, yi, zi, ai, beta, kk2, key, blk, perm, bend, bc, bs2, mstart):
    """Length of the row prefix a target sums with the regularised kernel (see ``p2p``): the
    end of the last of the first ``mstart`` sorted blocks that may hold a source within
    k_sigma pair cores of it (the blocks after ``mstart`` are known to be out of reach)."""
    for m in range(mstart - 1, -1, -1):
        pm = perm[m]
        if key[pm] > 1e299:
            continue
        kb = blk[pm]
        d = np.sqrt((xi - bc[kb, 0]) ** 2 + (yi - bc[kb, 1]) ** 2
                    + (zi - bc[kb, 2]) ** 2) - bc[kb, 3]
        if not (d > 0.0 and d * d >= kk2 * (ai + beta * bs2[kb])):
            return bend[m]
    return 0


@njit(cache=True, inline="always")
def _smallest_core(blk, amax, beta, bs2):
    """Smallest pair core [m] a leaf's targets can have with the blocks ``blk``: the square
    root of amax + beta bs2 (``p2p``'s core rule with the targets' largest alpha sigma^2)."""
    smin = 1e300
    for m in range(blk.shape[0]):
        smin = min(smin, np.sqrt(amax + beta * bs2[blk[m]]))
    return smin


@njit(cache=True, inline="always", fastmath=True)
def _copy_shifted(dst, src, c):
    """dst[t] = src[t] - c (cast to dst's dtype); loops from 0 over slices, so it vectorises."""
    for t in range(src.shape[0]):
        dst[t] = src[t] - c


@njit(cache=True, inline="always")
def _gather_row(perm, blk, bse, sx, sy, sz, sgx, sgy, sgz, ss2, sis1, sis2, cx, cy, cz, row):
    """Copy the sources of the sorted blocks into ``row`` (9, ns) of its own dtype: positions
    minus (cx, cy, cz), Γ, σ², 1/σ, 1/σ². Each block is a run of consecutive sources, copied
    slice to slice (unit stride, vectorised)."""
    k = 0
    for m in range(perm.shape[0]):
        kb = blk[perm[m]]
        j0 = bse[kb, 0]
        j1 = bse[kb, 1]
        k1 = k + j1 - j0
        _copy_shifted(row[0, k:k1], sx[j0:j1], cx)
        _copy_shifted(row[1, k:k1], sy[j0:j1], cy)
        _copy_shifted(row[2, k:k1], sz[j0:j1], cz)
        _copy_shifted(row[3, k:k1], sgx[j0:j1], 0.0)
        _copy_shifted(row[4, k:k1], sgy[j0:j1], 0.0)
        _copy_shifted(row[5, k:k1], sgz[j0:j1], 0.0)
        _copy_shifted(row[6, k:k1], ss2[j0:j1], 0.0)
        _copy_shifted(row[7, k:k1], sis1[j0:j1], 0.0)
        _copy_shifted(row[8, k:k1], sis2[j0:j1], 0.0)
        k = k1


@njit(cache=True, fastmath=True, error_model="numpy")
def _p2p_leaf(a, kernel_id, tx, ts2, sx, sy, sz, sgx, sgy, sgz, ss2, sis1, sis2, alpha, beta,
              tstart, tcount, tcenter, scount, ptr, src, skip_self, ksig, blocks, u, J):
    """Near field of the targets of leaf ``a`` (float64 rows); see :func:`p2p`."""
    bptr, bse, bc, bs2 = blocks
    kk2 = ksig * ksig
    key, blk, perm, bend, ns = _leaf_row_order(a, kernel_id, alpha, beta, ts2, tstart,
                                               tcount, tcenter, scount, ptr, src, blocks)
    row = np.empty((9, ns))
    _gather_row(perm, blk, bse, sx, sy, sz, sgx, sgy, sgz, ss2, sis1, sis2, 0.0, 0.0, 0.0, row)
    rx, ry, rz, rgx, rgy, rgz, r2s, ri1, ri2 = (row[0], row[1], row[2], row[3], row[4], row[5],
                                                row[6], row[7], row[8])
    for i in range(tstart[a], tstart[a] + tcount[a]):
        xi = tx[i, 0]
        yi = tx[i, 1]
        zi = tx[i, 2]
        ai = alpha * ts2[i]
        nreg = _n_regularised(xi, yi, zi, ai, beta, kk2, key, blk, perm, bend, bc, bs2,
                              perm.shape[0])
        if kernel_id == GAUSSIAN_ERF and alpha == 0.0:
            r = _row_erf_src(xi, yi, zi, rx, ry, rz, rgx, rgy, rgz, ri1, ri2, 0, nreg,
                             skip_self)
        elif kernel_id == GAUSSIAN_ERF:
            r = _row_erf(xi, yi, zi, ai, rx, ry, rz, rgx, rgy, rgz, r2s, beta, 0, nreg,
                         skip_self)
        else:
            r = _row_generic(xi, yi, zi, ai, rx, ry, rz, rgx, rgy, rgz, r2s, beta, 0, nreg,
                             skip_self, kernel_id)
        s = _row_singular(xi, yi, zi, rx, ry, rz, rgx, rgy, rgz, nreg, ns)
        for c in range(3):
            u[i, c] -= INV4PI * (r[c] + s[c])
        for c in range(9):
            J[i, c] -= INV4PI * (r[3 + c] + s[3 + c])


@njit(cache=True, fastmath=True, error_model="numpy")
def _p2p_leaf_f32(a, kernel_id, tx, ts2, sx, sy, sz, sgx, sgy, sgz, ss2, sis1, sis2, alpha, beta,
                  tstart, tcount, tcenter, scount, ptr, src, cptr, csrc, skip_self, ksig, blocks,
                  u, J):
    """Near field of the targets of leaf ``a`` with float32 rows (Gaussian-erf and singular,
    ``vortexhub.core.vpm._single``): the row holds the sources' offsets from the leaf centre
    in float32, so that a pair distance keeps float32's relative precision however far the
    cloud is from the origin; the row sums are added to the float64 ``u`` and ``J``."""
    bptr, bse, bc, bs2 = blocks
    kk2 = ksig * ksig
    f32 = np.float32
    key, blk, perm, bend, ns = _leaf_row_order(a, kernel_id, alpha, beta, ts2, tstart,
                                               tcount, tcenter, scount, ptr, src, blocks)
    cx = tcenter[a, 0]
    cy = tcenter[a, 1]
    cz = tcenter[a, 2]
    row = np.empty((9, ns), f32)
    _gather_row(perm, blk, bse, sx, sy, sz, sgx, sgy, sgz, ss2, sis1, sis2, cx, cy, cz, row)
    rx, ry, rz, rgx, rgy, rgz, r2s, ri1, ri2 = (row[0], row[1], row[2], row[3], row[4], row[5],
                                                row[6], row[7], row[8])
    pairwise = alpha != 0.0
    ckey, cblk, cperm, cbend, _ = _leaf_row_order(a, kernel_id, alpha, beta, ts2, tstart, tcount,
                                                  tcenter, scount, cptr, csrc, blocks)
    # blocks sorted by key (d - r) / sigma_b from the leaf centre: a target at most dmax from
    # it reaches a block only if key <= ksig + dmax / sigma_b <= kcut
    dmax = 0.0
    amax = 0.0
    for i in range(tstart[a], tstart[a] + tcount[a]):
        dmax = max(dmax, np.sqrt((tx[i, 0] - cx) ** 2 + (tx[i, 1] - cy) ** 2
                                 + (tx[i, 2] - cz) ** 2))
        amax = max(amax, alpha * ts2[i])
    csmin = _smallest_core(cblk, amax, beta, bs2)
    sckey = ckey[cperm]
    nc = np.searchsorted(sckey, (ksig + dmax / csmin) * _KEY_MARGIN, side="right")
    cperm = cperm[:nc]
    sckey = sckey[:nc]
    # and a target d_i from the centre is at least sqrt(2) pair cores from every source of a
    # block with key >= sqrt(2) + d_i / sigma_min: from there on its row's kernel skips the
    # small-rho series (``jtail``, found by bisection in the sorted keys)
    skey = key[perm]
    ismin = 1.0 / _smallest_core(blk, amax, beta, bs2)
    # and no source of a block with key >= ksig + d_i / sigma_min is within ksig pair cores of
    # that target: its prefix searches (``_n_regularised``) start below that block
    icsmin = 1.0 / csmin
    crow = np.empty((9, cbend[nc - 1] if nc > 0 else 0), f32)
    _gather_row(cperm, cblk, bse, sx, sy, sz, sgx, sgy, sgz, ss2, sis1, sis2, cx, cy, cz, crow)
    scratch = row_scratch()
    for i in range(tstart[a], tstart[a] + tcount[a]):
        xi = tx[i, 0]
        yi = tx[i, 1]
        zi = tx[i, 2]
        ai = alpha * ts2[i]
        di = np.sqrt((xi - cx) ** 2 + (yi - cy) ** 2 + (zi - cz) ** 2)
        ms = np.searchsorted(skey, (ksig + di * ismin) * _KEY_MARGIN)
        nreg = _n_regularised(xi, yi, zi, ai, beta, kk2, key, blk, perm, bend, bc, bs2, ms)
        xf = f32(xi - cx)
        yf = f32(yi - cy)
        zf = f32(zi - cz)
        nreg = nreg if kernel_id == GAUSSIAN_ERF else 0
        mt = np.searchsorted(skey, (RHO_TAIL + di * ismin) * _KEY_MARGIN)
        jtail = bend[mt - 1] if mt > 0 else 0
        r = row_near_f32(xf, yf, zf, f32(ai), f32(beta), rx, ry, rz, rgx, rgy, rgz, r2s, ri1,
                         ri2, 0, min(jtail, nreg), nreg, ns, skip_self, pairwise, scratch)
        ms = np.searchsorted(sckey, (ksig + di * icsmin) * _KEY_MARGIN)
        ncr = _n_regularised(xi, yi, zi, ai, beta, kk2, ckey, cblk, cperm, cbend, bc, bs2, ms)
        w = row_erfcorr_f32(xf, yf, zf, f32(ai), f32(beta), crow[0], crow[1], crow[2], crow[3],
                            crow[4], crow[5], crow[6], crow[7], crow[8], 0, ncr, pairwise,
                            scratch)
        for c in range(3):
            u[i, c] -= INV4PI * (np.float64(r[c]) + np.float64(w[c]))
        for c in range(9):
            J[i, c] -= INV4PI * (np.float64(r[3 + c]) + np.float64(w[3 + c]))


@njit(cache=True, parallel=True, fastmath=True, error_model="numpy")
def p2p(kernel_id, tx, ts2, sx, sy, sz, sgx, sgy, sgz, ss2, sis1, sis2, alpha, beta,
        tleaves, tstart, tcount, tcenter, sstart, scount, ptr, src, cptr, csrc, skip_self,
        ksig, blocks, single, u, J):
    """Add the near-field velocity ``u`` (M, 3) and gradient ``J`` (M, 9) at the sorted targets.

    ``ptr``/``src`` list the source leaves of every target cell (CSR over the target cells);
    a source ``-b - 1`` is a leaf beyond the regularisation distance (singular kernel).
    Gaussian-erf and singular use the kernels of this module, the other kernels
    ``vortexhub.core.vpm.kernels.pair_qh``. With ``skip_self`` pairs at zero distance contribute
    nothing (the singular kernel always skips them), else their r -> 0 limit. ``sis1``,
    ``sis2`` are 1/sigma_j and 1/sigma_j^2 of the sources (used when ``alpha`` == 0).
    ``single``: float32 rows (:func:`_p2p_leaf_f32`; Gaussian-erf and singular only).

    For every target leaf A the blocks (:func:`source_blocks`) of its near leaves are sorted
    by their distance from the centre of A in pair cores, ``(d - r_block) / sigma_block``, and
    their sources copied in that order into a structure-of-arrays scratch row (once per leaf,
    used by all its targets). For a target, the blocks that may hold a source within ``ksig``
    pair cores then form (nearly) a prefix of the row: the row is summed with the regularised
    kernel up to the last such block and with the singular one after it (the float32 rows: from
    the first block at least sqrt(2) pair cores from the target on, in the kernel's tail form
    without the small-rho series; both ends found from bisections in the sorted keys, see
    ``_p2p_leaf_f32``). Two long unit-stride
    rows per target vectorise fully, where many short runs spent most of their time in scalar
    remainders and the 12 horizontal reductions. Leaves marked singular by the traversal
    (``-b - 1``) go to the end of the row. Leaves are dealt to the threads in strided runs
    of consecutive leaves (``_dealing``).
    """
    nl = tleaves.shape[0]
    nchunk = n_chunks(nl)
    for ch in prange(nchunk):
        for li in dealt(ch, nchunk, nl):
            if single:
                _p2p_leaf_f32(tleaves[li], kernel_id, tx, ts2, sx, sy, sz, sgx, sgy, sgz, ss2,
                              sis1, sis2, alpha, beta, tstart, tcount, tcenter, scount, ptr,
                              src, cptr, csrc, skip_self, ksig, blocks, u, J)
            else:
                _p2p_leaf(tleaves[li], kernel_id, tx, ts2, sx, sy, sz, sgx, sgy, sgz, ss2, sis1,
                          sis2, alpha, beta, tstart, tcount, tcenter, scount, ptr, src,
                          skip_self, ksig, blocks, u, J)
