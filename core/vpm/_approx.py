"""Branch-free polynomial approximations used inside the pair loops (exp, erfcx, small-ρ series).

Every function here is straight-line floating-point code (polynomials by Estrin's scheme,
``_estrin16``; one integer bit-trick for 2**n) so that LLVM vectorises the pair loops that
inline it. The coefficients were generated offline (Taylor series, or interpolation at
Chebyshev nodes against scipy.special), as stated next to each function with its relative
accuracy over the range where it is used (checked by
``tests/unit/test_vpm_kernels.py`` against ``math``/``scipy``).
"""

from llvmlite import ir
from numba import njit, types
from numba.extending import intrinsic

LOG2E = 1.4426950408889634
LN2 = 0.6931471805599453
HALF_LN2 = 0.34657359027997264


@intrinsic
def _pow2(typingctx, nf):
    """2**n built from its bits (vectorisable) for an integral ``n``: float64 n in
    [-1022, 1023] (exponent bias 1023, 52 mantissa bits) or float32 n in [-126, 127] (bias 127,
    23 bits); the result has the type of ``n``."""
    single = nf == types.float32
    sig = types.float32(types.float32) if single else types.float64(types.float64)
    int_t = ir.IntType(32 if single else 64)
    bias, shift = (127, 23) if single else (1023, 52)

    def codegen(context, builder, signature, args):
        (x,) = args
        n = builder.fptosi(x, ir.IntType(32))
        if not single:
            n = builder.sext(n, int_t)
        biased = builder.add(n, ir.Constant(int_t, bias))
        bits = builder.shl(biased, ir.Constant(int_t, shift))
        return builder.bitcast(bits, ir.FloatType() if single else ir.DoubleType())

    return sig, codegen


@njit(cache=True, inline="always")
def _estrin16(x, c):
    """c[0] + c[1] x + ... + c[15] x¹⁵ by Estrin's scheme: x², x⁴, x⁸, then pairs, quads and
    octets of terms, four dependent multiply-adds deep where Horner's rule of degree 14 is 14
    deep. Zero coefficients padding a lower degree fold away under the loops' fastmath.
    """
    x2 = x * x
    x4 = x2 * x2
    x8 = x4 * x4
    b0 = (c[0] + c[1] * x) + (c[2] + c[3] * x) * x2
    b1 = (c[4] + c[5] * x) + (c[6] + c[7] * x) * x2
    b2 = (c[8] + c[9] * x) + (c[10] + c[11] * x) * x2
    b3 = (c[12] + c[13] * x) + (c[14] + c[15] * x) * x2
    return (b0 + b1 * x4) + (b2 + b3 * x4) * x8


@njit(cache=True, inline="always")
def exp_neg(x):
    """exp(x) for x <= 0 (x < -700 is clamped; the result is then ~1e-304, i.e. zero here).

    n = floor(x log2 e), r = x - n ln2 in [0, ln2), exp(r) = sqrt(2) exp(r - ln2/2) with a
    degree-11 Taylor polynomial on |r - ln2/2| <= 0.347 (truncation 6.3e-15), times 2**n from its
    bits. Relative error <= 7e-15 for x in [-1, 0] and <= ~1e-13 at x = -700 (n ln2 rounding).
    """
    x = max(x, -700.0)
    n = (x * LOG2E) // 1.0
    r = x - n * LN2 - HALF_LN2
    return _poly_exp(r) * _pow2(n)


# --- erfcx(z) = exp(z^2) erfc(z) on z in [1/sqrt(2), 6.5]: erfcx(z) = T(t) / (z + 3),
# t = (z - 3) / (z + 3); T is a degree-14 polynomial in t obtained by interpolation at Chebyshev
# nodes of t in [-0.6185, 0.3684] against scipy.special.erfcx; max relative error 5e-15.
ERFCX_K = 3.0
ERFCX_ZMAX = 6.5


# degree 11, low first, padded to 16 coefficients
_C_EXP = (
    1.4142135623730951, 1.4142135623730951, 0.7071067811865476, 0.23570226039551587,
    0.05892556509887897, 0.011785113019775794, 0.0019641855032959655, 0.00028059792904228077,
    3.5074741130285096e-05, 3.897193458920567e-06, 3.8971934589205664e-07, 3.5429031444732425e-08,
    0.0, 0.0, 0.0, 0.0)


@njit(cache=True, inline="always")
def _poly_exp(x):
    return _estrin16(x, _C_EXP)


# degree 14, low first, padded to 16 coefficients
_C_ERFCX_T = (
    1.0740069070883391, -0.8833944531699233, 0.5902283571046344, -0.31046726189410806,
    0.11952776124553394, -0.02682723496326882, -0.0012124155546205737, 0.003034070154830107,
    -0.0005483189813748693, -0.0002768760781186656, 0.00010754387028504394, 3.095970299140364e-05,
    -1.6843390141287116e-05, -5.8197359019572515e-06, 4.191823191391013e-07, 0.0)


@njit(cache=True, inline="always")
def _poly_erfcx_t(x):
    """erfcx(z) (z + 3) as a polynomial in t = (z - 3)/(z + 3), z in [0.707, 6.5]."""
    return _estrin16(x, _C_ERFCX_T)


# degree 13, low first, padded to 16 coefficients
_C_ERF_SMALL_P = (
    0.6666666666666666, 0.13333333333333333, 0.01904761904761905, 0.0021164021164021165,
    0.0001924001924001924, 1.48000148000148e-05, 9.8666765333432e-07, 5.803927372554824e-08,
    3.0546986171341176e-09, 1.4546183891114846e-10, 6.324427778745585e-12, 2.529771111498234e-13,
    9.369522635178644e-15, 3.230869874199533e-16, 0.0, 0.0)


@njit(cache=True, inline="always")
def _poly_erf_small_p(x):
    """P(s) = sum_m 2 s^m / (2m+3)!!, so that G_erf(s) = exp(-s/2) P(s) / sqrt(2 pi); s < 1."""
    return _estrin16(x, _C_ERF_SMALL_P)


# degree 13, low first, padded to 16 coefficients
_C_GAU_SMALL_G = (
    1.0, -0.5, 0.16666666666666666, -0.041666666666666664, 0.008333333333333333,
    -0.001388888888888889, 0.0001984126984126984, -2.48015873015873e-05, 2.7557319223985893e-06,
    -2.755731922398589e-07, 2.505210838544172e-08, -2.08767569878681e-09, 1.6059043836821613e-10,
    -1.1470745597729725e-11, 0.0, 0.0)


@njit(cache=True, inline="always")
def _poly_gau_small_g(x):
    """(1 - exp(-u))/u = sum_k (-u)^k/(k+1)!, 14 terms, for u = rho^3 < 0.5."""
    return _estrin16(x, _C_GAU_SMALL_G)


# degree 13, low first, padded to 16 coefficients
_C_GAU_SMALL_DG = (
    -0.5, 0.3333333333333333, -0.125, 0.03333333333333333, -0.006944444444444445,
    0.0011904761904761906, -0.00017361111111111112, 2.2045855379188714e-05, -2.48015873015873e-06,
    2.505210838544172e-07, -2.296443268665491e-08, 1.9270852604185937e-09, -1.4911969277048643e-10,
    1.0706029224547743e-11, 0.0, 0.0)


@njit(cache=True, inline="always")
def _poly_gau_small_dg(x):
    """d/du of (1 - exp(-u))/u, 14 terms, for u = rho^3 < 0.5."""
    return _estrin16(x, _C_GAU_SMALL_DG)
