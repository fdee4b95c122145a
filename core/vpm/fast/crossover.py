"""Crossover particle count between the direct sum and the FMM, measured on this machine.

``CROSSOVER_N`` is the figure measured by ``benchmarks/vpm_fast.py`` (function
:func:`measure_crossover`; the machine and the date: docs/theory_fast.md). The rule that uses it
(``mode: auto``: the direct sum below it, the FMM above) lives in
:func:`vortexhub.core.vpm.evaluate.choose` only. Re-measure with
``python benchmarks/vpm_fast.py --crossover-only`` on other hardware and update the constant.
"""

import time

import numpy as np

# Measured with measure_crossover on the wake-like cloud, Gaussian-erf kernel, u and grad u,
# accuracy 1e-4, against the float64 direct sum; the machine, the date and the runs are in
# docs/theory_fast.md ("Choosing direct or fast"). Re-measure after changing a kernel.
CROSSOVER_N = 480


def _best_time(fn, repeat):
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def measure_crossover(sizes=(125, 250, 500, 1000, 2000), accuracy=1e-4, repeat=3, seed=0):
    """Time direct and FMM (self-interaction of a wake-like cloud) at several sizes.

    Returns ``(crossover, rows)`` with rows ``(n, t_direct [s], t_fast [s])`` and the crossover
    interpolated (log-log) between the last size where direct wins and the first where the FMM
    wins (the smallest size if the FMM always wins, the largest if it never does).
    """
    from vortexhub.core.vpm.direct import induced_velocity_gradient as direct
    from vortexhub.core.vpm.fast.clouds import wake_cloud
    from vortexhub.core.vpm.fast.fmm import induced_velocity_gradient_fast as fast
    from vortexhub.core.vpm.kernels import GAUSSIAN_ERF

    rows = []
    for n in sizes:
        x, g, s = wake_cloud(int(n), seed=seed)
        direct(x[:10], x[:10], g[:10], s[:10], GAUSSIAN_ERF)
        fast(x[:10], x[:10], g[:10], s[:10], GAUSSIAN_ERF, accuracy=accuracy)
        td = _best_time(lambda x=x, g=g, s=s: direct(x, x, g, s, GAUSSIAN_ERF), repeat)
        tf = _best_time(lambda x=x, g=g, s=s: fast(x, x, g, s, GAUSSIAN_ERF, accuracy=accuracy),
                        repeat)
        rows.append((int(n), td, tf))
    ratio = np.array([r[1] / r[2] for r in rows])  # > 1: FMM faster
    ns = np.array([r[0] for r in rows], dtype=float)
    wins = np.nonzero(ratio > 1.0)[0]
    if wins.size == 0:
        return int(ns[-1]), rows
    k = wins[0]
    if k == 0:
        return int(ns[0]), rows
    # log-log interpolation of the ratio through 1 between sizes k-1 and k
    a = np.log(ratio[k - 1])
    b = np.log(ratio[k])
    f = -a / (b - a)
    return int(round(np.exp(np.log(ns[k - 1]) + f * (np.log(ns[k]) - np.log(ns[k - 1]))))), rows
