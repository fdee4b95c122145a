"""Adaptive octree over Morton-sorted points, stored as flat arrays in breadth-first order.

Cells are created breadth first, so the cells of one level are contiguous (``level_start``) and
the children of a cell are contiguous (``child0``, ``nchild``). A cell holds the sorted points
``start .. start + count``. Geometry per cell: centre of the tight bounding box of its points,
radius (an upper bound of the distance of its points from the centre) and the largest core
size ``sigma_max`` of its points.
"""

import numpy as np
from numba import njit, prange

MAX_LEVEL = 21  # 21 bits per axis in a 63-bit Morton key
# core-size classes within a leaf (``Octree(..., sigma_classes=True)``): bins of this ratio
SIGMA_CLASS_RATIO = 2.0 ** 0.5


@njit(cache=True, inline="always")
def _spread(v):
    v &= 0x1FFFFF
    v = (v | (v << 32)) & 0x1F00000000FFFF
    v = (v | (v << 16)) & 0x1F0000FF0000FF
    v = (v | (v << 8)) & 0x100F00F00F00F00F
    v = (v | (v << 4)) & 0x10C30C30C30C30C3
    v = (v | (v << 2)) & 0x1249249249249249
    return v


def morton_keys(x):
    """Morton keys (int64, 21 bits per axis) of points ``x`` (n, 3) in their bounding cube."""
    return _morton_keys(x, x.min(axis=0), x.max(axis=0))


@njit(cache=True, parallel=True)
def _morton_keys(x, lo, hi):
    n = x.shape[0]
    ext = max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2])
    if ext <= 0.0:
        ext = 1.0
    scale = (2.0**MAX_LEVEL) * (1.0 - 1e-12) / ext
    keys = np.empty(n, np.int64)
    top = (1 << MAX_LEVEL) - 1
    for i in prange(n):
        ix = min(max(np.int64((x[i, 0] - lo[0]) * scale), 0), top)
        iy = min(max(np.int64((x[i, 1] - lo[1]) * scale), 0), top)
        iz = min(max(np.int64((x[i, 2] - lo[2]) * scale), 0), top)
        keys[i] = _spread(ix) | (_spread(iy) << 1) | (_spread(iz) << 2)
    return keys


@njit(cache=True)
def _grow(a, n):
    b = np.empty(max(2 * a.shape[0], n), a.dtype)
    b[: a.shape[0]] = a
    return b


@njit(cache=True)
def build_cells(keys_sorted, leaf_size):
    """Split the sorted key range into octree cells (breadth first).

    Returns ``start, count, level, child0, nchild, parent`` (int64 arrays, one entry per cell).
    """
    n = keys_sorted.shape[0]
    cap = max(64, 4 * (n // max(leaf_size, 1)) + 64)
    start = np.empty(cap, np.int64)
    count = np.empty(cap, np.int64)
    level = np.empty(cap, np.int64)
    child0 = np.empty(cap, np.int64)
    nchild = np.empty(cap, np.int64)
    parent = np.empty(cap, np.int64)
    start[0] = 0
    count[0] = n
    level[0] = 0
    parent[0] = -1
    ncell = 1
    c = 0
    while c < ncell:
        s = start[c]
        e = s + count[c]
        lev = level[c]
        child0[c] = -1
        nchild[c] = 0
        if count[c] > leaf_size and lev < MAX_LEVEL:
            shift = 3 * (MAX_LEVEL - 1 - lev)
            if ncell + 8 > start.shape[0]:
                start = _grow(start, ncell + 8)
                count = _grow(count, ncell + 8)
                level = _grow(level, ncell + 8)
                child0 = _grow(child0, ncell + 8)
                nchild = _grow(nchild, ncell + 8)
                parent = _grow(parent, ncell + 8)
            base = (keys_sorted[s] >> (shift + 3)) << (shift + 3)
            lo = s
            child0[c] = ncell
            for d in range(8):
                if d < 7:
                    hi = s + np.searchsorted(keys_sorted[s:e], base + ((d + 1) << shift))
                else:
                    hi = e
                if hi > lo:
                    start[ncell] = lo
                    count[ncell] = hi - lo
                    level[ncell] = lev + 1
                    parent[ncell] = c
                    ncell += 1
                    nchild[c] += 1
                lo = hi
        c += 1
    return (start[:ncell].copy(), count[:ncell].copy(), level[:ncell].copy(),
            child0[:ncell].copy(), nchild[:ncell].copy(), parent[:ncell].copy())


@njit(cache=True)
def cell_geometry(x, sigma, start, count, child0, nchild):
    """Centre, radius and largest core of every cell (x, sigma already in sorted order)."""
    nc = start.shape[0]
    center = np.empty((nc, 3))
    radius = np.empty(nc)
    smax = np.empty(nc)
    lo = np.empty((nc, 3))
    hi = np.empty((nc, 3))
    for c in range(nc - 1, -1, -1):
        if nchild[c] == 0:
            s = start[c]
            e = s + count[c]
            sm = 0.0
            for a in range(3):
                lo[c, a] = np.inf
                hi[c, a] = -np.inf
            for i in range(s, e):
                for a in range(3):
                    lo[c, a] = min(lo[c, a], x[i, a])
                    hi[c, a] = max(hi[c, a], x[i, a])
                sm = max(sm, sigma[i])
            for a in range(3):
                center[c, a] = 0.5 * (lo[c, a] + hi[c, a])
            r2 = 0.0
            for i in range(s, e):
                d2 = 0.0
                for a in range(3):
                    d2 += (x[i, a] - center[c, a]) ** 2
                r2 = max(r2, d2)
            radius[c] = np.sqrt(r2)
            smax[c] = sm
        else:
            sm = 0.0
            for a in range(3):
                lo[c, a] = np.inf
                hi[c, a] = -np.inf
            for k in range(child0[c], child0[c] + nchild[c]):
                for a in range(3):
                    lo[c, a] = min(lo[c, a], lo[k, a])
                    hi[c, a] = max(hi[c, a], hi[k, a])
                sm = max(sm, smax[k])
            half2 = 0.0
            for a in range(3):
                center[c, a] = 0.5 * (lo[c, a] + hi[c, a])
                half2 += (0.5 * (hi[c, a] - lo[c, a])) ** 2
            rb = 0.0
            for k in range(child0[c], child0[c] + nchild[c]):
                d2 = 0.0
                for a in range(3):
                    d2 += (center[k, a] - center[c, a]) ** 2
                rb = max(rb, np.sqrt(d2) + radius[k])
            radius[c] = min(np.sqrt(half2), rb)
            smax[c] = sm
    return center, radius, smax


@njit(cache=True, parallel=True)
def _sorted_points(keys, x, sigma, order):
    """``keys`` (int64), ``x`` (n, 3) and ``sigma`` in the sorted ``order``, gathered in
    parallel (the numpy fancy indexing took 0.09 s at 1M)."""
    n = order.shape[0]
    ks = np.empty(n, np.int64)
    xs = np.empty((n, 3))
    ss = np.empty(n)
    for i in prange(n):
        k = order[i]
        ks[i] = keys[k]
        xs[i, 0] = x[k, 0]
        xs[i, 1] = x[k, 1]
        xs[i, 2] = x[k, 2]
        ss[i] = sigma[k]
    return ks, xs, ss


@njit(cache=True, parallel=True)
def _class_order(start, count, leaves, cls):
    """Permutation of the sorted points that orders those of every leaf by ``cls``, stably
    (the leaves' point ranges tile the points). A stable sort per leaf, in parallel: one
    ``np.lexsort`` over all points (leaf, class, index) took 0.2 s at 1M."""
    perm = np.arange(cls.shape[0])
    for li in prange(leaves.shape[0]):
        s = start[leaves[li]]
        e = s + count[leaves[li]]
        o = np.argsort(cls[s:e], kind="mergesort")
        for k in range(e - s):
            perm[s + k] = s + o[k]
    return perm


class Octree:
    """An octree over ``x`` (n, 3) with core sizes ``sigma`` (n,), points sorted by Morton key.

    Attributes: ``order`` (sorted position -> original index), ``x`` and ``sigma`` sorted,
    the cell arrays of :func:`build_cells` and :func:`cell_geometry`, ``level_start``
    (first cell of each level, plus the total), ``leaves`` (indices of the leaf cells).

    With ``sigma_classes`` and core sizes spread over more than ``SIGMA_CLASS_RATIO``, the
    points of every leaf are ordered by core-size class (bins of that ratio in σ), Morton order
    within a class, so that consecutive points of a leaf have similar cores (the near field's
    source blocks, ``_nearfield.source_blocks``, then carry a σ_max that fits all of them);
    ``classes`` says whether that was done.
    """

    def __init__(self, x, sigma, leaf_size, sigma_classes=False):
        keys = morton_keys(x)
        self.order = np.argsort(keys, kind="stable")
        ks, self.x, self.sigma = _sorted_points(keys, np.ascontiguousarray(x, dtype=np.float64),
                                                np.ascontiguousarray(sigma, dtype=np.float64),
                                                self.order)
        (self.start, self.count, self.level, self.child0, self.nchild,
         self.parent) = build_cells(ks, leaf_size)
        self.center, self.radius, self.smax = cell_geometry(
            self.x, self.sigma, self.start, self.count, self.child0, self.nchild)
        nlev = int(self.level[-1]) + 1
        self.level_start = np.searchsorted(self.level, np.arange(nlev + 1)).astype(np.int64)
        self.leaves = np.nonzero(self.nchild == 0)[0].astype(np.int64)
        self.classes = bool(sigma_classes and self.sigma.size
                            and self.sigma.max() > SIGMA_CLASS_RATIO * self.sigma.min())
        if self.classes:
            self._sort_leaves_by_sigma()

    def _sort_leaves_by_sigma(self):
        """Order the points of every leaf by core-size class (stable: Morton within a class)."""
        cls = np.floor(np.log(self.sigma) / np.log(SIGMA_CLASS_RATIO))
        perm = _class_order(self.start, self.count, self.leaves, cls)
        self.order, self.x, self.sigma = _sorted_points(self.order, self.x, self.sigma, perm)

    @property
    def n_cells(self):
        """Number of cells [1]."""
        return self.start.shape[0]

    def with_sigma(self, sigma):
        """The same tree (shared arrays) with other core sizes ``sigma`` (n,) (original order)."""
        other = object.__new__(Octree)
        other.__dict__.update(self.__dict__)
        other.sigma = np.ascontiguousarray(sigma[self.order])
        other.center, other.radius, other.smax = cell_geometry(
            self.x, other.sigma, self.start, self.count, self.child0, self.nchild)
        return other
