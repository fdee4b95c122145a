"""Dual-tree traversal: split the (target cell, source cell) pairs into far (M2L) and near (P2P).

A pair (A, B) is far when both acceptance criteria hold, with d = |z_A - z_B|:

- convergence:     r_A + r_B < theta * d
- regularisation:  d - r_A - r_B >= k_sigma * max(sigma_max(A), sigma_max(B))

The second one keeps every pair of particles closer than ``k_sigma`` core sizes in the near
field, where the regularised kernel is summed exactly; beyond it the kernel equals the singular
one to within the kernel tolerance. Otherwise the larger cell (or the one that is not a leaf) is
split; two leaves that are not far go to the near-field list.

With ``kfar < k_sigma``, two leaves that pass the convergence criterion and are at least
``kfar * sigma_max`` apart (d - r_A - r_B) but not ``k_sigma * sigma_max`` are far (M2L: the
singular kernel) *and* go to a correction list, on which the near field adds the regularised
minus the singular kernel for the pairs within ``k_sigma`` pair cores
(``_nearfield.p2p``): their other pairs, most of them where the cores differ or the leaves are
small against ``k_sigma * sigma``, then cost an M2L share instead of a singular pair each.
``kfar`` bounds how much larger the singular field of such a leaf is than the regularised one
(1/g(kfar) in u), i.e. how much its M2L error can weigh.

Large trees are traversed on threads (:func:`dual_traverse`): a breadth-first frontier of cell
pairs is cut into parts that :func:`traverse_from` (numba, no GIL) walks depth first; joined in
frontier order they are exactly the serial lists (1M wake particles: 0.65 s serial, 0.41 s on
2 threads).
"""

import os
from concurrent.futures import ThreadPoolExecutor

import numba
import numpy as np
from numba import njit


@njit(cache=True)
def _push(buf, n, a, b):
    if n >= buf.shape[0]:
        nb = np.empty((2 * buf.shape[0], 2), np.int64)
        nb[:n] = buf[:n]
        buf = nb
    buf[n, 0] = a
    buf[n, 1] = b
    return buf


@njit(cache=True, inline="always")
def _far_or_split(a, b, tc, tr, ts, tnchild, sc, sr, ss, snchild, theta, ksig, kfar):
    """The decision for the cell pair (a, b): 0 far, 1 far + correction, 2 near (leaves within
    the regularisation distance), 3 near beyond it (singular), 4 split the target cell,
    5 split the source cell."""
    d2 = 0.0
    for q in range(3):
        d2 += (tc[a, q] - sc[b, q]) ** 2
    d = np.sqrt(d2)
    rs = tr[a] + sr[b]
    beyond = d - rs >= ksig * max(ts[a], ss[b])
    if rs < theta * d and beyond:
        return 0
    aleaf = tnchild[a] == 0
    bleaf = snchild[b] == 0
    if aleaf and bleaf and kfar < ksig and rs < theta * d \
            and d - rs >= kfar * max(ts[a], ss[b]):
        return 1
    if aleaf and bleaf:
        return 3 if beyond and ksig != 0.0 else 2
    if bleaf or (not aleaf and tr[a] >= sr[b]):
        return 4
    return 5


@njit(cache=True, nogil=True)
def traverse_from(pairs, tc, tr, ts, tchild0, tnchild, sc, sr, ss, schild0, snchild, theta,
                  ksig, kfar):
    """Return (far (nf, 2), near (nn, 2), correction (nc, 2)) pairs as (target, source cell)
    below the cell pairs ``pairs`` (k, 2), depth first.

    A near pair whose leaves are beyond the regularisation distance (the kernel is singular
    there) carries the source cell as ``-b - 1``. Correction pairs (leaves, see the module
    docstring; none when ``kfar >= ksig``) are also in the far list. Releases the GIL, so that
    :func:`dual_traverse` runs parts of the tree on threads.
    """
    stack = np.empty((max(1024, 2 * pairs.shape[0]), 2), np.int64)
    far = np.empty((1024, 2), np.int64)
    near = np.empty((1024, 2), np.int64)
    corr = np.empty((1024, 2), np.int64)
    ns = 0
    nf = 0
    nn = 0
    nc = 0
    for k in range(pairs.shape[0] - 1, -1, -1):  # popped in the order given
        stack = _push(stack, ns, pairs[k, 0], pairs[k, 1])
        ns += 1
    while ns > 0:
        ns -= 1
        a = stack[ns, 0]
        b = stack[ns, 1]
        # the decisions of _far_or_split, written out (calling it made the loop 1.5x slower)
        d2 = 0.0
        for q in range(3):
            d2 += (tc[a, q] - sc[b, q]) ** 2
        d = np.sqrt(d2)
        rs = tr[a] + sr[b]
        beyond = d - rs >= ksig * max(ts[a], ss[b])
        if rs < theta * d and beyond:
            far = _push(far, nf, a, b)
            nf += 1
            continue
        aleaf = tnchild[a] == 0
        bleaf = snchild[b] == 0
        if aleaf and bleaf and kfar < ksig and rs < theta * d \
                and d - rs >= kfar * max(ts[a], ss[b]):
            far = _push(far, nf, a, b)
            nf += 1
            corr = _push(corr, nc, a, b)
            nc += 1
        elif aleaf and bleaf:
            near = _push(near, nn, a, b if not beyond or ksig == 0.0 else -b - 1)
            nn += 1
        elif bleaf or (not aleaf and tr[a] >= sr[b]):
            for k in range(tchild0[a] + tnchild[a] - 1, tchild0[a] - 1, -1):
                stack = _push(stack, ns, k, b)
                ns += 1
        else:
            for k in range(schild0[b] + snchild[b] - 1, schild0[b] - 1, -1):
                stack = _push(stack, ns, a, k)
                ns += 1
    return far[:nf].copy(), near[:nn].copy(), corr[:nc].copy()


@njit(cache=True)
def _frontier(tc, tr, ts, tchild0, tnchild, sc, sr, ss, schild0, snchild, theta, ksig, kfar,
              min_pairs):
    """Split the cell pairs below (0, 0) breadth first until at least ``min_pairs`` are left to
    split (or none): returns those pairs in depth-first order (k, 2)."""
    cur = np.zeros((1, 2), np.int64)
    while 0 < cur.shape[0] < min_pairs:
        nxt = np.empty((1024, 2), np.int64)
        n = 0
        kinds = np.empty(cur.shape[0], np.int64)
        for q in range(cur.shape[0]):
            a = cur[q, 0]
            b = cur[q, 1]
            kind = _far_or_split(a, b, tc, tr, ts, tnchild, sc, sr, ss, snchild, theta, ksig,
                                 kfar)
            kinds[q] = kind
            if kind == 4:
                for k in range(tchild0[a], tchild0[a] + tnchild[a]):
                    nxt = _push(nxt, n, k, b)
                    n += 1
            elif kind == 5:
                for k in range(schild0[b], schild0[b] + snchild[b]):
                    nxt = _push(nxt, n, a, k)
                    n += 1
            else:
                nxt = _push(nxt, n, a, b)  # decided: kept, in place, for the traversal
                n += 1
        if np.all(kinds < 4):
            return cur
        cur = nxt[:n].copy()
    return cur


# Threads for the traversal: the frontier is cut into this many parts per thread, handed out to
# the threads as they finish (the parts' work varies by orders of magnitude across the tree);
# trees of fewer cells (both together) are traversed on the calling thread, where a few
# milliseconds of traversal do not pay for the hand-over.
PARTS_PER_THREAD = 16
THREADED_MIN_CELLS = 4096
_POOLS = {}


def _pool(threads):
    """A thread pool of ``threads`` workers, made once per process (a forked child, whose copy
    of the parent's pool has no threads, makes its own) and kept."""
    key = (threads, os.getpid())
    if key not in _POOLS:
        _POOLS[key] = ThreadPoolExecutor(max_workers=threads,
                                         thread_name_prefix="vortexhub-traverse")
    return _POOLS[key]


def dual_traverse(tc, tr, ts, tchild0, tnchild, sc, sr, ss, schild0, snchild, theta, ksig,
                  kfar, threads=None):
    """Return (far (nf, 2), near (nn, 2), correction (nc, 2)) pairs as (target, source cell).

    The pairs of :func:`traverse_from` below the root pair (0, 0), in depth-first order. The
    tree is split breadth first into a frontier of cell pairs, whose parts are traversed on
    ``threads`` threads (numba's thread count by default) and joined in frontier order: the
    same lists, in the same order, whatever the thread count.
    """
    threads = max(int(numba.get_num_threads() if threads is None else threads), 1)
    args = (tc, tr, ts, tchild0, tnchild, sc, sr, ss, schild0, snchild, float(theta),
            float(ksig), float(kfar))
    if threads == 1 or tc.shape[0] + sc.shape[0] < THREADED_MIN_CELLS:
        return traverse_from(np.zeros((1, 2), np.int64), *args)
    front = _frontier(*args, PARTS_PER_THREAD * threads * 4)
    parts = np.array_split(front, min(front.shape[0], PARTS_PER_THREAD * threads))
    out = list(_pool(threads).map(lambda part: traverse_from(part, *args), parts))
    return tuple(np.concatenate([o[k] for o in out]) for k in range(3))


@njit(cache=True)
def to_csr(pairs, n_targets):
    """Group pairs by their target: returns (ptr (n_targets + 1,), sources (npairs,))."""
    ptr = np.zeros(n_targets + 1, np.int64)
    for q in range(pairs.shape[0]):
        ptr[pairs[q, 0] + 1] += 1
    for a in range(n_targets):
        ptr[a + 1] += ptr[a]
    fill = ptr[:-1].copy()
    src = np.empty(pairs.shape[0], np.int64)
    for q in range(pairs.shape[0]):
        a = pairs[q, 0]
        src[fill[a]] = pairs[q, 1]
        fill[a] += 1
    return ptr, src
