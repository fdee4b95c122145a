"""Direct-sum throughput of the VPM kernels: pair interactions per second and GFLOP/s.

Usage: ``python benchmarks/vpm_direct.py [--n 5000 20000 50000] [--kernel gaussian_erf]``

For each N (targets = sources = N random particles in a unit cube, σ = 0.02 m) it times
u + ∇u and u only in float64, and u + ∇u in float32 (``precision="float32"``, Gaussian-erf and
singular kernels; its relative L2 error against float64 is printed), both cores, and prints
pairs/s from the wall time and from the process CPU time (×2 cores: the figure an idle machine
would show; on a shared machine the wall-time figure is contended). If
``vortexhub.core.vpm.fast`` is importable it also times the fast evaluator at accuracy 1e-4
on the same particles and prints its relative L2 error against the direct sum on 500 sampled
targets.

Flop count per pair, counted from the code of ``direct._make_uj``/``_make_u`` and
``kernels.pair_qh``/``pair_q`` (add, mul, compare/select = 1, FMA = 2, sqrt and division = 1):

- gaussian_erf: u + ∇u 179 flops (pair loop 48, kernel 131), u only 145
- gaussian:     u + ∇u 168, u only 100
- singular:     u + ∇u 56, u only 28
- winckelmans:  u + ∇u 69, u only 34
- float32 rows (``core/vpm/_single.py``): gaussian_erf u + ∇u 175 (row 63, kernel 112),
  singular 64.

Since 2026-12-18 the u + ∇u loops run in two passes per chunk of sources (the kernel's q, h
into a scratch, then the sums; ``core/vpm/_single.py``): the second pass forms d = x - y again
(3 flops) and adds the q Γ terms into six sums of ∇u rather than three (6 flops), so the code
executes 9 more flops per pair than the counts above (gaussian_erf float64 188). The rates use
the counts above, the fewest that do the work; measured on a Zen 2 core at 20k the float64
u + ∇u rose from 0.200 to 0.225 G pairs/s (37 -> 41 % of the peak), the float32 one from 0.27
to 0.55.

The polynomials (exp, erfcx, the small-ρ series) are evaluated by Estrin's scheme since
2026-12-18 (``_approx._estrin16``, ``_single._estrin8``/``_estrin6``): x², x⁴, x⁸ and a chain
four multiply-adds deep instead of Horner's up to 14, for 3 more flops per polynomial (2 for
the float32 exp of degree 6). The Horner chains were latency-bound: the float64 u + ∇u rate
rose 17 % with it, the float32 row's 15 % on one core (5.2 -> 4.4 ns per pair). With Horner's
rule the counts were gaussian_erf 170 / 136, gaussian 159 / 94, float32 gaussian_erf 164.

Roofline: the FP64 peak of this machine is measured at the start (``fp64_peak``: numpy's
float64 matmul, OpenBLAS dgemm 2000³, one thread and all threads, best of 3) and printed next
to the kernel figures as a percentage. Nominal for the 2-core AMD EPYC Zen 3 (lscpu family 25;
AVX2 with two 256-bit FMA pipes per core: 16 float64 flops/cycle/core) at the 2.45 GHz TSC:
78 GFLOP/s for both cores (float32: 157). dgemm reaches ~90 % of the peak on an idle core, so
the measured figure is a lower bound of the peak.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from vortexhub.core.vpm import direct
from vortexhub.core.vpm.fast import fmm
from vortexhub.core.vpm.kernels import KERNEL_IDS

FLOPS = {"gaussian_erf": (179, 145), "singular": (56, 28), "winckelmans": (69, 34),
         "gaussian": (168, 100)}
FLOPS_F32 = {"gaussian_erf": 175, "singular": 64}


def fp64_peak(n: int = 2000, repeat: int = 3) -> tuple[float, float, int]:
    """Measured float64 throughput of numpy's matmul (dgemm), GFLOP/s.

    Returns ``(per_cpu, wall, cores)``: the best of ``repeat`` n³ products on one BLAS thread
    per second of its CPU time, times the core count (the machine's figure, also on a shared
    machine where a thread only runs part of the time), the best on all threads per second of
    wall time (contended when the machine is shared), and the core count.
    """
    from threadpoolctl import threadpool_limits

    rng = np.random.default_rng(1)
    a, b = rng.random((n, n)), rng.random((n, n))
    cores = os.cpu_count() or 1
    flops = 2.0 * n ** 3
    with threadpool_limits(limits=1, user_api="blas"):
        _ = a @ b
        cpu = min(_time(np.matmul, a, b)[2] for _ in range(repeat))
    with threadpool_limits(limits=cores, user_api="blas"):
        _ = a @ b
        wall = min(_time(np.matmul, a, b)[1] for _ in range(repeat))
    return flops / cpu / 1e9 * cores, flops / wall / 1e9, cores


def _time(fn, *args, repeat=1):
    best_wall, best_cpu = np.inf, np.inf
    for _ in range(repeat):
        c0, t0 = time.process_time(), time.perf_counter()
        out = fn(*args)
        best_wall = min(best_wall, time.perf_counter() - t0)
        best_cpu = min(best_cpu, time.process_time() - c0)
    return out, best_wall, best_cpu


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n", type=int, nargs="+", default=[5000, 20000, 50000])
    p.add_argument("--kernel", default="gaussian_erf", choices=sorted(KERNEL_IDS))
    p.add_argument("--no-fast", action="store_true", help="skip the fast evaluator")
    args = p.parse_args(argv)
    kid = KERNEL_IDS[args.kernel]
    f_uj, f_u = FLOPS[args.kernel]
    fast = None if args.no_fast else fmm
    rng = np.random.default_rng(0)
    x0 = rng.random((100, 3))
    direct.induced_velocity_gradient(x0, x0, x0, np.full(100, 0.02), kid)  # compile
    if args.kernel in FLOPS_F32:
        direct.induced_velocity_gradient(x0, x0, x0, np.full(100, 0.02), kid, precision="float32")
    direct.induced_velocity(x0, x0, x0, np.full(100, 0.02), kid)
    peak, wall_peak, cores = fp64_peak()
    with open("/proc/loadavg") as fh:
        load = " ".join(fh.read().split()[:3])
    print(f"FP64 peak measured (dgemm 2000^3): {peak / cores:.1f} GFLOP/s per core-second of "
          f"CPU time (x{cores} cores = {peak:.1f}, the peak used below); {wall_peak:.1f} on all "
          f"threads per wall second (contended by the load); nominal 78.4; load {load}")
    print(f"kernel {args.kernel}, float64 {f_uj} / {f_u} flops per pair (u+∇u / u), float32 "
          f"{FLOPS_F32.get(args.kernel, '-')} (u+∇u); errors: float32 and fast vs float64 direct")
    print("Gpair/s and GFLOP/s from the wall time (contended on a shared machine) and from the "
          "process CPU time x 2 cores (cpu)")
    print(f"{'N':>7} {'what':>8} {'wall s':>8} {'Gpair/s':>8} {'GFLOP/s':>8} "
          f"{'Gpair/s cpu':>11} {'GFLOP/s cpu':>11} {'err u':>8} {'err J':>8}")
    for n in args.n:
        x = rng.random((n, 3))
        g = rng.normal(size=(n, 3)) * 1e-4
        s = np.full(n, 0.02)
        pairs = float(n) * n
        (u, J), w, c = _time(direct.induced_velocity_gradient, x, x, g, s, kid)
        print(f"{n:>7} {'u+∇u':>8} {w:8.2f} {pairs / w / 1e9:8.3f} {pairs * f_uj / w / 1e9:8.2f} "
              f"{2 * pairs / c / 1e9:11.3f} {2 * pairs * f_uj / c / 1e9:11.2f}   "
              f"{100 * 2 * pairs * f_uj / c / 1e9 / peak:.0f} % of the FP64 peak (cpu)")
        _, w, c = _time(direct.induced_velocity, x, x, g, s, kid)
        print(f"{n:>7} {'u':>8} {w:8.2f} {pairs / w / 1e9:8.3f} {pairs * f_u / w / 1e9:8.2f} "
              f"{2 * pairs / c / 1e9:11.3f} {2 * pairs * f_u / c / 1e9:11.2f}")
        if args.kernel in FLOPS_F32:
            f32 = FLOPS_F32[args.kernel]
            (u3, J3), w, c = _time(lambda *a: direct.induced_velocity_gradient(
                *a, precision="float32"), x, x, g, s, kid)
            eu = np.linalg.norm(u3 - u) / np.linalg.norm(u)
            ej = np.linalg.norm(J3 - J) / np.linalg.norm(J)
            print(f"{n:>7} {'u+∇u f32':>8} {w:8.2f} {pairs / w / 1e9:8.3f} "
                  f"{pairs * f32 / w / 1e9:8.2f} {2 * pairs / c / 1e9:11.3f} "
                  f"{2 * pairs * f32 / c / 1e9:11.2f} {eu:8.1e} {ej:8.1e}")
        if fast is not None:
            (uf, Jf), w, c = _time(fast.induced_velocity_gradient_fast, x, x, g, s, kid,
                                   None, None, None, True, False, 1e-4)
            idx = rng.choice(n, size=min(500, n), replace=False)
            eu = np.linalg.norm(uf[idx] - u[idx]) / np.linalg.norm(u[idx])
            ej = np.linalg.norm(Jf[idx] - J[idx]) / np.linalg.norm(J[idx])
            print(f"{n:>7} {'fast':>8} {w:8.2f} {pairs / w / 1e9:8.3f} {'-':>8} "
                  f"{2 * pairs / c / 1e9:11.3f} {'-':>11} {eu:8.1e} {ej:8.1e}")


if __name__ == "__main__":
    main()
