"""Subfilter-scale (SFS) model of vortex stretching, with its dynamic coefficient.

The LES reading of the VPM (Alvarez & Ning 2024, "Stable vortex particle method formulation
for meshless large-eddy simulation", AIAA J. 62(2); FLOWVPM's ``Estr`` model and its
pseudo-three-level dynamic procedure) adds to each particle's strength equation the
dissipation of the stretching that the cores cannot resolve:

    dΓ_p/dt = S_p - C_p σ_p³/ζ(0) E_p,
    E_p     = Σ_q ζ_σq(|x_p - x_q|) (J_p - J_q)ᵀ Γ_q     (transposed; (J_p - J_q) Γ_q classic)

with ζ_σ(r) = ζ(r/σ)/σ³ the kernel's vorticity distribution and J = ∇u at the particles.
E is a near-field sum: ζ is negligible beyond ``RHO_CUT`` core sizes (Gaussian-erf:
exp(-ρ²/2) = 3e-4 of ζ(0) at ρ = 4), so it runs over a cell list of the particles, in cell
order, as E_p = J_pᵀ W_p - V_p with W_p = Σ_q ζ_σq Γ_q and V_p = Σ_q ζ_σq J_qᵀ Γ_q (two
weighted vector sums per pair instead of a matrix difference).

Model coefficient C_p (fixed over one step, computed at its first stage):

- ``constant``: C_p = C.
- ``dynamic`` (pseudo-three-level procedure): with a test filter α σ (α → 1),
  nume = (3α - 2) Γ_p·(ΔJ_pᵀ Γ_p),  deno = Γ_p·(E_p^α - E_p) σ_p³/ζ(0),
  where ΔJ_p = J_p(α σ) - J_p(σ) and E^α is E with ζ_ασ and the test-filter gradients. The
  regularisation changes only pairs within a few cores, so ΔJ is summed over the same cell
  list, to first order in 1 - α from the kernel's ∂/∂σ (``_gradient_change``): exact up to
  the ``RHO_CUT`` truncation and O(1 - α), free of the fast evaluator's far-field error, and
  without a second evaluation of the whole field. Numerator and denominator are Lagrangian
  averages, n ← r n_new + (1 - r) n_old with r = ``rlxf`` per step (a new particle starts
  its denominator at its first value), |C| held within [C_min, C_max] by moving the
  numerator, and C_p = |n/d| (FLOWUnsteady's ``pseudo3level_positive``).
- Backscatter clipping: C_p = 0 where C_p Γ_p·E_p < 0, so that the term only removes
  enstrophy (d|Γ|²/dt = -2 C σ³/ζ(0) Γ·E ≤ 0).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from vortexhub.core.vpm.equations import stretch_component
from vortexhub.core.vpm.kernels import _INV_4PI, GAUSSIAN, WINCKELMANS, zeta

#: Cut-off of the near-field sums [core sizes of the source]; ζ and the regularisation of
#: the Gaussian-erf kernel are below 4e-4 of their peak beyond it.
RHO_CUT = 4.0

#: Cells per cut-off length: the sums scan (2k + 1)³ cells of side cut/k around each particle.
CELLS_PER_CUT = 2


def cell_list(x, h):
    """Particles binned in cubes of side ``h`` [m], in cell order, with each cell's
    neighbourhood as contiguous ranges of the sorted particles.

    Returns
    -------
    order : (n,) int64
        Permutation that sorts the particles by cell: the pair loops run on ``a[order]``.
    cells : tuple (cell_of, ranges)
        ``cell_of`` (n,): occupied-cell index of each sorted particle; ``ranges`` (m, w², 2):
        for each occupied cell, the sorted particles of the (2k + 1)³ cells around it
        (k = ``CELLS_PER_CUT``) as w² = (2k + 1)² half-open ranges, one per column of cells
        along the third axis (consecutive keys, so consecutive particles).
    """
    lo = x.min(axis=0)
    coords = np.floor((x - lo) / h).astype(np.int64)
    dims = coords.max(axis=0) + 1
    key = (coords[:, 0] * dims[1] + coords[:, 1]) * dims[2] + coords[:, 2]
    order = np.argsort(key, kind="stable")
    keys, first, counts = np.unique(key[order], return_index=True, return_counts=True)
    start = np.append(first, key.size).astype(np.int64)
    cell_of = np.repeat(np.arange(keys.size, dtype=np.int64), counts)
    return order, (cell_of, _column_ranges(keys, start, dims.astype(np.int64), CELLS_PER_CUT))


@njit(cache=True, parallel=True)
def _column_ranges(keys, start, dims, k):
    """Neighbour ranges of every occupied cell (see ``cell_list``)."""
    m = keys.shape[0]
    w = 2 * k + 1
    out = np.zeros((m, w * w, 2), dtype=np.int64)
    for c in prange(m):
        key = keys[c]
        c2 = key % dims[2]
        c1 = (key // dims[2]) % dims[1]
        c0 = key // (dims[1] * dims[2])
        lo2 = max(c2 - k, 0)
        hi2 = min(c2 + k, dims[2] - 1)
        o = 0
        for a in range(-k, k + 1):
            for b in range(-k, k + 1):
                a0 = c0 + a
                b1 = c1 + b
                if 0 <= a0 < dims[0] and 0 <= b1 < dims[1]:
                    base = (a0 * dims[1] + b1) * dims[2]
                    out[c, o, 0] = start[np.searchsorted(keys, base + lo2)]
                    out[c, o, 1] = start[np.searchsorted(keys, base + hi2, side="right")]
                o += 1
    return out


@njit(cache=True, inline="always")
def _dzeta_over_rho(kid, rho, z):
    """ζ'(ρ)/ρ of the regularised kernels, given z = ζ(ρ)."""
    if kid == GAUSSIAN:
        return -3.0 * rho * z
    if kid == WINCKELMANS:
        return -7.0 * z / (rho * rho + 1.0)
    return -z                                                  # Gaussian-erf


@njit(cache=True, parallel=True)
def _gradient_change(x, gamma, sigma, kid, alpha, cell_of, ranges, rho_cut, out_dJ):
    """ΔJ_p = J_p(α σ) - J_p(σ) [1/s], to first order in 1 - α, from the pairs within
    ``rho_cut`` σ_q.

    With g'(ρ) = 4π ζ(ρ) ρ², the pair factors of ∇u (``kernels.pair_qh``) change with the
    core as ∂q/∂σ = -4π ζ(ρ)/σ⁴ and ∂h/∂σ = -4π ζ'(ρ)/(ρ σ⁶), so Δq = (α - 1) σ ∂q/∂σ.
    """
    n = x.shape[0]
    c = -_INV_4PI
    four_pi_da = 4.0 * math.pi * (alpha - 1.0)
    for i in prange(n):
        d00 = 0.0
        d01 = 0.0
        d02 = 0.0
        d10 = 0.0
        d11 = 0.0
        d12 = 0.0
        d20 = 0.0
        d21 = 0.0
        d22 = 0.0
        rng = ranges[cell_of[i]]
        for o in range(rng.shape[0]):
            for j in range(rng[o, 0], rng[o, 1]):
                dx = x[i, 0] - x[j, 0]
                dy = x[i, 1] - x[j, 1]
                dz = x[i, 2] - x[j, 2]
                r2 = dx * dx + dy * dy + dz * dz
                s = sigma[j]
                if r2 == 0.0 or r2 >= (rho_cut * s) ** 2:
                    continue
                rho = math.sqrt(r2) / s
                z = zeta(kid, rho)
                s3 = s * s * s
                dq = -four_pi_da * z / s3
                dh = -four_pi_da * _dzeta_over_rho(kid, rho, z) / (s3 * s * s)
                gx = gamma[j, 0]
                gy = gamma[j, 1]
                gz = gamma[j, 2]
                cx = dh * (dy * gz - dz * gy)
                cy = dh * (dz * gx - dx * gz)
                cz = dh * (dx * gy - dy * gx)
                d00 += cx * dx
                d01 += cx * dy + dq * gz
                d02 += cx * dz - dq * gy
                d10 += cy * dx - dq * gz
                d11 += cy * dy
                d12 += cy * dz + dq * gx
                d20 += cz * dx + dq * gy
                d21 += cz * dy - dq * gx
                d22 += cz * dz
        out_dJ[i, 0, 0] = c * d00
        out_dJ[i, 0, 1] = c * d01
        out_dJ[i, 0, 2] = c * d02
        out_dJ[i, 1, 0] = c * d10
        out_dJ[i, 1, 1] = c * d11
        out_dJ[i, 1, 2] = c * d12
        out_dJ[i, 2, 0] = c * d20
        out_dJ[i, 2, 1] = c * d21
        out_dJ[i, 2, 2] = c * d22


@njit(cache=True, parallel=True)
def _stretch(J, gamma, transposed, out):
    """S_q = J_qᵀ Γ_q (transposed) or J_q Γ_q [m^3/s^2] of every particle."""
    for i in prange(gamma.shape[0]):
        for a in range(3):
            out[i, a] = stretch_component(J[i], gamma[i, 0], gamma[i, 1], gamma[i, 2],
                                          transposed, a)


@njit(cache=True, parallel=True)
def _weighted_sums(x, gamma, S, St, sigma, kid, alpha, with_test, cell_of, ranges, rho_cut,
                   out_W, out_V, out_Wt, out_Vt):
    """W_p = Σ_q ζ_σq(r) Γ_q and V_p = Σ_q ζ_σq(r) S_q over the pairs within ``rho_cut`` σ_q,
    so that E_p = J_pᵀ W_p - V_p; with ``with_test`` also the test filter's
    W^α_p = Σ_q ζ_ασq(r) Γ_q and V^α_p = Σ_q ζ_ασq(r) S^α_q in the same pass."""
    n = x.shape[0]
    inv_a = 1.0 / alpha
    inv_a3 = inv_a * inv_a * inv_a
    for i in prange(n):
        w0 = 0.0
        w1 = 0.0
        w2 = 0.0
        v0 = 0.0
        v1 = 0.0
        v2 = 0.0
        t0 = 0.0
        t1 = 0.0
        t2 = 0.0
        u0 = 0.0
        u1 = 0.0
        u2 = 0.0
        rng = ranges[cell_of[i]]
        for o in range(rng.shape[0]):
            for j in range(rng[o, 0], rng[o, 1]):
                dx = x[i, 0] - x[j, 0]
                dy = x[i, 1] - x[j, 1]
                dz = x[i, 2] - x[j, 2]
                r2 = dx * dx + dy * dy + dz * dz
                s = sigma[j]
                if r2 >= (rho_cut * s) ** 2:
                    continue
                rho = math.sqrt(r2) / s
                inv_s3 = 1.0 / (s * s * s)
                w = zeta(kid, rho) * inv_s3
                w0 += w * gamma[j, 0]
                w1 += w * gamma[j, 1]
                w2 += w * gamma[j, 2]
                v0 += w * S[j, 0]
                v1 += w * S[j, 1]
                v2 += w * S[j, 2]
                if with_test:
                    wt = zeta(kid, rho * inv_a) * inv_s3 * inv_a3
                    t0 += wt * gamma[j, 0]
                    t1 += wt * gamma[j, 1]
                    t2 += wt * gamma[j, 2]
                    u0 += wt * St[j, 0]
                    u1 += wt * St[j, 1]
                    u2 += wt * St[j, 2]
        out_W[i, 0] = w0
        out_W[i, 1] = w1
        out_W[i, 2] = w2
        out_V[i, 0] = v0
        out_V[i, 1] = v1
        out_V[i, 2] = v2
        if with_test:
            out_Wt[i, 0] = t0
            out_Wt[i, 1] = t1
            out_Wt[i, 2] = t2
            out_Vt[i, 0] = u0
            out_Vt[i, 1] = u1
            out_Vt[i, 2] = u2


def stretching_sfs(x, gamma, sigma, J, kid, transposed, cells, alpha=None, dJ=None):
    """E_p = Σ_q ζ_σq(|x_p - x_q|) (J_p - J_q)ᵀ Γ_q [1/s²] ((J_p - J_q) Γ_q classic), and
    with a test filter (``alpha``, ``dJ``) also E^α_p, with ζ_ασq and J + ΔJ.

    Parameters
    ----------
    x, gamma, sigma, J : particle arrays (n, 3), (n, 3), (n,), (n, 3, 3), in cell order
    kid : int
        Kernel id.
    transposed : bool
    cells : tuple
        The cells of ``cell_list(x, h)`` (h ≥ ``RHO_CUT`` max σ / ``CELLS_PER_CUT``).
    alpha : float, optional
        Test-filter width ratio α.
    dJ : (n, 3, 3) array, optional
        ΔJ = J(α σ) - J(σ) of ``_gradient_change``.

    Returns
    -------
    E : (n, 3) array
    Et : (n, 3) array or None
        E^α (with ``alpha``).
    """
    n = x.shape[0]
    with_test = alpha is not None
    S = np.empty((n, 3))
    _stretch(J, gamma, transposed, S)
    W = np.empty((n, 3))
    V = np.empty((n, 3))
    if with_test:
        Jt = J + dJ
        St = np.empty((n, 3))
        _stretch(Jt, gamma, transposed, St)
        Wt = np.empty((n, 3))
        Vt = np.empty((n, 3))
    else:
        St = Wt = Vt = np.empty((1, 3))
    _weighted_sums(x, gamma, S, St, sigma, kid, 1.0 if alpha is None else alpha, with_test,
                   *cells, RHO_CUT, W, V, Wt, Vt)
    E = np.empty((n, 3))
    _stretch(J, W, transposed, E)          # J_pᵀ W_p (the map is linear in its vector)
    E -= V
    if not with_test:
        return E, None
    Et = np.empty((n, 3))
    _stretch(Jt, Wt, transposed, Et)
    return E, Et - Vt


@njit(cache=True, parallel=True)
def _dynamic_coefficient(free, gamma, sigma, dJ, E, Et, transposed, alpha, zeta0, rlxf, c_min,
                         c_max, num, den, C):
    """Pseudo-three-level dynamic C_p with Lagrangian averages ``num``/``den`` (in place)."""
    n = gamma.shape[0]
    for i in prange(n):
        if not free[i]:
            C[i] = 0.0
            continue
        g0 = gamma[i, 0]
        g1 = gamma[i, 1]
        g2 = gamma[i, 2]
        ds0 = stretch_component(dJ[i], g0, g1, g2, transposed, 0)
        ds1 = stretch_component(dJ[i], g0, g1, g2, transposed, 1)
        ds2 = stretch_component(dJ[i], g0, g1, g2, transposed, 2)
        nume = (3.0 * alpha - 2.0) * (ds0 * g0 + ds1 * g1 + ds2 * g2)
        s3 = sigma[i] ** 3
        deno = ((Et[i, 0] - E[i, 0]) * g0 + (Et[i, 1] - E[i, 1]) * g1
                + (Et[i, 2] - E[i, 2]) * g2) * s3 / zeta0
        if den[i] == 0.0:
            den[i] = deno
        nume = rlxf * nume + (1.0 - rlxf) * num[i]
        deno = rlxf * deno + (1.0 - rlxf) * den[i]
        if deno == 0.0:
            num[i] = 0.0
            den[i] = 0.0
            C[i] = 0.0
            continue
        ratio = abs(nume / deno)
        if ratio > c_max:
            if abs(deno) < abs(den[i]):
                deno = math.copysign(abs(den[i]), deno)
            if abs(nume / deno) >= c_max:
                nume = math.copysign(abs(deno) * c_max, nume)
        elif ratio < c_min:
            nume = math.copysign(abs(deno) * c_min, nume)
        num[i] = nume
        den[i] = deno
        C[i] = abs(nume / deno)


@njit(cache=True, parallel=True)
def _clip_and_add(free, gamma, sigma, E, C, zeta0, clip, dgdt):
    """Backscatter clipping of C, then dΓ/dt -= C σ³/ζ(0) E (free particles)."""
    n = gamma.shape[0]
    for i in prange(n):
        if not free[i]:
            continue
        if clip and C[i] * (gamma[i, 0] * E[i, 0] + gamma[i, 1] * E[i, 1]
                            + gamma[i, 2] * E[i, 2]) < 0.0:
            C[i] = 0.0
        f = C[i] * sigma[i] ** 3 / zeta0
        dgdt[i, 0] -= f * E[i, 0]
        dgdt[i, 1] -= f * E[i, 1]
        dgdt[i, 2] -= f * E[i, 2]


def zeta0(kernel_id: int) -> float:
    """ζ(0) of a regularised kernel [1]."""
    return float(_zeta_at(kernel_id, 0.0))


@njit(cache=True)
def _zeta_at(kid, rho):
    return zeta(kid, rho)


def add_sfs(field, settings, kernel_id: int, transposed: bool, first_stage: bool,
            dgdt: np.ndarray) -> None:
    """Add the SFS term of ``settings`` (``SFSSettings``) to ``dgdt`` of a field's free
    particles, from its last evaluated ``J``; the coefficient is (re)computed when
    ``first_stage`` and kept in the field's ``sfs_C`` column for the step's later stages.

    Parameters
    ----------
    field : ParticleField
    settings : SFSSettings
    kernel_id : int
    transposed : bool
        Transposed stretching scheme (else classic).
    first_stage : bool
        Euler step or the first RK stage.
    dgdt : (n, 3) array
        dΓ/dt [m^3/s^2], updated in place.
    """
    f = field
    if settings.model == "none" or f.n < 2:
        return
    order, cells = cell_list(f.x, RHO_CUT * float(np.max(f.sigma)) / CELLS_PER_CUT)
    x = np.ascontiguousarray(f.x[order])
    gamma = np.ascontiguousarray(f.gamma[order])
    sigma = np.ascontiguousarray(f.sigma[order])
    J = np.ascontiguousarray(f.J[order])
    free = ~f.static[order]
    z0 = zeta0(kernel_id)
    C = f.view("sfs_C")[order]
    if not (first_stage and settings.model == "dynamic"):
        E, _ = stretching_sfs(x, gamma, sigma, J, kernel_id, transposed, cells)
        if first_stage:
            C = np.where(free, settings.C, 0.0)
    else:
        alpha = settings.alpha
        dJ = np.empty((f.n, 3, 3))
        _gradient_change(x, gamma, sigma, kernel_id, alpha, *cells, RHO_CUT, dJ)
        E, Et = stretching_sfs(x, gamma, sigma, J, kernel_id, transposed, cells, alpha, dJ)
        num = f.view("sfs_num")[order]
        den = f.view("sfs_den")[order]
        _dynamic_coefficient(free, gamma, sigma, dJ, E, Et, transposed, alpha, z0,
                             settings.rlxf, settings.C_min, settings.C_max, num, den, C)
        f.view("sfs_num")[order] = num
        f.view("sfs_den")[order] = den
    dg = np.zeros_like(E)
    _clip_and_add(free, gamma, sigma, E, C, z0, settings.clip_backscatter, dg)
    f.view("sfs_E")[order] = E
    f.view("sfs_C")[order] = C
    dgdt[order] += dg
