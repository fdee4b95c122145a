"""Fast summation (FMM) of u and grad u against the direct sum and against FMM3D.

Reference: ``vortexhub.core.vpm.direct.induced_velocity_gradient`` (independent O(N^2) code of
the VPM core). Tolerances: the contract of ``induced_velocity_gradient_fast`` is a relative L2
error <= accuracy in u and <= 5 accuracy in grad u (calibrated at N = 20k on the clouds used
here; at the small N of these tests the errors are lower, since more of the field is near field
and summed exactly).
"""

import numpy as np
import pytest

from vortexhub.core.vpm import kernels
from vortexhub.core.vpm.direct import induced_velocity_gradient as direct
from vortexhub.core.vpm.fast import (
    CROSSOVER_N,
    fmm_settings,
    induced_velocity_fast,
    induced_velocity_gradient_fast,
)
from vortexhub.core.vpm.fast.clouds import wake_cloud

ERF = kernels.GAUSSIAN_ERF


def rel(a, b):
    return np.linalg.norm(a - b) / np.linalg.norm(b)


def cube_cloud(n, seed=1):
    rng = np.random.default_rng(seed)
    x = rng.random((n, 3))
    g = rng.standard_normal((n, 3)) * 1e-4
    s = np.full(n, 1.3 / n ** (1 / 3)) * rng.uniform(0.8, 1.2, n)
    return x, g, s


@pytest.mark.parametrize("n", [600, 3000])
@pytest.mark.parametrize("accuracy", [1e-3, 1e-5])
@pytest.mark.parametrize("cloud", [wake_cloud, cube_cloud])
def test_fast_matches_direct_at_the_particles(n, accuracy, cloud):
    x, g, s = cloud(n)
    u, J = induced_velocity_gradient_fast(x, x, g, s, ERF, accuracy=accuracy, leaf_size=32)
    ud, Jd = direct(x, x, g, s, ERF)
    assert rel(u, ud) <= accuracy
    assert rel(J, Jd) <= 5 * accuracy


def test_far_field_is_exercised_and_error_falls_with_accuracy():
    # a large enough cloud that most pairs are far (M2L), so the test can fail if M2L is wrong
    x, g, s = cube_cloud(4000, seed=3)
    stats = {}
    ud, Jd = direct(x[:500], x, g, s, ERF)
    errs = []
    for acc in (1e-2, 1e-4, 1e-6):
        u, J = induced_velocity_gradient_fast(x, x, g, s, ERF, accuracy=acc, leaf_size=16,
                                              stats=stats)
        assert stats["n_far"] > 0
        errs.append((rel(u[:500], ud), rel(J[:500], Jd)))
    assert errs[0][0] > errs[1][0] > errs[2][0]
    assert errs[2][0] < 1e-6 and errs[2][1] < 5e-6


@pytest.mark.parametrize("pairwise", [False, True])
def test_targets_not_sources(pairwise):
    x, g, s = wake_cloud(2500, seed=4)
    rng = np.random.default_rng(5)
    lo, hi = x.min(0), x.max(0)
    tx = np.concatenate([rng.uniform(lo, hi, (700, 3)), x[:100] + 1e-3, x[100:150]])
    ts = rng.uniform(0.005, 0.02, tx.shape[0]) if pairwise else None
    u, J = induced_velocity_gradient_fast(tx, x, g, s, ERF, target_sigma=ts, accuracy=1e-4,
                                          leaf_size=16)
    ud, Jd = direct(tx, x, g, s, ERF, target_sigma=ts)
    assert rel(u, ud) <= 1e-4
    assert rel(J, Jd) <= 5e-4


def test_strongly_varying_core_sizes():
    # cores from 0.3x to 10x the spacing: the regularisation criterion must keep every pair
    # within k_sigma pair cores in the exact near field
    x, g, _ = cube_cloud(3000, seed=6)
    rng = np.random.default_rng(7)
    s = (1.0 / 3000 ** (1 / 3)) * np.exp(rng.uniform(np.log(0.3), np.log(10.0), 3000))
    for ts in (None, s):
        u, J = induced_velocity_gradient_fast(x, x, g, s, ERF, target_sigma=ts, accuracy=1e-4,
                                              leaf_size=16)
        ud, Jd = direct(x, x, g, s, ERF, target_sigma=ts)
        assert rel(u, ud) <= 1e-4
        assert rel(J, Jd) <= 5e-4


@pytest.mark.parametrize("accuracy", [1e-3, 1e-4])
def test_two_core_sizes_interleaved(accuracy):
    # the engine's wake with p_per_step 4: one particle in five has a 4x larger core. The
    # leaves are ordered by core class and the leaves between KFAR and k_sigma cores apart go
    # through M2L plus a correction row (float32 near field); contract as for one core size
    x, g, s = wake_cloud(6000, seed=8)
    s = s.copy()
    s[::5] *= 4.0
    stats = {}
    u, J = induced_velocity_gradient_fast(x, x, g, s, ERF, accuracy=accuracy, leaf_size=32,
                                          stats=stats)
    assert stats["near_precision"] == "float32" and stats["n_corr_pairs"] > 0
    ud, Jd = direct(x, x, g, s, ERF)
    assert rel(u, ud) <= accuracy
    assert rel(J, Jd) <= 5 * accuracy


@pytest.mark.parametrize("kid", [kernels.SINGULAR, kernels.GAUSSIAN, kernels.WINCKELMANS])
def test_other_kernels(kid):
    x, g, s = wake_cloud(2000, seed=8)
    u, J = induced_velocity_gradient_fast(x, x, g, s, kid, accuracy=1e-4, leaf_size=16)
    ud, Jd = direct(x, x, g, s, kid)
    assert rel(u, ud) <= 1e-4
    assert rel(J, Jd) <= 5e-4


@pytest.mark.parametrize("skip_self", [True, False])
def test_skip_self_and_accumulate(skip_self):
    x, g, s = wake_cloud(1500, seed=9)
    tx = np.concatenate([x[:200], x[:50] + 0.01])  # 200 targets on top of sources
    ud, Jd = direct(tx, x, g, s, ERF, skip_self=skip_self)
    out_u = np.ones((tx.shape[0], 3))
    out_J = np.ones((tx.shape[0], 3, 3))
    u, J = induced_velocity_gradient_fast(tx, x, g, s, ERF, skip_self=skip_self, out_u=out_u,
                                          out_J=out_J, accumulate=True, accuracy=1e-6)
    assert u is out_u and J is out_J
    np.testing.assert_allclose(u - 1.0, ud, rtol=0, atol=1e-6 * np.abs(ud).max())
    np.testing.assert_allclose(J - 1.0, Jd, rtol=0, atol=1e-6 * np.abs(Jd).max())


def test_degenerate_inputs():
    rng = np.random.default_rng(10)
    # N below the leaf size: a single leaf, pure near field
    x = rng.random((7, 3))
    g = rng.standard_normal((7, 3))
    s = np.full(7, 0.2)
    u, J = induced_velocity_gradient_fast(x, x, g, s, ERF, precision="float64")
    ud, Jd = direct(x, x, g, s, ERF)
    np.testing.assert_allclose(u, ud, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(J, Jd, rtol=1e-12, atol=1e-14)
    u, J = induced_velocity_gradient_fast(x, x, g, s, ERF)  # float32 rows (test_vpm_single.py)
    assert rel(u, ud) < 3e-6 and rel(J, Jd) < 3e-6
    # all particles in one tiny cluster (deeper than the Morton resolution) plus a far cloud
    xc = np.concatenate([1e-13 * rng.random((300, 3)), 10.0 + rng.random((300, 3))])
    gc = rng.standard_normal((600, 3))
    sc = np.full(600, 0.05)
    u, J = induced_velocity_gradient_fast(xc, xc, gc, sc, ERF, accuracy=1e-6, leaf_size=16)
    ud, Jd = direct(xc, xc, gc, sc, ERF)
    assert rel(u, ud) < 1e-6 and rel(J, Jd) < 1e-6
    # all particles at exactly one point: zero distance pairs are skipped
    xp = np.zeros((50, 3))
    u, J = induced_velocity_gradient_fast(xp, xp, gc[:50], sc[:50], ERF)
    assert np.all(u == 0.0) and np.all(J == 0.0)
    # no targets, no sources
    u, J = induced_velocity_gradient_fast(np.zeros((0, 3)), x, g, s, ERF)
    assert u.shape == (0, 3) and J.shape == (0, 3, 3)
    u, J = induced_velocity_gradient_fast(x, np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0), ERF)
    assert np.all(u == 0.0) and np.all(J == 0.0)


def test_deterministic():
    x, g, s = wake_cloud(3000, seed=11)
    a = induced_velocity_gradient_fast(x, x, g, s, ERF, accuracy=1e-3, leaf_size=16)
    b = induced_velocity_gradient_fast(x, x, g, s, ERF, accuracy=1e-3, leaf_size=16)
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])


def test_bad_input_is_reported():
    x, g, s = wake_cloud(100)
    with pytest.raises(ValueError, match=r"src_gamma must have shape \(100, 3\)"):
        induced_velocity_gradient_fast(x, x, g[:50], s, ERF)
    with pytest.raises(ValueError, match="src_sigma must be > 0"):
        induced_velocity_gradient_fast(x, x, g, 0.0 * s, ERF)
    with pytest.raises(ValueError, match="accuracy must be a positive number"):
        induced_velocity_gradient_fast(x, x, g, s, ERF, accuracy=0.0)
    with pytest.raises(ValueError, match="kernel_id must be one of"):
        induced_velocity_gradient_fast(x, x, g, s, 7)
    with pytest.raises(ValueError, match="targets_x must be finite"):
        induced_velocity_gradient_fast(np.full((2, 3), np.nan), x, g, s, ERF)


def test_settings_and_crossover():
    assert fmm_settings(1e-3)[0] < fmm_settings(1e-6)[0]
    assert CROSSOVER_N > 100  # the rule that uses it: tests/unit/test_vpm_evaluate.py


def test_velocity_only_wrapper():
    x, g, s = wake_cloud(800, seed=14)
    u = induced_velocity_fast(x, x, g, s, ERF, accuracy=1e-6)
    ud, _ = direct(x, x, g, s, ERF)
    assert rel(u, ud) <= 1e-6


def test_fmm3d_reference_agrees():
    pytest.importorskip("fmm3dpy")
    from fmm3d_reference import induced_velocity_gradient_fmm3d  # benchmarks/ (tests/conftest.py)

    x, g, s = wake_cloud(3000, seed=12)
    ud, Jd = direct(x, x, g, s, ERF)
    ur, Jr = induced_velocity_gradient_fmm3d(x, x, g, s, ERF, eps=1e-6)
    assert rel(ur, ud) < 1e-5 and rel(Jr, Jd) < 1e-5
    uf, Jf = induced_velocity_gradient_fast(x, x, g, s, ERF, accuracy=1e-4)
    assert rel(uf, ur) <= 1e-4 and rel(Jf, Jr) <= 5e-4


@pytest.mark.parametrize("leaf_size", [16, 64])
def test_small_cores_far_field_dominated(leaf_size):
    # cores of 0.3 spacing: little of the field is regularised near field, so this is where the
    # expansion error shows most (the calibration case of fmm._SETTINGS)
    rng = np.random.default_rng(13)
    x = rng.random((3000, 3))
    g = rng.standard_normal((3000, 3))
    s = np.full(3000, 0.3 / 3000 ** (1 / 3))
    ud, Jd = direct(x, x, g, s, ERF)
    for acc in (1e-3, 1e-4):
        u, J = induced_velocity_gradient_fast(x, x, g, s, ERF, accuracy=acc, leaf_size=leaf_size)
        assert rel(u, ud) <= acc
        assert rel(J, Jd) <= 5 * acc
