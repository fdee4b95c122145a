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
"""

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


@njit(cache=True)
def dual_traverse(tc, tr, ts, tchild0, tnchild, sc, sr, ss, schild0, snchild, theta, ksig,
                  kfar):
    """Return (far (nf, 2), near (nn, 2), correction (nc, 2)) pairs as (target, source cell).

    A near pair whose leaves are beyond the regularisation distance (the kernel is singular
    there) carries the source cell as ``-b - 1``. Correction pairs (leaves, see the module
    docstring; none when ``kfar >= ksig``) are also in the far list.
    """
    stack = np.empty((1024, 2), np.int64)
    far = np.empty((1024, 2), np.int64)
    near = np.empty((1024, 2), np.int64)
    corr = np.empty((1024, 2), np.int64)
    ns = 0
    nf = 0
    nn = 0
    nc = 0
    stack = _push(stack, ns, 0, 0)
    ns += 1
    while ns > 0:
        ns -= 1
        a = stack[ns, 0]
        b = stack[ns, 1]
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
            for k in range(tchild0[a], tchild0[a] + tnchild[a]):
                stack = _push(stack, ns, k, b)
                ns += 1
        else:
            for k in range(schild0[b], schild0[b] + snchild[b]):
                stack = _push(stack, ns, a, k)
                ns += 1
    return far[:nf].copy(), near[:nn].copy(), corr[:nc].copy()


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
