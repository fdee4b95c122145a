"""Fast multipole evaluation of the velocity and velocity gradient of vortex particles.

Algorithm (see docs/theory_fast.md):

1. Octrees over the sources and the targets (Morton sort, adaptive, ``leaf_size`` points).
2. Dual-tree traversal with two acceptance criteria (convergence ``theta`` and the
   regularisation distance ``k_sigma * sigma_max``) -> far pairs (M2L) and near pairs (P2P).
3. Far field: Cartesian Taylor FMM of order ``p`` of the three Laplace potentials
   phi_c = sum Gamma_c / r (P2M, M2M upward; M2L per target cell; L2L downward; L2P).
   u = curl(phi) / 4 pi, J = grad(u). Singular kernel, exact beyond k_sigma cores.
4. Near field: the exact regularised kernel between the particles of neighbouring leaves.

Every numba stage runs in parallel over cells (``prange``); no stage writes to a cell or a target
owned by another iteration, so there are no races and the result is deterministic.
"""

import math
import time

import numpy as np

from vortexhub.core.vpm import kernels
from vortexhub.core.vpm._single import F32_KERNELS, F32_MIN_SIGMA
from vortexhub.core.vpm.fast._expansion import downward, m2l, m2l_f32, upward
from vortexhub.core.vpm.fast._l2p import l2p_all
from vortexhub.core.vpm.fast._multiindex import tables
from vortexhub.core.vpm.fast._nearfield import p2p, source_blocks
from vortexhub.core.vpm.fast._traverse import dual_traverse, to_csr
from vortexhub.core.vpm.fast._tree import Octree
from vortexhub.core.vpm.inputs import checked

# accuracy -> (expansion order p, opening criterion theta), calibrated on the hardest case met:
# uniform random particles and strengths in a cube with small cores (sigma = 0.3 spacing, so
# that most of the field is far field), N = 10k, leaf size 32: relative L2 error <= accuracy in
# u and <= 5 accuracy in grad u with a margin of 2.5 (smaller N and leaves come out worse).
# Wake-like clouds (sigma ~ spacing) come out 3-10x better.
_SETTINGS = (
    (1e-2, 4, 0.5),
    (1e-3, 6, 0.5),
    (1e-4, 7, 0.4),
    (1e-5, 9, 0.4),
    (1e-6, 11, 0.35),
    (1e-7, 12, 0.3),
)
# leaf size: the fastest with the float32 near field on the wake cloud at accuracy 1e-3 (at 1M;
# as fast as 64 at 100k and 300k); the timings are in docs/theory_fast.md
LEAF_SIZE = 96
# float32 near-field rows add a relative L2 error of ~1e-6 (measured, docs/theory_fast.md):
# used automatically from this accuracy up, where they cost at most 1 % of the error budget.
F32_MIN_ACCURACY = 1e-4
BLOCK_SIZE = 16
# near-field cutoff: pairs are summed with the regularised kernel up to the distance k_sigma
# where the kernel's relative deviation from the singular one falls below KSIG_TOL * accuracy
# (at most KSIG_TOL_MAX). Measured at accuracy 1e-3, N = 20k (docs/theory_fast.md): the
# added relative L2 error is ~0.008 KSIG_TOL * accuracy in u and in grad u (uniform cloud with
# sigma = 2.5 spacing, the case with the most pairs beyond k_sigma); 10 adds < 0.1 accuracy.
# Measured for the Gaussian kernels (exponential tail) only; the Winckelmans kernel's
# algebraic tail (1 - g ~ 1.875 / rho^4) keeps the strict cutoff KSIG_TOL_ALGEBRAIC.
KSIG_TOL = 10.0
KSIG_TOL_MAX = 0.1
KSIG_TOL_ALGEBRAIC = 1.0
# float32 Gaussian-erf near field with core sizes spread over more than the tree's
# SIGMA_CLASS_RATIO (so the cells' sigma_max, set by the largest cores, puts most near pairs
# far beyond the regularisation distance of the smaller ones): leaves that pass the convergence
# criterion and are at least KFAR pair cores apart (but not k_sigma) are far (M2L) plus a
# correction row (regularised minus singular kernel, for the pairs within k_sigma cores;
# ``_traverse``). At rho = 2.5 the singular field is 1.11x the regularised one in u and 1.4x in
# the gradient term, which bounds how much the M2L error of such a pair of leaves can grow.
# With uniform cores it is not used: the leaf-level M2L it adds cost more than it saved there
# (measured, docs/theory_fast.md).
KFAR = 2.5


def far_precision(accuracy, precision="auto"):
    """``"float32"`` or ``"float64"``: the arithmetic of the M2L (``_expansion.m2l_f32``).

    ``"auto"`` takes float32 when ``accuracy >= F32_MIN_ACCURACY``, as the near field does:
    its terms are scaled per target cell to O(1), so it adds a relative error ~1e-6 (measured,
    docs/theory_fast.md) for any kernel and units. The multipoles, locals and L2P stay float64.
    ``"float32"``/``"float64"`` are taken as asked.
    """
    if precision not in ("auto", "float32", "float64"):
        raise ValueError(f"precision must be 'auto', 'float32' or 'float64', got {precision!r}")
    if precision == "auto":
        return "float32" if float(accuracy) >= F32_MIN_ACCURACY else "float64"
    return precision


def near_precision(kernel_id, accuracy, precision="auto", min_sigma=1.0):
    """``"float32"`` or ``"float64"``: the arithmetic of the near-field rows.

    ``"auto"`` takes float32 for the Gaussian-erf kernel when ``accuracy >= F32_MIN_ACCURACY``,
    float64 otherwise. The singular kernel has float32 rows too, used only when asked for (its
    close pairs, 1/r³ unbounded, lose ~1e-5 in float32); ``"float32"`` asked for another kernel
    is an error. Gaussian-erf cores below ``_single.F32_MIN_SIGMA`` [m] (h ~ 1/σ⁵ would
    overflow float32) make ``auto`` take float64 and ``"float32"`` an error.
    """
    if precision not in ("auto", "float32", "float64"):
        raise ValueError(f"precision must be 'auto', 'float32' or 'float64', got {precision!r}")
    has_f32 = kernel_id in F32_KERNELS
    small = kernel_id != kernels.SINGULAR and float(min_sigma) < F32_MIN_SIGMA
    if precision == "float32" and small:
        raise ValueError(f"precision 'float32' needs core sizes >= {F32_MIN_SIGMA:g} m (1/σ⁵ "
                         f"overflows float32 below), got min sigma {float(min_sigma):g} m")
    if precision == "float32" and not has_f32:
        raise ValueError("float32 rows exist for the gaussian_erf and singular kernels only, "
                         f"not for kernel id {kernel_id}")
    if precision == "auto":
        auto32 = (kernel_id == kernels.GAUSSIAN_ERF and float(accuracy) >= F32_MIN_ACCURACY
                  and not small)
        return "float32" if auto32 else "float64"
    return precision


def fmm_settings(accuracy):
    """Expansion order and opening criterion for a relative accuracy (first row >= it tighter)."""
    acc = float(accuracy)
    if not (acc > 0.0 and math.isfinite(acc)):
        raise ValueError(f"accuracy must be a positive number, got {accuracy!r}")
    for a, p, theta in _SETTINGS:
        if acc >= a:
            return p, theta
    return _SETTINGS[-1][1], _SETTINGS[-1][2]


def far_cutoff(kernel_id, tol):
    """Distance k [core sizes] beyond which the kernel is singular to within ``tol``.

    Smallest k on a 0.01 grid (up to 1000) with |1 - g(rho)| <= tol and rho |g'(rho)| / 3 <= tol
    (the relative deviation of the velocity and of the gradient term) for all rho >= k.
    """
    if kernel_id == kernels.SINGULAR:
        return 0.0
    rho = np.arange(0.01, 1000.0, 0.01)
    dev = np.empty_like(rho)
    for i, r in enumerate(rho):
        g, dg = kernels.g_dg(kernel_id, float(r))
        dev[i] = max(abs(1.0 - g), r * abs(dg) / 3.0)
    bad = np.nonzero(dev > tol)[0]
    return float(rho[bad[-1] + 1]) if bad.size else 0.01


_CUTOFF_CACHE = {}


def _cutoff(kernel_id, tol):
    key = (int(kernel_id), float(tol))
    if key not in _CUTOFF_CACHE:
        _CUTOFF_CACHE[key] = far_cutoff(*key)
    return _CUTOFF_CACHE[key]


class _Plan:
    """Trees and interaction lists for one (targets, sources) configuration."""

    def __init__(self, tx, sx, ssig, tsig, kernel_id, accuracy, leaf_size, kfar=None):
        self.p, self.theta = fmm_settings(accuracy)
        ktol = KSIG_TOL if kernel_id in (kernels.GAUSSIAN, kernels.GAUSSIAN_ERF) \
            else KSIG_TOL_ALGEBRAIC
        self.ksig = _cutoff(kernel_id, min(ktol * float(accuracy), KSIG_TOL_MAX))
        self.stree = Octree(sx, ssig, leaf_size, sigma_classes=True)
        same_points = tx is sx or (tx.shape == sx.shape and np.array_equal(tx, sx))
        if same_points and tsig is None:
            self.ttree = self.stree.with_sigma(np.zeros(sx.shape[0]))
        elif same_points:
            self.ttree = self.stree.with_sigma(tsig)
        else:
            self.ttree = Octree(tx, np.zeros(tx.shape[0]) if tsig is None else tsig, leaf_size)
        t, s = self.ttree, self.stree
        if kfar is None or not self.stree.classes:
            kfar = self.ksig
        self.kfar = min(float(kfar), self.ksig)
        far, near, corr = dual_traverse(t.center, t.radius, t.smax, t.child0, t.nchild,
                                        s.center, s.radius, s.smax, s.child0, s.nchild,
                                        self.theta, self.ksig, self.kfar)
        cb = corr[:, 1]
        self.n_corr_pairs = int(np.sum(t.count[corr[:, 0]] * s.count[cb]))
        self.n_far = far.shape[0]
        nb = np.where(near[:, 1] < 0, -near[:, 1] - 1, near[:, 1])
        pairs = t.count[near[:, 0]] * s.count[nb]
        self.n_near_pairs = int(np.sum(pairs))
        self.n_near_singular = int(np.sum(pairs[near[:, 1] < 0]))
        self.far_ptr, self.far_src = to_csr(far, t.n_cells)
        self.near_ptr, self.near_src = to_csr(near, t.n_cells)
        self.corr_ptr, self.corr_src = to_csr(corr, t.n_cells)


def induced_velocity_gradient_fast(targets_x, src_x, src_gamma, src_sigma, kernel_id,
                                   target_sigma=None, out_u=None, out_J=None, skip_self=True,
                                   accumulate=False, accuracy=1e-4, leaf_size=LEAF_SIZE,
                                   block_size=BLOCK_SIZE, precision="auto", stats=None):
    """Velocity and velocity gradient induced by particles at targets (FMM, O(N + M)).

    Same contract as ``vortexhub.core.vpm.direct.induced_velocity_gradient``; the result agrees
    with the direct sum to about ``accuracy`` in relative L2 norm (u and J).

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
        Zero-distance pairs contribute nothing (True) or their regular r -> 0 limit (False).
    accuracy : float
        Target relative error [1]; sets the expansion order, the opening angle and the
        near-field distance (pairs closer than the distance where the kernel differs from the
        singular one by ``KSIG_TOL`` accuracy, at most ``KSIG_TOL_MAX``, are summed with the
        regularised kernel).
    leaf_size : int
        Largest number of particles in a leaf [1].
    block_size : int
        Near-field sources are sorted in blocks of this many; the blocks beyond the
        regularisation distance of a target use the (cheaper) singular kernel [1].
    precision : {"auto", "float32", "float64"}
        Arithmetic of the near-field rows (:func:`near_precision`) and of the M2L
        (:func:`far_precision`).
    stats : dict or None
        If given, filled with counts of the tree and of the interactions.

    Returns
    -------
    u : (M, 3) array [m/s]
    J : (M, 3, 3) array [1/s], J[i, a, b] = ∂u_a/∂x_b.
    """
    tx, sx, gam, ssig, tsig, kid, out_u, out_J = checked(
        targets_x, src_x, src_gamma, src_sigma, kernel_id, target_sigma, out_u, out_J, True)
    min_sigma = min(ssig.min(initial=np.inf), np.inf if tsig is None else tsig.min(initial=np.inf))
    near_prec = near_precision(kid, accuracy, precision, min_sigma)
    m, n = tx.shape[0], sx.shape[0]
    if not accumulate:
        out_u[...] = 0.0
        out_J[...] = 0.0
    if m == 0 or n == 0:
        return out_u, out_J
    if not int(leaf_size) >= 1:
        raise ValueError(f"leaf_size must be >= 1, got {leaf_size!r}")

    clock = [time.perf_counter()]

    def lap(name):
        clock.append(time.perf_counter())
        if stats is not None:
            stats["t_" + name] = clock[-1] - clock[-2]

    single = near_prec == "float32"
    far_single = far_precision(accuracy, precision) == "float32"
    kfar = KFAR if single and kid == kernels.GAUSSIAN_ERF else None
    plan = _Plan(tx, sx, ssig, tsig, kid, accuracy, int(leaf_size), kfar)
    lap("plan")
    s, t = plan.stree, plan.ttree
    tab = tables(plan.p)
    nt = tab["nt"]
    gs = np.ascontiguousarray(gam[s.order])
    mpole = upward(s.x, gs, s.start, s.count, s.child0, s.nchild, s.center, s.leaves,
                   s.level_start, tab["mono"], tab["sh_i"], tab["sh_c"], nt)
    lap("upward")
    local = np.zeros((t.n_cells, nt, 3))
    if far_single:
        m2l_f32(t.center, s.center, mpole, local, plan.far_ptr, plan.far_src, tab["rec"],
                tab["deg"], tab["m2l_i"], tab["m2l_c32"], tab["m2l_kptr"], nt)
    else:
        m2l(t.center, s.center, mpole, local, plan.far_ptr, plan.far_src, tab["rec"],
            tab["deg"], tab["m2l_i"], tab["m2l_c"], tab["m2l_kptr"], nt)
    lap("m2l")
    del mpole
    downward(local, t.parent, t.center, t.level_start, tab["mono"], tab["sh_i"], tab["sh_c"], nt)
    u_s = np.zeros((m, 3))
    j_s = np.zeros((m, 9))
    l2p_all(local, t.x, t.leaves, t.start, t.count, t.center, tab["mono"], tab["gr_i"],
            tab["gr_c"], tab["he_i"], tab["he_c"], nt, u_s, j_s)
    lap("down_l2p")
    del local
    if tsig is None:
        ts2 = np.zeros(m)
        alpha, beta = 0.0, 1.0
    else:
        ts2 = t.sigma * t.sigma
        alpha, beta = 0.5, 0.5
    blocks = source_blocks(s.x, s.sigma, s.start, s.count, s.nchild, block_size)
    cols = (np.ascontiguousarray(s.x[:, 0]), np.ascontiguousarray(s.x[:, 1]),
            np.ascontiguousarray(s.x[:, 2]), np.ascontiguousarray(gs[:, 0]),
            np.ascontiguousarray(gs[:, 1]), np.ascontiguousarray(gs[:, 2]), s.sigma * s.sigma,
            1.0 / s.sigma, 1.0 / (s.sigma * s.sigma))
    p2p(kid, t.x, ts2, *cols, alpha, beta, t.leaves, t.start, t.count, t.center, s.start,
        s.count, plan.near_ptr, plan.near_src, plan.corr_ptr, plan.corr_src, bool(skip_self),
        plan.ksig, blocks, single, u_s, j_s)
    lap("p2p")
    out_u[t.order] += u_s
    out_J[t.order] += j_s.reshape(m, 3, 3)
    if stats is not None:
        stats.update(p=plan.p, theta=plan.theta, k_sigma=plan.ksig, n_src_cells=s.n_cells,
                     n_tgt_cells=t.n_cells, n_far=plan.n_far, n_near_pairs=plan.n_near_pairs,
                     n_near_singular=plan.n_near_singular, n_corr_pairs=plan.n_corr_pairs,
                     k_far=plan.kfar, near_precision=near_prec,
                     far_precision="float32" if far_single else "float64")
    return out_u, out_J


def induced_velocity_fast(targets_x, src_x, src_gamma, src_sigma, kernel_id, target_sigma=None,
                          out_u=None, skip_self=True, accumulate=False, accuracy=1e-4):
    """Velocity u (M, 3) [m/s] only; see ``induced_velocity_gradient_fast`` (same rules)."""
    u, _ = induced_velocity_gradient_fast(targets_x, src_x, src_gamma, src_sigma, kernel_id,
                                          target_sigma=target_sigma, out_u=out_u,
                                          skip_self=skip_self, accumulate=accumulate,
                                          accuracy=accuracy)
    return u
