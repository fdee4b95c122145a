"""How the parallel FMM stages deal their cells to the threads.

numba's ``prange`` splits its range into one contiguous part per thread. Over the cells in
Morton order that leaves one core idle for a quarter of the near field (the work per cell
varies along the tree); dealing single cells strided over many chunks balances the threads but
spreads the cells that one thread visits in turn across the whole domain, so that the sources
(near field) or multipoles (M2L) that neighbouring cells share are fetched from memory again
for each of them. The stages deal *runs* of ``RUN`` consecutive cells, the runs strided over
the chunks: neighbours in a run find their shared data in cache, and the threads stay balanced.
Measured at 1M wake particles (docs/theory_fast.md): runs of 8 halved the near field's row
gathers against single cells; runs of 32 unbalanced the threads.
"""

import numpy as np
from numba import njit

RUN = 8
CHUNKS = 256


@njit(cache=True)
def n_chunks(n):
    """Number of prange chunks for ``n`` cells dealt in runs [1]."""
    return min((n + RUN - 1) // RUN, CHUNKS)


@njit(cache=True, inline="always")
def dealt(ch, nchunk, n):
    """Indices 0..n-1 of chunk ``ch`` of ``nchunk``: the runs ch, ch + nchunk, ... of RUN."""
    nrun = (n + RUN - 1) // RUN
    out = np.empty(((nrun - ch + nchunk - 1) // nchunk) * RUN, np.int64)
    k = 0
    for r in range(ch, nrun, nchunk):
        for i in range(r * RUN, min(n, r * RUN + RUN)):
            out[k] = i
            k += 1
    return out[:k]
