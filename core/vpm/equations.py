"""Right-hand sides of the VPM equations and the relaxation, on flat arrays (docs/theory_vpm.md).

For each free particle, with u and J = ∇u (J[a, b] = ∂u_a/∂x_b) at its position:

    dx/dt = u + U∞(t)
    S     = (Γ·∇)ᵀu = Jᵀ Γ      (transposed)  |  (Γ·∇)u = J Γ  (classic)  |  0  (none)
    classic VPM:       dΓ/dt = S,               dσ/dt = 0
    reformulated VPM:  Z = (f + g)/(1 + 3f) (S·Γ)/|Γ|²   (f = 0, g = 1/5)
                       dΓ/dt = S - 3 Z Γ,        dσ/dt = -σ Z
    core spreading:    dσ/dt += ν/σ            (dσ²/dt = 2ν)

Relaxation (Pedrizzetti 1992, as in FLOWVPM), with ω = ∇ × u from J and ω̂ = ω/|ω|:

    Γ ← (1 - r) Γ + r |Γ| ω̂                     (pedrizzetti)
    Γ ← [(1 - r) Γ + r |Γ| ω̂] / sqrt(b²),  b² = 1 - 2 (1 - r) r (1 - Γ̂·ω̂)
                                                 (pedrizzetti_corrected: keeps |Γ|)
"""

from __future__ import annotations

import math

from numba import njit, prange

RVPM_F = 0.0
RVPM_G = 0.2

STRETCH_NONE = 0
STRETCH_TRANSPOSED = 1
STRETCH_CLASSIC = 2


@njit(cache=True, inline="always")
def stretch_component(Jm, g0, g1, g2, transposed, a):
    """Component a of Jmᵀ g (transposed: (g·∇)ᵀu) or Jm g (classic: (g·∇)u), Jm = ∇u (3, 3)."""
    if transposed:
        return Jm[0, a] * g0 + Jm[1, a] * g1 + Jm[2, a] * g2
    return Jm[a, 0] * g0 + Jm[a, 1] * g1 + Jm[a, 2] * g2


@njit(cache=True, parallel=True)
def rates(static, gamma, sigma, J, stretching, reformulated, nu_spread, dgdt, dsdt):
    """dΓ/dt [m^3/s^2] and dσ/dt [m/s] of every particle (zero for static ones).

    Parameters
    ----------
    static : (n,) bool
    gamma : (n, 3) array [m^3/s]
    sigma : (n,) array [m]
    J : (n, 3, 3) array [1/s]
    stretching : int
        STRETCH_NONE | STRETCH_TRANSPOSED | STRETCH_CLASSIC.
    reformulated : bool
        rVPM (f = 0, g = 1/5) instead of the classic VPM.
    nu_spread : float
        ν of core spreading [m^2/s] (0 without).
    dgdt, dsdt : (n, 3) and (n,) arrays
        Outputs.
    """
    n = gamma.shape[0]
    zfac = (RVPM_F + RVPM_G) / (1.0 + 3.0 * RVPM_F)
    for i in prange(n):
        if static[i]:
            dgdt[i, 0] = 0.0
            dgdt[i, 1] = 0.0
            dgdt[i, 2] = 0.0
            dsdt[i] = 0.0
            continue
        g0 = gamma[i, 0]
        g1 = gamma[i, 1]
        g2 = gamma[i, 2]
        if stretching == STRETCH_TRANSPOSED or stretching == STRETCH_CLASSIC:
            transposed = stretching == STRETCH_TRANSPOSED
            s0 = stretch_component(J[i], g0, g1, g2, transposed, 0)
            s1 = stretch_component(J[i], g0, g1, g2, transposed, 1)
            s2 = stretch_component(J[i], g0, g1, g2, transposed, 2)
        else:
            s0 = 0.0
            s1 = 0.0
            s2 = 0.0
        ds = 0.0
        if reformulated:
            gg = g0 * g0 + g1 * g1 + g2 * g2
            z = zfac * (s0 * g0 + s1 * g1 + s2 * g2) / gg if gg > 0.0 else 0.0
            s0 -= 3.0 * z * g0
            s1 -= 3.0 * z * g1
            s2 -= 3.0 * z * g2
            ds = -sigma[i] * z
        if nu_spread > 0.0:
            ds += nu_spread / sigma[i]
        dgdt[i, 0] = s0
        dgdt[i, 1] = s1
        dgdt[i, 2] = s2
        dsdt[i] = ds


@njit(cache=True, parallel=True)
def relax(static, gamma, J, rlxf, corrected):
    """Pedrizzetti relaxation of Γ towards ω = ∇ × u, in place (free particles only)."""
    n = gamma.shape[0]
    for i in prange(n):
        if static[i]:
            continue
        w0 = J[i, 2, 1] - J[i, 1, 2]
        w1 = J[i, 0, 2] - J[i, 2, 0]
        w2 = J[i, 1, 0] - J[i, 0, 1]
        nw = math.sqrt(w0 * w0 + w1 * w1 + w2 * w2)
        g0 = gamma[i, 0]
        g1 = gamma[i, 1]
        g2 = gamma[i, 2]
        ng = math.sqrt(g0 * g0 + g1 * g1 + g2 * g2)
        if nw == 0.0 or ng == 0.0:
            continue
        a = rlxf * ng / nw
        n0 = (1.0 - rlxf) * g0 + a * w0
        n1 = (1.0 - rlxf) * g1 + a * w1
        n2 = (1.0 - rlxf) * g2 + a * w2
        if corrected:
            cosang = (g0 * w0 + g1 * w1 + g2 * w2) / (ng * nw)
            b2 = 1.0 - 2.0 * (1.0 - rlxf) * rlxf * (1.0 - cosang)
            f = 1.0 / math.sqrt(b2) if b2 > 0.0 else 1.0
            n0 *= f
            n1 *= f
            n2 *= f
        gamma[i, 0] = n0
        gamma[i, 1] = n1
        gamma[i, 2] = n2
