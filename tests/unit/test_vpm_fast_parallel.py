"""The FMM's parallel stages: the threaded tree traversal, the dealing of cells to the threads
and the float32 M2L.

References: the serial depth-first traversal (``traverse_from`` below the root pair, the
algorithm the threads split), exact equality; the float64 M2L (``precision="float64"``), to the
float32 rounding of its terms (relative ~1e-6: 6e-8 per term, summed over a few hundred terms
per local coefficient; the bound 1e-5 leaves a margin of 10 over the measured 3e-7 to 1e-6).
"""

import numpy as np
import pytest

from vortexhub.core.vpm import kernels
from vortexhub.core.vpm.fast import fmm, induced_velocity_gradient_fast
from vortexhub.core.vpm.fast._dealing import RUN, dealt, n_chunks
from vortexhub.core.vpm.fast._expansion import m2l, m2l_f32, upward
from vortexhub.core.vpm.fast._multiindex import tables
from vortexhub.core.vpm.fast._traverse import THREADED_MIN_CELLS, dual_traverse, traverse_from
from vortexhub.core.vpm.fast._tree import SIGMA_CLASS_RATIO, Octree, _class_order
from vortexhub.core.vpm.fast.clouds import wake_cloud
from vortexhub.core.vpm.fast.fmm import far_precision


def rel(a, b):
    return np.linalg.norm(a - b) / np.linalg.norm(b)


def test_threaded_traversal_gives_the_serial_lists():
    x, _, s = wake_cloud(40_000, seed=3)
    src = Octree(x, s, 12, sigma_classes=True)
    tgt = src.with_sigma(np.zeros(x.shape[0]))
    assert tgt.n_cells + src.n_cells >= THREADED_MIN_CELLS  # the threaded path runs
    args = (tgt.center, tgt.radius, tgt.smax, tgt.child0, tgt.nchild, src.center, src.radius,
            src.smax, src.child0, src.nchild, 0.5, 3.8, 2.5)
    serial = traverse_from(np.zeros((1, 2), np.int64), *args)
    assert all(len(lst) > 0 for lst in serial)
    for threads in (1, 2, 3):
        out = dual_traverse(*args, threads=threads)
        for a, b in zip(out, serial, strict=True):
            assert np.array_equal(a, b)


def test_leaf_class_order_is_the_global_lexsort():
    # reference: one np.lexsort over all points by (leaf, core-size class, position), the rule
    # the parallel per-leaf stable sort replaces; exact equality of the permutations
    x, _, s = wake_cloud(20_000, seed=5)
    tree = Octree(x, s, 40)
    cls = np.floor(np.log(tree.sigma) / np.log(SIGMA_CLASS_RATIO))
    lv = tree.leaves[np.argsort(tree.start[tree.leaves], kind="stable")]
    leaf_of = np.repeat(np.arange(lv.size), tree.count[lv])
    ref = np.lexsort((np.arange(cls.size), cls, leaf_of))
    assert np.unique(cls).size > 2  # several classes, so the order is not trivial
    assert np.array_equal(_class_order(tree.start, tree.count, tree.leaves, cls), ref)


@pytest.mark.parametrize("n", [0, 1, RUN - 1, RUN, 5 * RUN + 3, 3000 * RUN + 1])
def test_dealing_covers_every_cell_once(n):
    nchunk = max(n_chunks(n), 1)
    got = np.concatenate([dealt(ch, nchunk, n) for ch in range(nchunk)])
    assert np.array_equal(np.sort(got), np.arange(n))
    if n > RUN:  # runs of consecutive cells
        first = dealt(0, nchunk, n)
        assert np.array_equal(first[:RUN], np.arange(RUN))


def test_far_precision_rule():
    assert far_precision(1e-3) == "float32" and far_precision(1e-4) == "float32"
    assert far_precision(1e-5) == "float64"
    assert far_precision(1e-3, "float64") == "float64"
    assert far_precision(1e-6, "float32") == "float32"
    with pytest.raises(ValueError, match="precision"):
        far_precision(1e-3, "half")


def _scaled_cloud(scale, n=6000):
    rng = np.random.default_rng(5)
    return (rng.random((n, 3)) * scale, rng.standard_normal((n, 3)) * scale ** 3,
            np.full(n, 0.02 * scale))


@pytest.mark.parametrize("accuracy", [1e-3, 1e-4])
@pytest.mark.parametrize("scale", [1e-6, 1.0, 1e6])
def test_float32_m2l_locals_match_float64(scale, accuracy):
    x, g, s = _scaled_cloud(scale)
    plan = fmm._Plan(x, x, s, None, kernels.SINGULAR, accuracy, 16)
    src, tgt = plan.stree, plan.ttree
    tab = tables(plan.p)
    nt = tab["nt"]
    mpole = upward(src.x, np.ascontiguousarray(g[src.order]), src.start, src.count, src.child0,
                   src.nchild, src.center, src.leaves, src.level_start, tab["mono"], tab["sh_i"],
                   tab["sh_c"], nt)
    local64 = np.zeros((tgt.n_cells, nt, 3))
    local32 = np.zeros_like(local64)
    common = (plan.far_ptr, plan.far_src, tab["rec"], tab["deg"], tab["m2l_i"])
    m2l(tgt.center, src.center, mpole, local64, *common, tab["m2l_c"], tab["m2l_kptr"], nt)
    m2l_f32(tgt.center, src.center, mpole, local32, *common, tab["m2l_c32"],
            tab["m2l_kptr"], nt)
    assert plan.n_far > 10 * x.shape[0]
    for degree in range(plan.p + 1):
        sel = tab["deg"] == degree
        assert 0.0 < rel(local32[:, sel], local64[:, sel]) < 1e-5


@pytest.mark.parametrize("scale", [1e-6, 1.0, 1e6])
def test_float32_m2l_matches_float64_in_any_units(scale):
    """Singular kernel (its near field stays float64 in ``auto``), so the difference between
    ``auto`` and ``float64`` is the M2L's alone; the cloud scaled to micrometres and to
    thousands of kilometres (unscaled float32 terms D^m(1/R) ~ R^-7 would overflow or flush
    there) gives the same relative agreement."""
    x, g, s = _scaled_cloud(scale)
    n = x.shape[0]
    st32, st64 = {}, {}
    u32, j32 = induced_velocity_gradient_fast(x, x, g, s, kernels.SINGULAR, accuracy=1e-3,
                                              leaf_size=16, stats=st32)
    u64, j64 = induced_velocity_gradient_fast(x, x, g, s, kernels.SINGULAR, accuracy=1e-3,
                                              leaf_size=16, precision="float64", stats=st64)
    assert st32["far_precision"] == "float32" and st64["far_precision"] == "float64"
    assert st32["near_precision"] == "float64" and st32["n_far"] > 10 * n
    assert np.all(np.isfinite(u32)) and np.all(np.isfinite(j32))
    assert rel(u32, u64) < 1e-5
    assert rel(j32, j64) < 1e-5
    assert rel(u32, u64) > 0.0  # the float32 M2L did run
