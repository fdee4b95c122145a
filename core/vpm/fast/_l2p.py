"""Evaluation of the local expansions at the targets (L2P) as velocity and velocity gradient."""

import numpy as np
from numba import njit, prange

from vortexhub.core.vpm.fast._expansion import l2p

INV4PI = 1.0 / (4.0 * np.pi)


@njit(cache=True, parallel=True, fastmath=True)
def l2p_all(L, tx, tleaves, tstart, tcount, tcenter, mono, gr_i, gr_c, he_i, he_c, nt, u, J):
    """Add u = curl(phi) / 4 pi and J = grad(u) from the local expansions to (u, J (M, 9)).

    With phi_c the potential of the c-th strength component: u_a = eps_abc d_b phi_c / 4 pi,
    J_ad = eps_abc d_b d_d phi_c / 4 pi.
    """
    nl = tleaves.shape[0]
    nchunk = min(nl, 512)
    # Hessian pair index of (b, d): xx yy zz xy xz yz
    hp = np.array([[0, 3, 4], [3, 1, 5], [4, 5, 2]])
    for ch in prange(nchunk):
        w = np.empty(nt + 1)
        w[nt] = 0.0
        grad = np.empty((3, 3))
        hess = np.empty((6, 3))
        for li in range(ch, nl, nchunk):
            c = tleaves[li]
            for i in range(tstart[c], tstart[c] + tcount[c]):
                l2p(L, c, tx[i, 0] - tcenter[c, 0], tx[i, 1] - tcenter[c, 1],
                    tx[i, 2] - tcenter[c, 2], mono, gr_i, gr_c, he_i, he_c, w, grad, hess)
                # grad[b, comp] = d_b phi_comp
                u[i, 0] += INV4PI * (grad[1, 2] - grad[2, 1])
                u[i, 1] += INV4PI * (grad[2, 0] - grad[0, 2])
                u[i, 2] += INV4PI * (grad[0, 1] - grad[1, 0])
                for d in range(3):
                    J[i, d] += INV4PI * (hess[hp[1, d], 2] - hess[hp[2, d], 1])
                    J[i, 3 + d] += INV4PI * (hess[hp[2, d], 0] - hess[hp[0, d], 2])
                    J[i, 6 + d] += INV4PI * (hess[hp[0, d], 1] - hess[hp[1, d], 0])
