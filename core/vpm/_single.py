"""float32 pair kernels: the Gaussian-erf and singular (q, h) in single precision, vectorisable.

Used by the float32 rows of the direct sum (``vortexhub.core.vpm.direct``) and of the FMM near
field (``vortexhub.core.vpm.fast._nearfield``). Every constant is a ``np.float32`` (a float64
literal would promote the whole chain to double and cost the 8-wide vectors); the code is
straight-line with selects, so that LLVM vectorises the loops that inline it (checked in
``tests/unit/test_vpm_single.py`` on the assembly: packed single ``ps`` ymm FMAs).

Radial functions as in ``vortexhub.core.vpm.kernels`` (ρ = r/σ): q = G(ρ)/σ³, h = H(ρ)/σ⁵ with
G = g/ρ³, H = G'/ρ, g = erf(ρ/√2) - √(2/π) ρ exp(-ρ²/2):

- ρ² < 2: G and H from Chebyshev fits in ρ² (degree 8) of their Taylor series (no
  cancellation, which in H's closed form costs 4e-6 at ρ² = 1);
- ρ² ≥ 2: g = 1 - exp(-ρ²/2) (erfcx(ρ/√2) + √(2/π) ρ), erfcx from a degree-8 Chebyshev fit in
  t = 1/(1 + ρ/(2√2)) on ρ ∈ [√2, 6.5] (one division gives both 1/ρ and t), exp from 2ⁿ times a
  degree-6 fit on [-ln2/2, ln2/2] with 2ⁿ built from its bits; beyond ρ = 6.5 the exponential is
  set to zero (its terms are < 1e-7 of g and of H).

Fits are made at import against float64 references (``math.erfc``, the Taylor series); their
relative errors, checked by the tests, are below 3e-7, i.e. a few float32 ulps.
"""

from math import erfc, exp, factorial, log, pi, sqrt

import numpy as np
from numba import njit

from vortexhub.core.vpm._approx import _pow2
from vortexhub.core.vpm.kernels import GAUSSIAN_ERF, SINGULAR

F32 = np.float32
# the kernels that have float32 rows here
F32_KERNELS = (GAUSSIAN_ERF, SINGULAR)
# regularised float32 rows need σ >= this [m]: h ~ 1/σ⁵ is 1e30 at 1e-6 m (float32 max 3.4e38)
F32_MIN_SIGMA = 1e-6
RHO_EXP_MAX = 6.5
RHO2_SERIES_MAX = 2.0


def _cheb_monomial(fun, a, b, deg, n=4000):
    """Monomial coefficients (low first) in u = (x - mid)/half of a Chebyshev fit on [a, b]."""
    x = np.linspace(a, b, n)
    mid, half = 0.5 * (a + b), 0.5 * (b - a)
    u = (x - mid) / half
    coef = np.polynomial.chebyshev.chebfit(u, [fun(v) for v in x], deg)
    return np.polynomial.chebyshev.cheb2poly(coef), mid, half


def _taylor_g3(r2):
    """G = g/ρ³ from its Taylor series in ρ² (float64 reference for the fit)."""
    return sum(sqrt(2 / pi) * (-0.5) ** k / (factorial(k) * (2 * k + 3)) * r2 ** k
               for k in range(20))


def _taylor_h(r2):
    """H = G'/ρ from its Taylor series in ρ² (float64 reference for the fit)."""
    return sum(sqrt(2 / pi) * (-0.5) ** k * 2 * k / (factorial(k) * (2 * k + 3)) * r2 ** (k - 1)
               for k in range(1, 21))


_EXP_C, _, _EXP_HALF = _cheb_monomial(exp, -0.5 * log(2.0), 0.5 * log(2.0), 6)
_G3_C, _G3_MID, _G3_HALF = _cheb_monomial(_taylor_g3, 0.0, RHO2_SERIES_MAX, 8)
_H_C, _, _ = _cheb_monomial(_taylor_h, 0.0, RHO2_SERIES_MAX, 8)
_T_LO = 1.0 / (1.0 + RHO_EXP_MAX / (2.0 * sqrt(2.0)))
_T_HI = 1.0 / (1.0 + sqrt(RHO2_SERIES_MAX) / (2.0 * sqrt(2.0)))
_ERFCX_C, _T_MID, _T_HALF = _cheb_monomial(
    lambda t: erfc(2.0 * (1.0 / t - 1.0)) * exp(4.0 * (1.0 / t - 1.0) ** 2), _T_LO, _T_HI, 8)

E0, E1, E2, E3, E4, E5, E6 = (F32(c) for c in _EXP_C)
G0, G1, G2, G3, G4, G5, G6, G7, G8 = (F32(c) for c in _G3_C)
H0, H1, H2, H3, H4, H5, H6, H7, H8 = (F32(c) for c in _H_C)
X0, X1, X2, X3, X4, X5, X6, X7, X8 = (F32(c) for c in _ERFCX_C)
INV_EXP_HALF = F32(1.0 / _EXP_HALF)
LOG2E = F32(1.0 / log(2.0))
LN2 = F32(log(2.0))
T_MID = F32(_T_MID)
INV_T_HALF = F32(1.0 / _T_HALF)
G_MID = F32(_G3_MID)
INV_G_HALF = F32(1.0 / _G3_HALF)
SQ2PI = F32(sqrt(2.0 / pi))
HALF = F32(0.5)
ONE = F32(1.0)
ZERO = F32(0.0)
THREE = F32(3.0)
MINUS_THREE = F32(-3.0)
RHO2_EXP_MAX = F32(RHO_EXP_MAX ** 2)
INV_2SQRT2 = F32(1.0 / (2.0 * sqrt(2.0)))
TINY = F32(1e-30)
RHO2_SMALL = F32(RHO2_SERIES_MAX)


@njit(cache=True, inline="always", fastmath=True, error_model="numpy")
def _estrin8(x, c0, c1, c2, c3, c4, c5, c6, c7, c8):
    """c0 + c1 x + ... + c8 x⁸ by Estrin's scheme: four dependent multiply-adds deep instead
    of Horner's eight, so that the pair loops, which chain several polynomials per pair, are
    not bound by their latency (3 more operations)."""
    x2 = x * x
    x4 = x2 * x2
    return ((c0 + c1 * x) + (c2 + c3 * x) * x2) + ((c4 + c5 * x) + (c6 + c7 * x) * x2) * x4 \
        + c8 * (x4 * x4)


@njit(cache=True, inline="always", fastmath=True, error_model="numpy")
def _estrin6(x, c0, c1, c2, c3, c4, c5, c6):
    """c0 + c1 x + ... + c6 x⁶ by Estrin's scheme (see ``_estrin8``)."""
    x2 = x * x
    return ((c0 + c1 * x) + (c2 + c3 * x) * x2) + ((c4 + c5 * x) + c6 * x2) * (x2 * x2)


@njit(cache=True, inline="always", fastmath=True, error_model="numpy")
def exp_f32(x):
    """exp(x) in float32 for x in [-87, 0] (relative error < 2e-7 on [-30, 0], where the kernel
    uses it, and < 4e-7 down to -87, from the float32 rounding of x - n ln2)."""
    n = np.floor(x * LOG2E + HALF)
    r = (x - n * LN2) * INV_EXP_HALF
    return _estrin6(r, E0, E1, E2, E3, E4, E5, E6) * _pow2(n)


@njit(cache=True, inline="always", fastmath=True, error_model="numpy")
def _erf_tail_f32(rho2):
    """(ρ, 1/ρ, e, w) at ρ² (float32, branch-free): e = exp(-ρ²/2) and
    w = 1 - g = e (erfcx(ρ/√2) + √(2/π) ρ), erfcx by its polynomial in t; e = 0 beyond
    ρ = 6.5. The part the Gaussian-erf kernel and its difference from the singular one share."""
    rho = np.sqrt(rho2)
    bq = ONE + rho * INV_2SQRT2
    q = ONE / (rho * bq + TINY)
    inv_rho = q * bq
    t = (q * rho - T_MID) * INV_T_HALF
    rr = min(rho2, RHO2_EXP_MAX)
    e = exp_f32(-HALF * rr)
    e = e if rho2 < RHO2_EXP_MAX else ZERO
    p = _estrin8(t, X0, X1, X2, X3, X4, X5, X6, X7, X8)
    return rho, inv_rho, e, e * (p + SQ2PI * rho)


@njit(cache=True, inline="always", fastmath=True, error_model="numpy")
def _g_small(s):
    """G below ρ² = 2: the degree-8 fit of its Taylor series, at s = (ρ² - G_MID)/G_HALF."""
    return _estrin8(s, G0, G1, G2, G3, G4, G5, G6, G7, G8)


@njit(cache=True, inline="always", fastmath=True, error_model="numpy")
def erf_gh_tail_f32(rho2):
    """(G, H) of the Gaussian-erf kernel for ρ² >= 2 only (float32, branch-free): the tail form
    of ``erf_gh_f32`` without the series, for pairs known to lie at least √2 cores apart."""
    rho, inv_rho, e, w = _erf_tail_f32(rho2)
    g = ONE - w
    ir2 = inv_rho * inv_rho
    ir3 = ir2 * inv_rho
    return g * ir3, (SQ2PI * rho2 * rho * e - THREE * g) * ir3 * ir2


@njit(cache=True, inline="always", fastmath=True, error_model="numpy")
def erf_gh_f32(rho2):
    """(G, H) of the Gaussian-erf kernel at ρ² (float32, branch-free); see the module doc."""
    g3_big, h_big = erf_gh_tail_f32(rho2)
    s = (rho2 - G_MID) * INV_G_HALF
    g3 = _g_small(s)
    hs = _estrin8(s, H0, H1, H2, H3, H4, H5, H6, H7, H8)
    small = rho2 < RHO2_SMALL
    return (g3 if small else g3_big), (hs if small else h_big)


@njit(cache=True, inline="always", fastmath=True, error_model="numpy")
def erf_g_f32(rho2):
    """G of the Gaussian-erf kernel at ρ² (float32, branch-free): ``erf_gh_f32`` without H,
    for the velocity-only rows."""
    rho, inv_rho, e, w = _erf_tail_f32(rho2)
    g3_big = (ONE - w) * inv_rho * inv_rho * inv_rho
    g3 = _g_small((rho2 - G_MID) * INV_G_HALF)
    return g3 if rho2 < RHO2_SMALL else g3_big


@njit(cache=True, inline="always", fastmath=True, error_model="numpy")
def erf_dgh_f32(rho2):
    """(G - ρ⁻³, H + 3 ρ⁻⁵): the Gaussian-erf minus the singular kernel at ρ² >= 2 (float32,
    branch-free), from 1 - g = e (erfcx(ρ/√2) + √(2/π) ρ), e = exp(-ρ²/2):
    -(1 - g)/ρ³ and (√(2/π) ρ³ e + 3 (1 - g))/ρ⁵, so the difference carries no cancellation;
    0 beyond ρ = 6.5 (as ``erf_gh_f32``)."""
    rho, inv_rho, e, w = _erf_tail_f32(rho2)
    ir2 = inv_rho * inv_rho
    ir3 = ir2 * inv_rho
    return -w * ir3, (SQ2PI * rho2 * rho * e + THREE * w) * ir3 * ir2


@njit(cache=True, inline="always", fastmath=True, error_model="numpy")
def singular_qh_f32(r2):
    """(q, h) = (1/r³, -3/r⁵) in float32; (0, 0) at r = 0."""
    ok = r2 > ZERO
    ir = ONE / np.sqrt(r2 if ok else ONE)  # vrsqrtps + a Newton step under fastmath
    ir2 = ir * ir
    q = ir2 * ir if ok else ZERO
    return q, MINUS_THREE * q * ir2


# --- rows: sums over sources j0..j1 of one target, float32 throughout. Positions are offsets
# from a nearby centre (the target's block or leaf), so that float32 keeps ~1e-7 of the pair
# distance; the 12 sums are those of ``vortexhub.core.vpm.kernels`` (u: q d x Γ; ∇u:
# h (d x Γ) d^T + q [Γ]x), returned unscaled (the caller multiplies by -1/4π in float64).
#
# A row runs in chunks of ROW_CHUNK sources, each in two loops: the kernel's (q, h) of every
# pair into a scratch (2, ROW_CHUNK) (``row_scratch``), then the sums (``sum_terms``). One fused
# loop kept the 12 accumulators, the 3 target coordinates and the kernel's temporaries live at
# once, more than the 16 ymm registers of AVX2, and spilled: measured on one Zen 2 core, a
# 2322-source row of which 1871 regularised took 9.26 µs fused and 7.69 µs split (4.4 -> 3.5
# ns per regularised pair, the singular row 1.9 -> 1.5 ns). A chunk's sources and scratch
# (160 KB at 4096) stay in L2; chunks of 256 were slower in the near field (loop set-up and
# scalar remainders per chunk), 1024 and 4096 the same.

#: sources per chunk of a row (a multiple of the 8 float32 lanes)
ROW_CHUNK = 4096


@njit(cache=True, inline="always")
def row_scratch():
    """The (q, h) scratch of one row's chunk: (2, ROW_CHUNK) float32 (one per thread)."""
    return np.empty((2, ROW_CHUNK), F32)


@njit(cache=True, inline="always", fastmath=True, error_model="numpy")
def pair_terms(q, h, dx, dy, dz, gx, gy, gz):
    """The 12 sums' terms of one pair (u: q d x Γ; ∇u row-major). No constants, so it keeps
    the precision of its arguments: the float64 rows of ``fast._nearfield`` use it too."""
    cx = dy * gz - dz * gy
    cy = dz * gx - dx * gz
    cz = dx * gy - dy * gx
    hx = h * cx
    hy = h * cy
    hz = h * cz
    return (q * cx, q * cy, q * cz, hx * dx, hx * dy + q * gz, hx * dz - q * gy,
            hy * dx - q * gz, hy * dy, hy * dz + q * gx, hz * dx + q * gy, hz * dy - q * gx,
            hz * dz)


@njit(cache=True, inline="always", fastmath=True, error_model="numpy")
def add_terms(a, t):
    """Element-wise sum of two 12-tuples (the row accumulators and one pair's terms)."""
    return (a[0] + t[0], a[1] + t[1], a[2] + t[2], a[3] + t[3], a[4] + t[4], a[5] + t[5],
            a[6] + t[6], a[7] + t[7], a[8] + t[8], a[9] + t[9], a[10] + t[10], a[11] + t[11])


@njit(cache=True, inline="always", fastmath=True, error_model="numpy")
def sum_terms(xi, yi, zi, rx, ry, rz, gx, gy, gz, qa, ha, acc):
    """``acc`` plus the sums of the pairs of one target with sources ``r*``, Γ ``g*`` whose
    kernel values are ``qa``, ``ha`` (equal-length slices; any float dtype, kept).

    ``acc`` holds 11 sums: u (3) and ∇u row-major without its last entry, which is the
    negative trace of the others' diagonal (a pair's ∇u term is trace-free: (d x Γ)·d = 0), see
    ``full_terms``. Eleven accumulators and explicit scalars: the 12-tuple form spilled."""
    u0, u1, u2, j0, j1, j2, j3, j4, j5, j6, j7 = acc
    for j in range(rx.shape[0]):
        dx = xi - rx[j]
        dy = yi - ry[j]
        dz = zi - rz[j]
        q = qa[j]
        h = ha[j]
        gxj = gx[j]
        gyj = gy[j]
        gzj = gz[j]
        cx = dy * gzj - dz * gyj
        cy = dz * gxj - dx * gzj
        cz = dx * gyj - dy * gxj
        u0 += q * cx
        u1 += q * cy
        u2 += q * cz
        hx = h * cx
        hy = h * cy
        hz = h * cz
        j0 += hx * dx
        j1 += hx * dy + q * gzj
        j2 += hx * dz - q * gyj
        j3 += hy * dx - q * gzj
        j4 += hy * dy
        j5 += hy * dz + q * gxj
        j6 += hz * dx + q * gyj
        j7 += hz * dy - q * gxj
    return (u0, u1, u2, j0, j1, j2, j3, j4, j5, j6, j7)


@njit(cache=True, inline="always", fastmath=True, error_model="numpy")
def full_terms(a):
    """The 12 sums (u, ∇u row-major) from ``sum_terms``'s 11."""
    return (a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8], a[9], a[10], -a[3] - a[7])


_ZERO11 = (ZERO, ZERO, ZERO, ZERO, ZERO, ZERO, ZERO, ZERO, ZERO, ZERO, ZERO)


@njit(cache=True, inline="always", fastmath=True, error_model="numpy")
def _qh_erf(xi, yi, zi, ai, beta, rx, ry, rz, rs2, ri1, ri2, skip, pairwise, qa, ha, form):
    """(q, h) of the Gaussian-erf kernel for the pairs of one target with equal-length source
    slices, into ``qa``, ``ha``. ``form``: 0 any ρ, 1 ρ² >= 2 only (``erf_gh_tail_f32``), 2
    minus the singular kernel, ρ² >= 2 (``erf_dgh_f32``)."""
    for j in range(rx.shape[0]):
        dx = xi - rx[j]
        dy = yi - ry[j]
        dz = zi - rz[j]
        r2 = dx * dx + dy * dy + dz * dz
        if pairwise:
            is2 = ONE / (ai + beta * rs2[j])
            is3 = is2 * np.sqrt(is2)
        else:
            is2 = ri2[j]
            is3 = is2 * ri1[j]
        if form == 2:
            gg, hh = erf_dgh_f32(r2 * is2)
        elif form == 1:
            gg, hh = erf_gh_tail_f32(r2 * is2)
        else:
            gg, hh = erf_gh_f32(r2 * is2)
        q = gg * is3
        qa[j] = ZERO if (skip and r2 == ZERO) else q
        ha[j] = hh * is3 * is2


@njit(cache=True, inline="always", fastmath=True, error_model="numpy")
def _qh_singular(xi, yi, zi, rx, ry, rz, qa, ha):
    """(q, h) of the singular kernel for the pairs of one target, into ``qa``, ``ha``."""
    for j in range(rx.shape[0]):
        dx = xi - rx[j]
        dy = yi - ry[j]
        dz = zi - rz[j]
        q, h = singular_qh_f32(dx * dx + dy * dy + dz * dz)
        qa[j] = q
        ha[j] = h


@njit(cache=True, inline="always", fastmath=True, error_model="numpy")
def _qh_erf_part(xi, yi, zi, ai, beta, rx, ry, rz, rs2, ri1, ri2, skip, pairwise, qa, ha, form,
                 c0, c1):
    """``_qh_erf`` on sources c0..c1 of a row, into the scratch slices ``qa``, ``ha``."""
    if c1 <= c0:
        return
    if pairwise:
        _qh_erf(xi, yi, zi, ai, beta, rx[c0:c1], ry[c0:c1], rz[c0:c1], rs2[c0:c1], ri1, ri2,
                skip, True, qa, ha, form)
    else:
        _qh_erf(xi, yi, zi, ai, beta, rx[c0:c1], ry[c0:c1], rz[c0:c1], rs2, ri1[c0:c1],
                ri2[c0:c1], skip, False, qa, ha, form)


@njit(cache=True, inline="always", fastmath=True, error_model="numpy")
def _row(xi, yi, zi, ai, beta, rx, ry, rz, rgx, rgy, rgz, rs2, ri1, ri2, j0, jtail, jreg, j1,
         skip, pairwise, scratch, corr):
    """Chunked row: the Gaussian-erf kernel on sources j0..jreg (``corr``: minus the singular
    one), from ``jtail`` on in its form for ρ² >= 2, the singular kernel on jreg..j1; one sum
    over all."""
    acc = _ZERO11
    for c0 in range(j0, j1, ROW_CHUNK):
        c1 = min(c0 + ROW_CHUNK, j1)
        ct = max(c0, min(jtail, c1))
        cr = max(ct, min(jreg, c1))
        if corr:
            _qh_erf_part(xi, yi, zi, ai, beta, rx, ry, rz, rs2, ri1, ri2, skip, pairwise,
                         scratch[0, :cr - c0], scratch[1, :cr - c0], 2, c0, cr)
        else:
            _qh_erf_part(xi, yi, zi, ai, beta, rx, ry, rz, rs2, ri1, ri2, skip, pairwise,
                         scratch[0, :ct - c0], scratch[1, :ct - c0], 0, c0, ct)
            _qh_erf_part(xi, yi, zi, ai, beta, rx, ry, rz, rs2, ri1, ri2, skip, pairwise,
                         scratch[0, ct - c0:cr - c0], scratch[1, ct - c0:cr - c0], 1, ct, cr)
        if c1 > cr:
            _qh_singular(xi, yi, zi, rx[cr:c1], ry[cr:c1], rz[cr:c1], scratch[0, cr - c0:c1 - c0],
                         scratch[1, cr - c0:c1 - c0])
        acc = sum_terms(xi, yi, zi, rx[c0:c1], ry[c0:c1], rz[c0:c1], rgx[c0:c1], rgy[c0:c1],
                        rgz[c0:c1], scratch[0, :c1 - c0], scratch[1, :c1 - c0], acc)
    return full_terms(acc)


@njit(cache=True, fastmath=True, error_model="numpy")
def row_erf_f32(xi, yi, zi, ai, beta, rx, ry, rz, rgx, rgy, rgz, rs2, ri1, ri2, j0, j1, skip,
                pairwise, scratch):
    """Gaussian-erf row. Core of a pair: 1/σ = ri1[j], 1/σ² = ri2[j] (source rule) or, when
    ``pairwise``, σ² = ai + beta rs2[j]. ``skip``: zero-distance pairs give nothing.
    ``scratch``: ``row_scratch()``.

    The arrays are sliced and every loop runs from 0: with a loop index that LLVM cannot prove
    non-negative, numba's negative-index wraparound turns every load into a scalar gather
    (docs/theory_fast.md).
    """
    return _row(xi, yi, zi, ai, beta, rx, ry, rz, rgx, rgy, rgz, rs2, ri1, ri2, j0, j1, j1, j1,
                skip, pairwise, scratch, False)


@njit(cache=True, fastmath=True, error_model="numpy")
def row_near_f32(xi, yi, zi, ai, beta, rx, ry, rz, rgx, rgy, rgz, rs2, ri1, ri2, j0, jtail, jreg,
                 j1, skip, pairwise, scratch):
    """The FMM near field's row of one target: Gaussian-erf on sources j0..jreg (its
    regularised prefix; from ``jtail`` on the sources lie at least √2 pair cores from it, and
    the series is skipped), singular on jreg..j1; as ``row_erf_f32``."""
    return _row(xi, yi, zi, ai, beta, rx, ry, rz, rgx, rgy, rgz, rs2, ri1, ri2, j0, jtail, jreg,
                j1, skip, pairwise, scratch, False)


@njit(cache=True, fastmath=True, error_model="numpy")
def row_singular_f32(xi, yi, zi, rx, ry, rz, rgx, rgy, rgz, j0, j1, scratch):
    """Singular-kernel row (zero-distance pairs give nothing); as ``row_erf_f32``."""
    return _row(xi, yi, zi, ZERO, ZERO, rx, ry, rz, rgx, rgy, rgz, rx, rx, rx, j0, j0, j0, j1,
                True, False, scratch, False)


@njit(cache=True, fastmath=True, error_model="numpy")
def row_erfcorr_f32(xi, yi, zi, ai, beta, rx, ry, rz, rgx, rgy, rgz, rs2, ri1, ri2, j0, j1,
                    pairwise, scratch):
    """Gaussian-erf minus singular kernel (``erf_dgh_f32``) over a row of pairs at ρ² >= 2
    (the correction lists of the FMM near field); cores and slicing as ``row_erf_f32``."""
    return _row(xi, yi, zi, ai, beta, rx, ry, rz, rgx, rgy, rgz, rs2, ri1, ri2, j0, j1, j1, j1,
                False, pairwise, scratch, True)


@njit(cache=True, inline="always", fastmath=True, error_model="numpy")
def _cross_add(u, q, dx, dy, dz, gx, gy, gz):
    """u + q d x Γ (the velocity sums of one pair)."""
    return (u[0] + q * (dy * gz - dz * gy), u[1] + q * (dz * gx - dx * gz),
            u[2] + q * (dx * gy - dy * gx))


@njit(cache=True, fastmath=True, error_model="numpy")
def row_u_f32(xi, yi, zi, ai, beta, rx, ry, rz, rgx, rgy, rgz, rs2, ri1, ri2, j0, j1, erf,
              pairwise):
    """Velocity-only row (the 3 sums of u: q d x Γ), Gaussian-erf (``erf``) or singular kernel;
    zero-distance pairs give nothing; cores and slicing as ``row_erf_f32`` (one loop per
    kernel and core rule, so that each vectorises)."""
    u = (ZERO, ZERO, ZERO)
    rx, ry, rz, rgx, rgy, rgz = rx[j0:j1], ry[j0:j1], rz[j0:j1], rgx[j0:j1], rgy[j0:j1], rgz[j0:j1]
    rs2, ri1, ri2 = rs2[j0:j1], ri1[j0:j1], ri2[j0:j1]
    n = rx.shape[0]
    if erf and pairwise:
        for j in range(n):
            dx = xi - rx[j]
            dy = yi - ry[j]
            dz = zi - rz[j]
            r2 = dx * dx + dy * dy + dz * dz
            is2 = ONE / (ai + beta * rs2[j])
            q = erf_g_f32(r2 * is2) * is2 * np.sqrt(is2)
            q = ZERO if r2 == ZERO else q
            u = _cross_add(u, q, dx, dy, dz, rgx[j], rgy[j], rgz[j])
    elif erf:
        for j in range(n):
            dx = xi - rx[j]
            dy = yi - ry[j]
            dz = zi - rz[j]
            r2 = dx * dx + dy * dy + dz * dz
            is2 = ri2[j]
            q = erf_g_f32(r2 * is2) * is2 * ri1[j]
            q = ZERO if r2 == ZERO else q
            u = _cross_add(u, q, dx, dy, dz, rgx[j], rgy[j], rgz[j])
    else:
        for j in range(n):
            dx = xi - rx[j]
            dy = yi - ry[j]
            dz = zi - rz[j]
            q, _ = singular_qh_f32(dx * dx + dy * dy + dz * dz)
            u = _cross_add(u, q, dx, dy, dz, rgx[j], rgy[j], rgz[j])
    return u
