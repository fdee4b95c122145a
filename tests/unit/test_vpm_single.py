"""float32 pair loops (core/vpm/_single.py): kernel accuracy, vectorisation, direct and FMM rows.

References: the float64 kernels and the float64 direct sum of ``vortexhub.core.vpm.direct``
(themselves checked against math/scipy in test_vpm_kernels.py). Tolerances: the float32 fits
are made to a few float32 ulps (2^-24 = 6e-8): 1e-6 in G and 3e-6 in H bound the measured
5.3e-7 and 1.3e-6 (H loses a factor ~3 to cancellation just above ρ² = 2). A row sum of float32
terms then keeps ~1e-6 relative (measured 3e-7 to 9e-7): the tests allow 3e-6. The singular
kernel's close pairs (1/r³ unbounded) lose more (measured 1e-5); allowed 1e-4.
"""

import math

import numpy as np
import pytest
from llvmlite import binding
from numba import njit

from vortexhub.core.vpm import _single
from vortexhub.core.vpm.direct import induced_velocity, induced_velocity_gradient
from vortexhub.core.vpm.fast import fmm, induced_velocity_gradient_fast
from vortexhub.core.vpm.fast._nearfield import _erf_fh
from vortexhub.core.vpm.fast.clouds import wake_cloud
from vortexhub.core.vpm.kernels import GAUSSIAN_ERF, SINGULAR, WINCKELMANS

F32 = np.float32


def rel(a, b):
    return np.linalg.norm(a - b) / np.linalg.norm(b)


@njit(cache=True, fastmath=True)
def _gh32(r2):
    g = np.empty_like(r2)
    h = np.empty_like(r2)
    for i in range(r2.size):
        g[i], h[i] = _single.erf_gh_f32(r2[i])
    return g, h


@njit(cache=True)
def _gh64(r2):
    g = np.empty(r2.size)
    h = np.empty(r2.size)
    for i in range(r2.size):
        g[i], h[i] = _erf_fh(np.float64(r2[i]), 1.0, 1.0)
    return g, h


@njit(cache=True, fastmath=True)
def _exp32(x):
    out = np.empty_like(x)
    for i in range(x.size):
        out[i] = _single.exp_f32(x[i])
    return out


def test_kernel_fits_are_float32_accurate():
    r2 = np.concatenate([np.linspace(0.0, 2.0, 4001)[1:],
                         np.linspace(2.0, 80.0, 40001)]).astype(F32)
    g, h = _gh32(r2)
    g_ref, h_ref = _gh64(r2)
    assert np.max(np.abs(g / g_ref - 1.0)) < 1e-6
    assert np.max(np.abs(h / h_ref - 1.0)) < 3e-6
    for lo, tol in ((-30.0, 2e-7), (-87.0, 4e-7)):
        x = np.linspace(lo, 0.0, 50001).astype(F32)
        assert np.max(np.abs(_exp32(x) / np.exp(x.astype(np.float64)) - 1.0)) < tol


@njit(cache=True, fastmath=True)
def _dgh32(r2):
    g = np.empty_like(r2)
    h = np.empty_like(r2)
    for i in range(r2.size):
        g[i], h[i] = _single.erf_dgh_f32(r2[i])
    return g, h


def test_correction_kernel_is_float32_accurate():
    # regularised minus singular (G - rho^-3, H + 3 rho^-5) against float64 math.erfc (no
    # cancellation: 1 - g = erfc(rho/sqrt2) + sqrt(2/pi) rho exp(-rho^2/2)); used for rho^2 >= 2
    r2 = np.linspace(2.0, 6.5 ** 2, 20001)[:-1].astype(F32)
    g, h = _dgh32(r2)
    rho = np.sqrt(r2.astype(np.float64))
    e = np.exp(-0.5 * rho * rho)
    w = np.array([math.erfc(v / math.sqrt(2.0)) for v in rho]) + math.sqrt(2 / math.pi) * rho * e
    g_ref = -w / rho ** 3
    h_ref = (math.sqrt(2 / math.pi) * rho ** 3 * e + 3.0 * w) / rho ** 5
    assert np.max(np.abs(g / g_ref - 1.0)) < 2e-6
    assert np.max(np.abs(h / h_ref - 1.0)) < 2e-6
    g, h = _dgh32(np.array([6.5 ** 2, 50.0, 1e4], F32))  # set to zero beyond rho = 6.5
    assert np.all(g == 0.0) and np.all(h == 0.0)


@pytest.mark.parametrize("name", ["row_erf_f32", "row_u_f32"])
def test_float32_row_is_vectorised(name):
    # the point of the float32 path: 8-wide packed-single AVX2 code (a float64 constant left in
    # the chain, or a non-inlined call, falls back to scalar 'ss' code and is slower than
    # float64; docs/theory_fast.md)
    if "+avx2" not in binding.get_host_cpu_features().flatten():
        pytest.skip("host has no AVX2")
    # a fresh, uncached compile: a function loaded from numba's disk cache has no assembly text
    row = njit(fastmath=True, error_model="numpy")(getattr(_single, name).py_func)
    x = np.zeros(64, F32)
    last = (_single.row_scratch(),) if name == "row_erf_f32" else ()
    row(F32(0), F32(0), F32(0), F32(0), F32(0.5), x, x, x, x, x, x, x + 1, x + 1, x + 1, 0, 64,
        True, False, *last)
    asm = "\n".join(row.inspect_asm().values())
    packed = [ln for ln in asm.splitlines() if "vfmadd" in ln and "ps" in ln and "ymm" in ln]
    assert len(packed) > 20


def cloud(n, offset, seed=0):
    # far from the origin: a float32 difference of absolute positions would lose ~1e-4 here,
    # so the offsets-from-a-nearby-centre design is what the tolerance checks
    x, g, s = wake_cloud(n, seed=seed)
    return x + offset, g, s


@pytest.mark.parametrize("pairwise", [False, True])
@pytest.mark.parametrize("skip_self", [True, False])
def test_direct_float32_matches_float64(pairwise, skip_self):
    x, g, s = cloud(1500, 50.0)
    ts = s * 1.1 if pairwise else None
    u, J = induced_velocity_gradient(x, x, g, s, GAUSSIAN_ERF, target_sigma=ts,
                                     skip_self=skip_self)
    u3, J3 = induced_velocity_gradient(x, x, g, s, GAUSSIAN_ERF, target_sigma=ts,
                                       skip_self=skip_self, precision="float32")
    assert rel(u3, u) < 3e-6 and rel(J3, J) < 3e-6
    t = x[::7] + 1e-3
    u = induced_velocity(t, x, g, s, GAUSSIAN_ERF, target_sigma=None if ts is None else ts[::7])
    u3 = induced_velocity(t, x, g, s, GAUSSIAN_ERF, precision="float32",
                          target_sigma=None if ts is None else ts[::7])
    assert rel(u3, u) < 3e-6


def test_direct_float32_singular_and_accumulate():
    x, g, s = cloud(800, -20.0, seed=3)
    u, J = induced_velocity_gradient(x, x, g, s, SINGULAR)
    u3 = np.ones((800, 3))
    J3 = np.ones((800, 3, 3))
    induced_velocity_gradient(x, x, g, s, SINGULAR, out_u=u3, out_J=J3, accumulate=True,
                              precision="float32")
    assert rel(u3 - 1.0, u) < 1e-4 and rel(J3 - 1.0, J) < 1e-4
    # the velocity-only rows (probes): the same tolerance, and accumulate adds
    t = x[::5] + 1e-3
    u = induced_velocity(t, x, g, s, SINGULAR)
    u3 = np.ones_like(u)
    induced_velocity(t, x, g, s, SINGULAR, out_u=u3, accumulate=True, precision="float32")
    assert rel(u3 - 1.0, u) < 1e-4


@pytest.mark.parametrize("pairwise", [False, True])
def test_fmm_float32_near_field_matches_float64(pairwise, monkeypatch):
    # the same near/far split in both (the float32 path's correction lists off: they change
    # the split where the cores spread, test_vpm_fast.py checks them against the direct sum),
    # so that the difference is the float32 rounding alone
    monkeypatch.setattr(fmm, "KFAR", 1e9)
    x, g, s = cloud(4000, 30.0, seed=1)
    ts = s if pairwise else None
    stats = {}
    u, J = induced_velocity_gradient_fast(x, x, g, s, GAUSSIAN_ERF, target_sigma=ts,
                                          accuracy=1e-3, leaf_size=32, precision="float64")
    u3, J3 = induced_velocity_gradient_fast(x, x, g, s, GAUSSIAN_ERF, target_sigma=ts,
                                            accuracy=1e-3, leaf_size=32, stats=stats)
    assert stats["near_precision"] == "float32"  # auto at accuracy 1e-3
    assert 0.0 < rel(u3, u) < 3e-6 and rel(J3, J) < 3e-6


def test_float32_is_only_for_erf_and_singular():
    x, g, s = cloud(50, 0.0)
    with pytest.raises(ValueError, match="float32"):
        induced_velocity_gradient(x, x, g, s, WINCKELMANS, precision="float32")
    with pytest.raises(ValueError, match="float32"):
        induced_velocity_gradient_fast(x, x, g, s, WINCKELMANS, precision="float32")
    with pytest.raises(ValueError, match="precision"):
        induced_velocity_gradient(x, x, g, s, GAUSSIAN_ERF, precision="half")
    # cores so small that h ~ 1/σ⁵ overflows float32: auto falls back, an explicit ask fails
    with pytest.raises(ValueError, match="core sizes"):
        induced_velocity_gradient(x, x, g, s * 1e-5, GAUSSIAN_ERF, precision="float32")
    with pytest.raises(ValueError, match="core sizes"):
        induced_velocity_gradient_fast(x, x, g, s * 1e-5, GAUSSIAN_ERF, precision="float32")
    stats = {}
    induced_velocity_gradient_fast(x, x, g, s * 1e-5, GAUSSIAN_ERF, accuracy=1e-3, stats=stats)
    assert stats["near_precision"] == "float64"
    induced_velocity_gradient_fast(x, x, g, s, WINCKELMANS, accuracy=1e-3, stats=stats)
    assert stats["near_precision"] == "float64"
    induced_velocity_gradient_fast(x, x, g, s, GAUSSIAN_ERF, accuracy=1e-6, stats=stats)
    assert stats["near_precision"] == "float64"
