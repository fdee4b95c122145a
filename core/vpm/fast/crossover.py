"""Crossover particle count between the direct sum and the FMM, measured on this machine.

``crossover_n()`` returns the figure measured by ``benchmarks/vpm_fast.py`` (function
:func:`measure_crossover`), recorded here with the machine and the date; the VPM's
``mode: auto`` uses the direct sum below it and the FMM above. Re-measure with
``python benchmarks/vpm_fast.py --crossover-only`` on other hardware and update the constant.
"""

import time

import numpy as np

# Measured 2026-12-13 ~14:10 UTC on the 2-core AMD EPYC (znver1, AVX2), quiet (load ~1-2),
# wake-like cloud, Gaussian-erf kernel, u and grad u, accuracy 1e-4 (so the FMM's near field is
# float32), leaf size 96, against the float64 direct.induced_velocity_gradient: 503 and 447 in
# two runs of measure_crossover(sizes=(125, ..., 2000), repeat=5) (N = 500: direct 2.4 ms,
# fast 2.2-2.5 ms; N = 1000: 9-10 ms vs 4-5 ms); the benchmark's own run gave 301. Below ~1000
# the FMM is a few leaves of float32 near field, so most of its lead there is float32's.
# Earlier: 1750 (float64 near field, leaf 64, load 3-5). Re-measure after changing a kernel.
CROSSOVER_N = 480


def crossover_n():
    """Particle count above which the FMM is faster than the direct sum (measured) [1]."""
    return CROSSOVER_N


def use_fast(n_targets, n_sources):
    """True when the FMM is expected to beat the direct sum for M targets and N sources.

    The direct cost grows as M N, the FMM's as M + N; the crossover was measured with
    M = N, so the rule is M N >= crossover_n()^2 (and at least a few hundred of each).
    """
    m, n = int(n_targets), int(n_sources)
    return m * n >= CROSSOVER_N * CROSSOVER_N and min(m, n) >= 64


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
