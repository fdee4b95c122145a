"""Regularised vortex-particle kernels (singular, Gaussian, Gaussian-erf, Winckelmans).

A particle p at x_p with vector strength Γ_p [m^3/s] and core size σ_p [m] carries the vorticity
ω(x) = Σ_p Γ_p ζ_σ(|x - x_p|), ζ_σ(r) = ζ(r/σ)/σ³, and induces (Biot–Savart)

    u(x) = -1/(4π) Σ_p g(ρ)/r³ (x - x_p) × Γ_p,    ρ = r/σ,   g(ρ) = 4π ∫_0^ρ ζ(t) t² dt.

Kernels (ρ = r/σ; FLOWVPM's definitions):

============  ==========================================  =========================================
kernel        ζ(ρ)                                        g(ρ)
============  ==========================================  =========================================
singular      δ                                           1
gaussian      3/(4π) exp(-ρ³)                             1 - exp(-ρ³)
gaussian_erf  (2π)^(-3/2) exp(-ρ²/2)                      erf(ρ/√2) - √(2/π) ρ exp(-ρ²/2)
winckelmans   15/(8π) (ρ² + 1)^(-7/2)                     ρ³ (ρ² + 5/2) / (ρ² + 1)^(5/2)
============  ==========================================  =========================================

The pair loops do not evaluate g itself but the two smooth, even functions

    G(ρ) = g(ρ)/ρ³,   H(ρ) = G'(ρ)/ρ = (ρ g'(ρ) - 3 g(ρ))/ρ⁵,

as q = g/r³ = G/σ³ and h = q'(r)/r = H/σ⁵, so that with d = x - x_p

    u   = -1/(4π) Σ q (d × Γ),
    ∂u_a/∂x_b = -1/(4π) Σ [ h (d × Γ)_a d_b + q ε_abc Γ_c ].

``pair_qh`` computes (q, h) branch-free: small ρ by series (no cancellation), large ρ by the
closed form with the polynomial exp/erfcx of ``vortexhub.core.vpm._approx``; both lanes are
computed and one is selected, which keeps the loops vectorised. Relative accuracy ≲ 2e-14.
"""

import math

from numba import njit

from vortexhub.core.vpm._approx import (
    ERFCX_K,
    ERFCX_ZMAX,
    _poly_erf_small_p,
    _poly_erfcx_t,
    _poly_gau_small_dg,
    _poly_gau_small_g,
    exp_neg,
)

SINGULAR = 0
GAUSSIAN = 1
GAUSSIAN_ERF = 2
WINCKELMANS = 3
KERNEL_IDS = {"singular": SINGULAR, "gaussian": GAUSSIAN, "gaussian_erf": GAUSSIAN_ERF,
              "winckelmans": WINCKELMANS}

_INV_SQRT2 = 0.7071067811865476
_INV_SQRT_2PI = 0.3989422804014327
_SQRT_2_OVER_PI = 0.7978845608028654
_TWO_OVER_SQRT_PI = 1.1283791670955126
_INV_4PI = 0.07957747154594767


@njit(cache=True, inline="always")
def g_dg(kernel_id, rho):
    """Regularising function g(ρ) and its derivative dg/dρ (reference, scalar, uses math.erf).

    Parameters
    ----------
    kernel_id : int
        One of SINGULAR, GAUSSIAN, GAUSSIAN_ERF, WINCKELMANS.
    rho : float
        r/σ [1].

    Returns
    -------
    (float, float)
        g(ρ) [1] and dg/dρ [1].
    """
    if kernel_id == GAUSSIAN:
        e = math.exp(-rho * rho * rho)
        return -math.expm1(-rho * rho * rho), 3.0 * rho * rho * e
    if kernel_id == GAUSSIAN_ERF:
        e = math.exp(-0.5 * rho * rho)
        return (math.erf(rho * _INV_SQRT2) - _SQRT_2_OVER_PI * rho * e,
                _SQRT_2_OVER_PI * rho * rho * e)
    if kernel_id == WINCKELMANS:
        s = rho * rho
        a = s + 1.0
        return rho ** 3 * (s + 2.5) / a ** 2.5, 7.5 * s / a ** 3.5
    return 1.0, 0.0


@njit(cache=True, inline="always")
def zeta(kernel_id, rho):
    """Vorticity distribution ζ(ρ) [1] (ζ_σ(r) = ζ(r/σ)/σ³); 0 for the singular kernel."""
    if kernel_id == GAUSSIAN:
        return 0.75 / math.pi * math.exp(-rho * rho * rho)
    if kernel_id == GAUSSIAN_ERF:
        return (2.0 * math.pi) ** -1.5 * math.exp(-0.5 * rho * rho)
    if kernel_id == WINCKELMANS:
        return 1.875 / math.pi * (rho * rho + 1.0) ** -3.5
    return 0.0


@njit(cache=True, inline="always")
def pair_qh(kernel_id, r2, sig2, inv_sig):
    """q = g(r/σ)/r³ [1/m³] and h = q'(r)/r [1/m⁵] for one pair, branch-free.

    Parameters
    ----------
    kernel_id : int
    r2 : float
        Squared distance [m²]; r2 = 0 gives finite values for the regularised kernels (the
        r → 0 limit) and inf/NaN for the singular one (callers mask r2 = 0).
    sig2, inv_sig : float
        σ² [m²] and 1/σ [1/m] of the pair.
    """
    inv_sig2 = inv_sig * inv_sig
    inv_sig3 = inv_sig2 * inv_sig
    if kernel_id == GAUSSIAN_ERF:
        s = r2 * inv_sig2
        r = math.sqrt(r2)
        z = r * inv_sig * _INV_SQRT2
        zc = min(z, ERFCX_ZMAX)
        dd = 1.0 / (r * (zc + ERFCX_K))
        inv_r = (zc + ERFCX_K) * dd
        inv_zk = r * dd
        e = exp_neg(-0.5 * s)
        erfcx = _poly_erfcx_t((zc - ERFCX_K) * inv_zk) * inv_zk
        inv_r2 = inv_r * inv_r
        q_big = (1.0 - e * (erfcx + _TWO_OVER_SQRT_PI * z)) * inv_r * inv_r2
        q_small = _INV_SQRT_2PI * e * inv_sig3 * _poly_erf_small_p(s)
        q = q_small if s < 1.0 else q_big
        # h = (ρ g' - 3 g)/(ρ⁵ σ⁵) in closed form in both regimes: its cancellation as s -> 0
        # costs relative accuracy ~eps/s in h, but h enters only as h (d × Γ) d ~ h r², so the
        # absolute error of the pair's gradient stays ~eps q(0) |Γ| (r = 0 is masked by callers).
        return q, (_SQRT_2_OVER_PI * e * inv_sig3 - 3.0 * q) * inv_r2
    if kernel_id == GAUSSIAN:
        r = math.sqrt(r2)
        rho = r * inv_sig
        u = r2 * inv_sig2 * rho
        e = exp_neg(-u)
        inv_r = 1.0 / r
        inv_r2 = inv_r * inv_r
        g = 1.0 - e
        q_big = g * inv_r * inv_r2
        h_big = 3.0 * (u * e - g) * inv_r * inv_r2 * inv_r2
        q_small = _poly_gau_small_g(u) * inv_sig3
        h_small = 3.0 * r * inv_sig3 * inv_sig3 * _poly_gau_small_dg(u)
        small = u < 0.5
        return (q_small if small else q_big), (h_small if small else h_big)
    if kernel_id == WINCKELMANS:
        s = r2 * inv_sig2
        a = 1.0 + s
        inv = 1.0 / (a * a * math.sqrt(a))
        return (s + 2.5) * inv * inv_sig3, -(10.5 + 3.0 * s) * inv / a * inv_sig3 * inv_sig2
    inv_r = 1.0 / math.sqrt(r2)
    inv_r2 = inv_r * inv_r
    q = inv_r * inv_r2
    return q, -3.0 * q * inv_r2


@njit(cache=True, inline="always")
def pair_q(kernel_id, r2, sig2, inv_sig):
    """q = g(r/σ)/r³ [1/m³] only (velocity without gradient); see ``pair_qh``."""
    inv_sig2 = inv_sig * inv_sig
    inv_sig3 = inv_sig2 * inv_sig
    if kernel_id == GAUSSIAN_ERF:
        s = r2 * inv_sig2
        r = math.sqrt(r2)
        z = r * inv_sig * _INV_SQRT2
        zc = min(z, ERFCX_ZMAX)
        dd = 1.0 / (r * (zc + ERFCX_K))
        inv_r = (zc + ERFCX_K) * dd
        inv_zk = r * dd
        e = exp_neg(-0.5 * s)
        erfcx = _poly_erfcx_t((zc - ERFCX_K) * inv_zk) * inv_zk
        q_big = (1.0 - e * (erfcx + _TWO_OVER_SQRT_PI * z)) * inv_r * inv_r * inv_r
        q_small = _INV_SQRT_2PI * e * inv_sig3 * _poly_erf_small_p(s)
        return q_small if s < 1.0 else q_big
    if kernel_id == GAUSSIAN:
        r = math.sqrt(r2)
        u = r2 * inv_sig2 * r * inv_sig
        inv_r = 1.0 / r
        q_big = (1.0 - exp_neg(-u)) * inv_r * inv_r * inv_r
        q_small = _poly_gau_small_g(u) * inv_sig3
        return q_small if u < 0.5 else q_big
    if kernel_id == WINCKELMANS:
        s = r2 * inv_sig2
        a = 1.0 + s
        return (s + 2.5) / (a * a * math.sqrt(a)) * inv_sig3
    inv_r = 1.0 / math.sqrt(r2)
    return inv_r * inv_r * inv_r


def kernel_id_of(name):
    """Integer id of a kernel name; raises ValueError naming the allowed names."""
    try:
        return KERNEL_IDS[name]
    except KeyError:
        raise ValueError(f"unknown kernel {name!r}; expected one of {sorted(KERNEL_IDS)}") from None
