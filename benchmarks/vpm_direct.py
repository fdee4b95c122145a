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

- gaussian_erf: u + ∇u 170 flops (pair loop 48, kernel 122), u only 136
- gaussian:     u + ∇u 159, u only 94
- singular:     u + ∇u 56, u only 28
- winckelmans:  u + ∇u 69, u only 34
- float32 rows (``core/vpm/_single.py``): gaussian_erf u + ∇u 164 (row 63, kernel 101),
  singular 64

Roofline of this CPU (AMD EPYC znver1, 2 cores, AVX2 with two 128-bit FMA pipes per core, so one
256-bit FMA per cycle): 8 float64 flops/cycle/core, 32 GFLOP/s at 2.0 GHz for both cores;
64 GFLOP/s in float32.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from vortexhub.core.vpm import direct
from vortexhub.core.vpm.fast import fmm
from vortexhub.core.vpm.kernels import KERNEL_IDS

FLOPS = {"gaussian_erf": (170, 136), "singular": (56, 28), "winckelmans": (69, 34),
         "gaussian": (159, 94)}
FLOPS_F32 = {"gaussian_erf": 164, "singular": 64}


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
              f"{2 * pairs / c / 1e9:11.3f} {2 * pairs * f_uj / c / 1e9:11.2f}")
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
