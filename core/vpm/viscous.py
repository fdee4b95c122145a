"""Viscous diffusion: core spreading with RBF reset (Barba), and particle strength exchange.

Core spreading (see docs/theory_vpm.md): dσ²/dt = 2ν is exact for a Gaussian core. Once the
largest core has grown by β, every free particle is reset to σ₀ and Γ is re-fitted so that the
vorticity at the particle positions is kept: solve Σ_j Γ_j' ζ_σ₀(x_i - x_j) = ω(x_i) (one
symmetric positive-definite system per component) by conjugate gradients, after Barba,
Leonard & Allen (2005).

PSE: dΓ_i/dt = (2ν/σ_ij²) Σ_j (V_i Γ_j - V_j Γ_i) η_σij(x_i - x_j), with the Gaussian
η = ζ_gauss (second moment σ², so the operator is ν∇²ω to second order) and the symmetric
pair core σ_ij² = (σ_i² + σ_j²)/2; antisymmetric in (i, j), so Σ Γ is conserved exactly.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from vortexhub.core.vpm._approx import exp_neg
from vortexhub.core.vpm.kernels import GAUSSIAN_ERF, zeta

_GAUSS_NORM = (2.0 * math.pi) ** -1.5
# ζ_gauss(ρ) < 1e-16 ζ(0) beyond ρ² = 74 (ρ ≈ 8.6): pairs farther apart are skipped.
_RHO2_CUT = 74.0


@njit(cache=True, inline="always")
def _zeta_s(kid, s):
    """ζ(ρ) from s = ρ² (vectorisable for the Gaussian)."""
    if kid == GAUSSIAN_ERF:
        return _GAUSS_NORM * exp_neg(-0.5 * s)
    return zeta(kid, math.sqrt(s))


@njit(cache=True, parallel=True, fastmath=True)
def vorticity_at(tx, sx, sg, ssig, kid, out):
    """ω(x_i) = Σ_j Γ_j ζ(|x_i - x_j|/σ_j)/σ_j³ [1/s] at targets ``tx`` (M, 3)."""
    m = tx.shape[0]
    n = sx.shape[0]
    for i in prange(m):
        wx = 0.0
        wy = 0.0
        wz = 0.0
        for j in range(n):
            dx = tx[i, 0] - sx[j, 0]
            dy = tx[i, 1] - sx[j, 1]
            dz = tx[i, 2] - sx[j, 2]
            isg = 1.0 / ssig[j]
            s = (dx * dx + dy * dy + dz * dz) * isg * isg
            z = _zeta_s(kid, min(s, _RHO2_CUT)) * isg * isg * isg
            z = z if s < _RHO2_CUT else 0.0
            wx += z * sg[j, 0]
            wy += z * sg[j, 1]
            wz += z * sg[j, 2]
        out[i, 0] = wx
        out[i, 1] = wy
        out[i, 2] = wz


@njit(cache=True, parallel=True, fastmath=True)
def _rbf_matvec(x, v, sigma0, kid, out):
    """out_i = Σ_j v_j ζ_σ₀(x_i - x_j) for the three columns of v."""
    n = x.shape[0]
    isg = 1.0 / sigma0
    c = isg * isg * isg
    for i in prange(n):
        a0 = 0.0
        a1 = 0.0
        a2 = 0.0
        for j in range(n):
            dx = x[i, 0] - x[j, 0]
            dy = x[i, 1] - x[j, 1]
            dz = x[i, 2] - x[j, 2]
            s = (dx * dx + dy * dy + dz * dz) * isg * isg
            z = _zeta_s(kid, min(s, _RHO2_CUT)) * c
            z = z if s < _RHO2_CUT else 0.0
            a0 += z * v[j, 0]
            a1 += z * v[j, 1]
            a2 += z * v[j, 2]
        out[i, 0] = a0
        out[i, 1] = a1
        out[i, 2] = a2


def rbf_refit(x, gamma, sigma, sigma0, kernel_id, tol=1e-3, max_iter=50):
    """Γ' such that the field with all cores σ₀ has the vorticity of (Γ, σ) at the particles.

    Parameters
    ----------
    x : (n, 3) array [m]
    gamma : (n, 3) array [m^3/s]
    sigma : (n,) array [m]
        Current core sizes.
    sigma0 : float
        Core size after the reset [m].
    kernel_id : int
    tol : float
        Relative residual ‖Aγ - ω‖/‖ω‖ at which CG stops (per component) [1].
    max_iter : int

    Returns
    -------
    gamma_new : (n, 3) array [m^3/s]
    info : dict
        ``iterations`` and the final relative ``residual`` (max over components).
    """
    x = np.ascontiguousarray(x, dtype=np.float64)
    n = x.shape[0]
    omega = np.empty((n, 3))
    vorticity_at(x, x, np.ascontiguousarray(gamma), np.ascontiguousarray(sigma), kernel_id,
                 omega)
    # Preconditioner / first guess: Γ ~ ω / ζ_σ₀(0) scaled by the diagonal of A.
    diag = zeta(kernel_id, 0.0) / sigma0 ** 3
    g = np.array(gamma, dtype=np.float64, copy=True)
    ag = np.empty_like(g)
    _rbf_matvec(x, g, sigma0, kernel_id, ag)
    r = omega - ag
    z = r / diag
    p = z.copy()
    rz = np.einsum("ij,ij->j", r, z)
    wnorm = np.maximum(np.linalg.norm(omega, axis=0), 1e-300)
    res = np.linalg.norm(r, axis=0) / wnorm
    it = 0
    ap = np.empty_like(g)
    while it < max_iter and np.max(res) > tol:
        _rbf_matvec(x, p, sigma0, kernel_id, ap)
        pap = np.einsum("ij,ij->j", p, ap)
        alpha = np.where(pap > 0.0, rz / np.where(pap > 0.0, pap, 1.0), 0.0)
        g += p * alpha
        r -= ap * alpha
        z = r / diag
        rz_new = np.einsum("ij,ij->j", r, z)
        beta = np.where(rz > 0.0, rz_new / np.where(rz > 0.0, rz, 1.0), 0.0)
        p = z + p * beta
        rz = rz_new
        res = np.linalg.norm(r, axis=0) / wnorm
        it += 1
    return g, {"iterations": it, "residual": float(np.max(res))}


@njit(cache=True, parallel=True, fastmath=True)
def pse_rate(x, gamma, sigma, vol, nu, out):
    """dΓ_i/dt [m^3/s^2] of particle strength exchange (Gaussian η, symmetric pair core)."""
    n = x.shape[0]
    for i in prange(n):
        a0 = 0.0
        a1 = 0.0
        a2 = 0.0
        for j in range(n):
            dx = x[i, 0] - x[j, 0]
            dy = x[i, 1] - x[j, 1]
            dz = x[i, 2] - x[j, 2]
            s2 = 0.5 * (sigma[i] * sigma[i] + sigma[j] * sigma[j])
            is2 = 1.0 / s2
            s = (dx * dx + dy * dy + dz * dz) * is2
            eta = _GAUSS_NORM * exp_neg(-0.5 * min(s, _RHO2_CUT)) * is2 * math.sqrt(is2)
            w = 2.0 * nu * is2 * eta
            w = w if s < _RHO2_CUT else 0.0
            a0 += w * (vol[i] * gamma[j, 0] - vol[j] * gamma[i, 0])
            a1 += w * (vol[i] * gamma[j, 1] - vol[j] * gamma[i, 1])
            a2 += w * (vol[i] * gamma[j, 2] - vol[j] * gamma[i, 2])
        out[i, 0] = a0
        out[i, 1] = a1
        out[i, 2] = a2
