"""Reference fast evaluator: Flatiron FMM3D (``fmm3dpy``) far field + regularised near correction.

The singular field is u = curl(psi), psi_c = sum_j Gamma_jc / (4 pi r), computed by the
Laplace FMM of FMM3D for the three strength components at once (``nd = 3``, potential, gradient
and Hessian). Pairs closer than ``k_sigma`` pair cores are then corrected, subtracting the
singular pair and adding the regularised one, with ``vortexhub.core.vpm.kernels.pair_qh``; the
close pairs are found with a uniform cell grid (cell = the correction radius), independently of
the octree of :mod:`vortexhub.core.vpm.fast.fmm`. Used by ``benchmarks/vpm_fast.py`` as the
baseline to beat and by the tests as an independent check. The PyPI wheel runs on one core.

A benchmark and test helper, outside the package (``fmm3dpy`` is a test/dev extra, never a
runtime dependency): scripts in ``benchmarks/`` import it as ``fmm3d_reference`` (their folder
is on ``sys.path``), and ``tests/conftest.py`` appends ``benchmarks/`` to ``sys.path``.
"""

import numpy as np
from numba import njit, prange

from vortexhub.core.vpm.fast.fmm import far_cutoff
from vortexhub.core.vpm.kernels import SINGULAR, pair_qh

INV4PI = 1.0 / (4.0 * np.pi)


@njit(cache=True)
def _grid(x, h):
    """Sort points into cubic cells of size h: (order, sorted keys, lo, dims)."""
    lo = np.empty(3)
    dims = np.empty(3, np.int64)
    for a in range(3):
        lo[a] = x[:, a].min()
        dims[a] = np.int64((x[:, a].max() - lo[a]) / h) + 1
    keys = np.empty(x.shape[0], np.int64)
    for i in range(x.shape[0]):
        ix = np.int64((x[i, 0] - lo[0]) / h)
        iy = np.int64((x[i, 1] - lo[1]) / h)
        iz = np.int64((x[i, 2] - lo[2]) / h)
        keys[i] = (ix * dims[1] + iy) * dims[2] + iz
    order = np.argsort(keys)
    return order, keys[order], lo, dims


@njit(cache=True, parallel=True, fastmath=True)
def _near_correction(tx, tsig2, sx, sgam, ssig2, kid, ksig, h, order, skeys, lo, dims,
                     pairwise, skip_self, u, J):
    """Add (regularised - singular) of every pair closer than ksig pair cores."""
    m = tx.shape[0]
    k2 = ksig * ksig
    for i in prange(m):
        ix = np.int64(np.floor((tx[i, 0] - lo[0]) / h))
        iy = np.int64(np.floor((tx[i, 1] - lo[1]) / h))
        iz = np.int64(np.floor((tx[i, 2] - lo[2]) / h))
        acc = np.zeros(12)
        for cx in range(max(ix - 1, 0), min(ix + 2, dims[0])):
            for cy in range(max(iy - 1, 0), min(iy + 2, dims[1])):
                for cz in range(max(iz - 1, 0), min(iz + 2, dims[2])):
                    key = (cx * dims[1] + cy) * dims[2] + cz
                    p0 = np.searchsorted(skeys, key)
                    p1 = np.searchsorted(skeys, key + 1)
                    for p in range(p0, p1):
                        j = order[p]
                        d0 = tx[i, 0] - sx[j, 0]
                        d1 = tx[i, 1] - sx[j, 1]
                        d2 = tx[i, 2] - sx[j, 2]
                        r2 = d0 * d0 + d1 * d1 + d2 * d2
                        s2 = 0.5 * (tsig2[i] + ssig2[j]) if pairwise else ssig2[j]
                        if r2 >= k2 * s2:
                            continue
                        q, hh = pair_qh(kid, r2, s2, 1.0 / np.sqrt(s2))
                        if r2 > 0.0:
                            ir2 = 1.0 / r2
                            qs = np.sqrt(ir2) * ir2
                            q -= qs
                            hh -= -3.0 * qs * ir2
                        elif skip_self:
                            continue
                        g0 = sgam[j, 0]
                        g1 = sgam[j, 1]
                        g2 = sgam[j, 2]
                        c0 = d1 * g2 - d2 * g1
                        c1 = d2 * g0 - d0 * g2
                        c2 = d0 * g1 - d1 * g0
                        acc[0] += q * c0
                        acc[1] += q * c1
                        acc[2] += q * c2
                        acc[3] += hh * c0 * d0
                        acc[4] += hh * c0 * d1 + q * g2
                        acc[5] += hh * c0 * d2 - q * g1
                        acc[6] += hh * c1 * d0 - q * g2
                        acc[7] += hh * c1 * d1
                        acc[8] += hh * c1 * d2 + q * g0
                        acc[9] += hh * c2 * d0 + q * g1
                        acc[10] += hh * c2 * d1 - q * g0
                        acc[11] += hh * c2 * d2
        for a in range(3):
            u[i, a] -= INV4PI * acc[a]
        for a in range(9):
            J[i, a // 3, a % 3] -= INV4PI * acc[3 + a]


def _fmm3d_scale():
    """Normalisation of the fmm3dpy Laplace kernel (1/r or 1/(4 pi r)), measured once."""
    import fmm3dpy

    src = np.array([[0.0, 1.0], [0.0, 0.0], [0.0, 0.0]])
    out = fmm3dpy.lfmm3d(eps=1e-6, sources=src, charges=np.array([1.0, 0.0]), pg=1)
    return 1.0 / out.pot[1]  # multiply the fmm3d output by this to get sum q / r


def induced_velocity_gradient_fmm3d(targets_x, src_x, src_gamma, src_sigma, kernel_id,
                                    target_sigma=None, skip_self=True, eps=1e-3):
    """u (M, 3) [m/s] and J (M, 3, 3) [1/s] by FMM3D + near correction (see module docstring).

    ``eps`` is FMM3D's precision; the correction radius is the distance where the kernel
    differs from the singular one by less than 0.1 eps. Same pair core and ``skip_self`` rules
    as ``vortexhub.core.vpm.direct.induced_velocity_gradient``.
    """
    import fmm3dpy

    tx = np.ascontiguousarray(targets_x, dtype=np.float64)
    sx = np.ascontiguousarray(src_x, dtype=np.float64)
    gam = np.ascontiguousarray(src_gamma, dtype=np.float64)
    ssig = np.ascontiguousarray(src_sigma, dtype=np.float64).reshape(-1)
    m = tx.shape[0]
    u = np.zeros((m, 3))
    J = np.zeros((m, 3, 3))
    if m == 0 or sx.shape[0] == 0:
        return u, J
    same = tx.shape == sx.shape and np.array_equal(tx, sx)
    charges = np.ascontiguousarray(gam.T)
    if same:
        out = fmm3dpy.lfmm3d(eps=eps, sources=np.ascontiguousarray(sx.T), charges=charges,
                             nd=3, pg=3)
        grad, hess = out.grad, out.hess
    else:
        out = fmm3dpy.lfmm3d(eps=eps, sources=np.ascontiguousarray(sx.T), charges=charges,
                             targets=np.ascontiguousarray(tx.T), nd=3, pgt=3)
        grad, hess = out.gradtarg, out.hesstarg
    c = _fmm3d_scale() * INV4PI
    # grad[comp, b, i] = d_b psi_comp ; hess[comp, pair, i], pairs xx yy zz xy xz yz
    u[:, 0] = c * (grad[2, 1] - grad[1, 2])
    u[:, 1] = c * (grad[0, 2] - grad[2, 0])
    u[:, 2] = c * (grad[1, 0] - grad[0, 1])
    hp = ((0, 3, 4), (3, 1, 5), (4, 5, 2))
    for d in range(3):
        J[:, 0, d] = c * (hess[2, hp[1][d]] - hess[1, hp[2][d]])
        J[:, 1, d] = c * (hess[0, hp[2][d]] - hess[2, hp[0][d]])
        J[:, 2, d] = c * (hess[1, hp[0][d]] - hess[0, hp[1][d]])
    kid = int(kernel_id)
    if kid != SINGULAR:
        ksig = far_cutoff(kid, 0.1 * eps)
        pairwise = target_sigma is not None
        tsig = np.asarray(target_sigma, dtype=np.float64).reshape(-1) if pairwise else ssig[:0]
        smax = max(ssig.max(), tsig.max() if pairwise and tsig.size else 0.0)
        h = ksig * smax
        order, skeys, lo, dims = _grid(sx, h)
        tsig2 = tsig * tsig if pairwise else np.zeros(m)
        _near_correction(tx, tsig2, sx, gam, ssig * ssig, kid, ksig, h, order, skeys, lo, dims,
                         pairwise, bool(skip_self), u, J)
    return u, J
