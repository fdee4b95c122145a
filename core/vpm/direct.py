"""Direct O(M N) summation of the particle-induced velocity u and its gradient ∇u.

u(x) = -1/(4π) Σ_p g(r/σ)/r³ (x - x_p) × Γ_p, J[i, a, b] = ∂u_a/∂x_b at target i (see
``vortexhub.core.vpm.kernels`` for g and the (q, h) form the loops use).

Core size of a pair (the rule, also in the docstrings below):
    target_sigma is None  ->  σ_ij = σ_j               (the source's core; FLOWVPM's choice)
    target_sigma given    ->  σ_ij = sqrt((σ_i² + σ_j²)/2)   (symmetric; costs one more sqrt/div)

Pairs at zero distance (a target on top of a source) contribute nothing when ``skip_self``;
otherwise they contribute the regular r → 0 limit (u = 0, J = -q(0) ε Γ / 4π) of a regularised
kernel (the singular kernel always skips them).

Implementation: numba ``parallel=True`` (prange over targets), ``fastmath=True``, float64; the
inputs are copied once into structure-of-arrays columns so that the inner loop over sources is
unit-stride and vectorises (the kernel functions are branch-free polynomial code). One loop is
compiled per (kernel, core rule, u or u + ∇u) with these as compile-time constants (a runtime
kernel switch inside the loop stops LLVM from vectorising it), on first use, and cached on disk.

Vector width: LLVM's default (256-bit vectors on AVX2) is kept; forcing wider or interleaved
vectors does not help a loop whose 15 accumulators already fill the 16 ymm registers. The pair
rates, the roofline and the options tried: docs/theory_vpm.md §3 (``benchmarks/vpm_direct.py``
prints the rates).

``precision="float32"`` (Gaussian-erf and singular kernels): the rows of
``vortexhub.core.vpm._single`` over sources stored as float32 offsets from the centre of a
block of 128 Morton-ordered targets; relative L2 error ~1e-6 against float64
(docs/theory_fast.md).
"""

import numpy as np
from numba import get_num_threads, njit, prange

from vortexhub.core.vpm._single import (
    F32_KERNELS,
    F32_MIN_SIGMA,
    full_terms,
    row_erf_f32,
    row_scratch,
    row_singular_f32,
    row_u_f32,
    sum_terms,
)
from vortexhub.core.vpm.fast._tree import morton_keys
from vortexhub.core.vpm.inputs import checked
from vortexhub.core.vpm.kernels import _INV_4PI, GAUSSIAN_ERF, SINGULAR, pair_q, pair_qh

PRECISIONS = ("float64", "float32")
#: most targets in one block of the float32 loops (its sources' offsets from the block centre
#: are formed once per block)
F32_TARGET_BLOCK = 128
#: fewest targets in a block
F32_MIN_TARGET_BLOCK = 16
#: targets per block of the float64 u + ∇u loop (one scratch each) and sources per chunk
F64_TARGET_BLOCK = 16
F64_CHUNK = 2048


def target_block(m: int, n_threads: int) -> int:
    """Targets per block of the float32 loops for ``m`` targets: ``F32_TARGET_BLOCK``, or fewer
    (down to ``F32_MIN_TARGET_BLOCK``) so that every thread gets at least 8 blocks. The
    lattice's 800 probes of the swept wing made 7 blocks of 128 for 2 threads (4 against 3)."""
    size = (m + 8 * n_threads - 1) // (8 * n_threads)
    return max(F32_MIN_TARGET_BLOCK, min(F32_TARGET_BLOCK, size))


def _soa(a: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    return (np.ascontiguousarray(a[:, 0]), np.ascontiguousarray(a[:, 1]),
            np.ascontiguousarray(a[:, 2]))


def _prepare(targets_x, src_x, src_gamma, src_sigma, kernel_id, target_sigma, out_u, out_J,
             want_J):
    tx, sx, gam, sig, tsig, kid, out_u, out_J = checked(
        targets_x, src_x, src_gamma, src_sigma, kernel_id, target_sigma, out_u, out_J, want_J)
    src = (*_soa(sx), *_soa(gam), sig * sig, 1.0 / sig)
    return _soa(tx), np.zeros(0) if tsig is None else tsig, src, kid, out_u, out_J


@njit(cache=True, inline="always")
def _store_uj(out_u, out_J, i, r, accumulate):
    """Target i's u and ∇u from a row's 12 sums ``r`` (u, ∇u row-major; any float dtype),
    times -1/4π, into (or, with ``accumulate``, added to) the float64 outputs."""
    c = -_INV_4PI
    if not accumulate:
        for a in range(3):
            out_u[i, a] = 0.0
            for q in range(3):
                out_J[i, a, q] = 0.0
    for a in range(3):
        out_u[i, a] += c * np.float64(r[a])
        for q in range(3):
            out_J[i, a, q] += c * np.float64(r[3 + 3 * a + q])


def _make_uj(kid, pairwise, mask_q):
    """u + ∇u pair loop specialised (compile-time constants) for one kernel and core rule.

    Targets in blocks of ``F64_TARGET_BLOCK``; per target the sources run in chunks of
    ``F64_CHUNK``, each in two loops as the float32 rows do (``_single``): the kernel's (q, h)
    into a scratch, then the 11 sums (``_single.sum_terms``). The fused loop's 14 accumulators
    did not fit the 16 ymm registers with the kernel's temporaries."""

    @njit(cache=True, inline="always", fastmath=True, error_model="numpy")
    def qh_chunk(xi, yi, zi, si2, sx, sy, sz, sig2, isig, qa, ha):
        for j in range(sx.shape[0]):
            dx = xi - sx[j]
            dy = yi - sy[j]
            dz = zi - sz[j]
            r2 = dx * dx + dy * dy + dz * dz
            if pairwise:
                s2 = 0.5 * (si2 + sig2[j])
                q, h = pair_qh(kid, r2, s2, 1.0 / np.sqrt(s2))
            else:
                q, h = pair_qh(kid, r2, sig2[j], isig[j])
            nz = r2 > 0.0
            ha[j] = h if nz else 0.0
            if mask_q:
                q = q if nz else 0.0
            qa[j] = q

    @njit(cache=True, parallel=True, fastmath=True, error_model="numpy")
    def uj(tx, ty, tz, tsig2, sx, sy, sz, gx, gy, gz, sig2, isig, accumulate, out_u, out_J):
        m = tx.shape[0]
        n = sx.shape[0]
        nb = (m + F64_TARGET_BLOCK - 1) // F64_TARGET_BLOCK
        for b in prange(nb):
            scratch = np.empty((2, F64_CHUNK))
            for i in range(b * F64_TARGET_BLOCK, min(m, (b + 1) * F64_TARGET_BLOCK)):
                xi = tx[i]
                yi = ty[i]
                zi = tz[i]
                si2 = tsig2[i] if pairwise else 0.0
                acc = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
                for c0 in range(0, n, F64_CHUNK):
                    c1 = min(c0 + F64_CHUNK, n)
                    qa = scratch[0, :c1 - c0]
                    ha = scratch[1, :c1 - c0]
                    qh_chunk(xi, yi, zi, si2, sx[c0:c1], sy[c0:c1], sz[c0:c1], sig2[c0:c1],
                             isig[c0:c1], qa, ha)
                    acc = sum_terms(xi, yi, zi, sx[c0:c1], sy[c0:c1], sz[c0:c1], gx[c0:c1],
                                    gy[c0:c1], gz[c0:c1], qa, ha, acc)
                _store_uj(out_u, out_J, i, full_terms(acc), accumulate)

    return uj


def _make_u(kid, pairwise):
    """u-only pair loop specialised for one kernel and core rule."""

    @njit(cache=True, parallel=True, fastmath=True, error_model="numpy")
    def u_only(tx, ty, tz, tsig2, sx, sy, sz, gx, gy, gz, sig2, isig, accumulate, out_u):
        m = tx.shape[0]
        n = sx.shape[0]
        for i in prange(m):
            xi = tx[i]
            yi = ty[i]
            zi = tz[i]
            si2 = tsig2[i] if pairwise else 0.0
            ux = 0.0
            uy = 0.0
            uz = 0.0
            for j in range(n):
                dx = xi - sx[j]
                dy = yi - sy[j]
                dz = zi - sz[j]
                r2 = dx * dx + dy * dy + dz * dz
                if pairwise:
                    s2 = 0.5 * (si2 + sig2[j])
                    q = pair_q(kid, r2, s2, 1.0 / np.sqrt(s2))
                else:
                    q = pair_q(kid, r2, sig2[j], isig[j])
                q = q if r2 > 0.0 else 0.0
                ux += q * (dy * gz[j] - dz * gy[j])
                uy += q * (dz * gx[j] - dx * gz[j])
                uz += q * (dx * gy[j] - dy * gx[j])
            c = -_INV_4PI
            if not accumulate:
                out_u[i, 0] = 0.0
                out_u[i, 1] = 0.0
                out_u[i, 2] = 0.0
            out_u[i, 0] += c * ux
            out_u[i, 1] += c * uy
            out_u[i, 2] += c * uz

    return u_only


@njit(cache=True, inline="always")
def _block_offsets(order, tx, sx, k0, k1):
    """The sources' offsets (rx, ry, rz), formed in float64 and stored in float32, from the
    centre (cx, cy, cz) of the targets ``order[k0:k1]`` (their bounding box's), and that
    centre."""
    n = sx.shape[0]
    rx = np.empty(n, np.float32)
    ry = np.empty(n, np.float32)
    rz = np.empty(n, np.float32)
    lo = np.full(3, np.inf)
    hi = np.full(3, -np.inf)
    for k in range(k0, k1):
        for a in range(3):
            lo[a] = min(lo[a], tx[order[k], a])
            hi[a] = max(hi[a], tx[order[k], a])
    cx = 0.5 * (lo[0] + hi[0])
    cy = 0.5 * (lo[1] + hi[1])
    cz = 0.5 * (lo[2] + hi[2])
    for j in range(n):
        rx[j] = sx[j, 0] - cx
        ry[j] = sx[j, 1] - cy
        rz[j] = sx[j, 2] - cz
    return rx, ry, rz, cx, cy, cz


@njit(cache=True, parallel=True, fastmath=True, error_model="numpy")
def _u_f32(order, tx, tsig2, sx, gx, gy, gz, s2, i1, i2, erf, pairwise, accumulate, size,
           out_u):
    """float32 u only, in the target blocks of ``_uj_f32`` (``_single.row_u_f32``)."""
    m = order.shape[0]
    n = sx.shape[0]
    nb = (m + size - 1) // size
    f32 = np.float32
    beta = f32(0.5)
    for b in prange(nb):
        k0 = b * size
        k1 = min(m, k0 + size)
        rx, ry, rz, cx, cy, cz = _block_offsets(order, tx, sx, k0, k1)
        for k in range(k0, k1):
            i = order[k]
            ai = f32(0.5 * tsig2[i]) if pairwise else f32(0.0)
            r = row_u_f32(f32(tx[i, 0] - cx), f32(tx[i, 1] - cy), f32(tx[i, 2] - cz), ai, beta,
                          rx, ry, rz, gx, gy, gz, s2, i1, i2, 0, n, erf, pairwise)
            c = -_INV_4PI
            for a in range(3):
                out_u[i, a] = (out_u[i, a] if accumulate else 0.0) + c * np.float64(r[a])


@njit(cache=True, parallel=True, fastmath=True, error_model="numpy")
def _uj_f32(order, tx, tsig2, sx, gx, gy, gz, s2, i1, i2, erf, pairwise, skip, accumulate,
            size, out_u, out_J):
    """float32 u + ∇u: targets in blocks (``target_block``) of consecutive ``order`` entries
    (Morton order, so a block is compact); per block the sources' offsets from the block's
    centre are formed in float64 and stored in float32, then every target of the block sums
    one float32 row over all sources (``vortexhub.core.vpm._single``)."""
    m = order.shape[0]
    n = sx.shape[0]
    nb = (m + size - 1) // size
    f32 = np.float32
    beta = f32(0.5)
    for b in prange(nb):
        k0 = b * size
        k1 = min(m, k0 + size)
        rx, ry, rz, cx, cy, cz = _block_offsets(order, tx, sx, k0, k1)
        scratch = row_scratch()
        for k in range(k0, k1):
            i = order[k]
            xf = f32(tx[i, 0] - cx)
            yf = f32(tx[i, 1] - cy)
            zf = f32(tx[i, 2] - cz)
            if erf:
                ai = f32(0.5 * tsig2[i]) if pairwise else f32(0.0)
                r = row_erf_f32(xf, yf, zf, ai, beta, rx, ry, rz, gx, gy, gz, s2, i1, i2, 0, n,
                                skip, pairwise, scratch)
            else:
                r = row_singular_f32(xf, yf, zf, rx, ry, rz, gx, gy, gz, 0, n, scratch)
            _store_uj(out_u, out_J, i, r, accumulate)


def _f32_sources(src_x, src_gamma, src_sigma, kid, target_sigma):
    if kid not in F32_KERNELS:
        raise ValueError("precision 'float32' exists for the gaussian_erf and singular kernels "
                         f"only (kernel id {kid} asked for); use precision 'float64'")
    smin = min(src_sigma.min(initial=np.inf),
               np.inf if target_sigma is None else target_sigma.min(initial=np.inf))
    if kid != SINGULAR and smin < F32_MIN_SIGMA:
        raise ValueError(f"precision 'float32' needs core sizes >= {F32_MIN_SIGMA:g} m (1/σ⁵ "
                         f"overflows float32 below), got min sigma {smin:g} m")
    g = np.ascontiguousarray(src_gamma, dtype=np.float32)
    s2 = src_sigma * src_sigma
    return (g[:, 0].copy(), g[:, 1].copy(), g[:, 2].copy(), s2.astype(np.float32),
            (1.0 / src_sigma).astype(np.float32), (1.0 / s2).astype(np.float32))


def _f32_inputs(targets_x, src_x, src_gamma, src_sigma, kernel_id, target_sigma, out_u, out_J,
                want_J):
    """The checked inputs of the float32 loops (``_uj_f32``, ``_u_f32``): the targets' Morton
    order, targets, their σ² (zeros for the source rule), sources, the float32 source columns,
    whether the kernel is Gaussian-erf, whether the core rule is pairwise, and the outputs."""
    tx, sx, gam, sig, tsig, kid, out_u, out_J = checked(
        targets_x, src_x, src_gamma, src_sigma, kernel_id, target_sigma, out_u, out_J, want_J)
    cols = _f32_sources(sx, gam, sig, kid, tsig)
    order = np.argsort(morton_keys(tx), kind="stable") if len(tx) else np.zeros(0, np.int64)
    ts2 = np.zeros(len(tx)) if tsig is None else tsig * tsig
    return order, tx, ts2, sx, cols, kid == GAUSSIAN_ERF, tsig is not None, out_u, out_J


def _check_precision(precision):
    if precision not in PRECISIONS:
        raise ValueError(f"precision must be one of {PRECISIONS}, got {precision!r}")


_LOOPS = {}


def _loop(grad, kid, pairwise, skip_self):
    """The compiled loop for (gradient?, kernel, core rule, self rule), built on first use."""
    mask_q = bool(skip_self) or kid == SINGULAR
    key = (grad, kid, bool(pairwise), mask_q if grad else True)
    if key not in _LOOPS:
        _LOOPS[key] = _make_uj(kid, bool(pairwise), mask_q) if grad else _make_u(kid, pairwise)
    return _LOOPS[key]


def induced_velocity_gradient(targets_x, src_x, src_gamma, src_sigma, kernel_id,
                              target_sigma=None, out_u=None, out_J=None, skip_self=True,
                              accumulate=False, precision="float64"):
    """Velocity and velocity gradient induced by particles at targets (direct sum, O(M N)).

    Parameters
    ----------
    targets_x : (M, 3) array [m]
    src_x : (N, 3) array [m]
    src_gamma : (N, 3) array
        Vector strengths Γ [m^3/s].
    src_sigma : (N,) array
        Core sizes σ [m], > 0.
    kernel_id : int
        ``kernels.SINGULAR | GAUSSIAN | GAUSSIAN_ERF | WINCKELMANS``.
    target_sigma : (M,) array or None
        Pair core rule: None -> σ_ij = σ_j; given -> σ_ij = sqrt((σ_i² + σ_j²)/2) [m].
    out_u, out_J : arrays or None
        (M, 3) and (M, 3, 3) float64 outputs, overwritten (or added to if ``accumulate``).
    skip_self : bool
        Zero-distance pairs contribute nothing (True) or their regular r → 0 limit (False).
    precision : {"float64", "float32"}
        Arithmetic of the pair loop. float32 (Gaussian-erf and singular kernels): pair offsets
        from a nearby centre, kernel and row sums in float32, results added in float64; about
        2.7x the pair rate of float64 on AVX2 for a relative L2 error of ~1e-6 in u and ∇u
        (Gaussian-erf: 5e-7 to 2e-6 at 5k to 50k particles, ``benchmarks/vpm_direct.py``;
        bounded in tests/unit/test_vpm_single.py). Needs σ >= 1e-6 m.

    Returns
    -------
    u : (M, 3) array [m/s]
    J : (M, 3, 3) array [1/s], J[i, a, b] = ∂u_a/∂x_b.
    """
    _check_precision(precision)
    if precision == "float32":
        order, tx, ts2, sx, cols, erf, pairwise, out_u, out_J = _f32_inputs(
            targets_x, src_x, src_gamma, src_sigma, kernel_id, target_sigma, out_u, out_J, True)
        _uj_f32(order, tx, ts2, sx, *cols, erf, pairwise, bool(skip_self), bool(accumulate),
                target_block(tx.shape[0], get_num_threads()), out_u, out_J)
        return out_u, out_J
    t, tsig, src, kid, out_u, out_J = _prepare(targets_x, src_x, src_gamma, src_sigma,
                                               kernel_id, target_sigma, out_u, out_J, True)
    loop = _loop(True, kid, target_sigma is not None, skip_self)
    loop(t[0], t[1], t[2], tsig * tsig, *src, bool(accumulate), out_u, out_J)
    return out_u, out_J


def induced_velocity(targets_x, src_x, src_gamma, src_sigma, kernel_id, target_sigma=None,
                     out_u=None, skip_self=True, accumulate=False, precision="float64"):
    """Velocity induced by particles at targets (direct sum); see ``induced_velocity_gradient``.

    Pair core rule: σ_ij = σ_j when ``target_sigma`` is None, else sqrt((σ_i² + σ_j²)/2).
    Zero-distance pairs contribute nothing (u has no r → 0 self term for any kernel).
    ``precision="float32"``: the float32 velocity rows (``_single.row_u_f32``) in the target
    blocks of the u + ∇u loop.

    Returns
    -------
    u : (M, 3) array [m/s]
    """
    _check_precision(precision)
    if precision == "float32":
        order, tx, ts2, sx, cols, erf, pairwise, out_u, _ = _f32_inputs(
            targets_x, src_x, src_gamma, src_sigma, kernel_id, target_sigma, out_u, None, False)
        _u_f32(order, tx, ts2, sx, *cols, erf, pairwise, bool(accumulate),
               target_block(tx.shape[0], get_num_threads()), out_u)
        return out_u
    t, tsig, src, kid, out_u, _ = _prepare(targets_x, src_x, src_gamma, src_sigma, kernel_id,
                                           target_sigma, out_u, None, False)
    loop = _loop(False, kid, target_sigma is not None, skip_self)
    loop(t[0], t[1], t[2], tsig * tsig, *src, bool(accumulate), out_u)
    return out_u
