"""Cost of the subfilter-scale stretching model (``vortexhub.core.vpm.sfs``) per stage.

Usage: ``python benchmarks/vpm_sfs.py [--n 5000 10000 20000 40000] [--repeat 3]``

For each N, particles at the density of the quadrotor's wake (``quadrotor_hover_step``: 20k
particles in the 0.9 m x 0.9 m x 0.53 m wake box, σ = 0.035 m, about 430 neighbours within the
4σ cut) in a box that grows with N at that density, it times one ``constant`` stage and one
``dynamic`` first stage (``sfs.add_sfs``; the model's cost without the field evaluation) and,
for scale, one u + ∇u evaluation of the same particles by the fast evaluator at accuracy 1e-3
(the quadrotor's). Prints wall and process CPU time, the neighbour pairs within the cut per
second, and the ratios to the evaluation. Numba's thread count is the machine's unless
NUMBA_NUM_THREADS says otherwise; report the CPU model and the load with the figures.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from vortexhub.core.config.vpm import EvaluatorSettings, SFSSettings
from vortexhub.core.vpm import sfs
from vortexhub.core.vpm.evaluate import evaluate
from vortexhub.core.vpm.field import ParticleField
from vortexhub.core.vpm.kernels import KERNEL_IDS

ERF = KERNEL_IDS["gaussian_erf"]
SIGMA = 0.035
DENSITY = 20_000 / (0.9 * 0.9 * 0.53)                     # [1/m^3]


def _field(n: int, seed: int = 0) -> ParticleField:
    rng = np.random.default_rng(seed)
    side = (n / DENSITY) ** (1.0 / 3.0)
    f = ParticleField(capacity=n)
    f.add(rng.uniform(0.0, side, (n, 3)), rng.normal(0.0, 1e-4, (n, 3)), SIGMA)
    return f


def _timed(fn, repeat: int) -> tuple[float, float]:
    best_wall, best_cpu = np.inf, np.inf
    for _ in range(repeat):
        w0, c0 = time.perf_counter(), time.process_time()
        fn()
        best_wall = min(best_wall, time.perf_counter() - w0)
        best_cpu = min(best_cpu, time.process_time() - c0)
    return best_wall, best_cpu


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, nargs="+", default=[5000, 10000, 20000, 40000])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    print(f"threads {os.environ.get('NUMBA_NUM_THREADS', 'all')}, cpus {os.cpu_count()}, "
          f"load {os.getloadavg()[0]:.2f}")
    settings = EvaluatorSettings(mode="fast", accuracy=1e-3)
    for n in args.n:
        f = _field(n)
        evaluate(f, ERF, settings, out_u=f.u, out_J=f.J)          # compile, and a real J
        t_eval = _timed(lambda f=f: evaluate(f, ERF, settings, out_u=f.u, out_J=f.J),
                        args.repeat)
        dg = np.zeros((n, 3))
        idx = np.random.default_rng(1).choice(n, size=min(n, 500), replace=False)
        r = np.linalg.norm(f.x[idx, None] - f.x[None], axis=2)
        pairs = n * float(np.mean(np.sum(r < sfs.RHO_CUT * SIGMA, axis=1) - 1))
        rows = []
        for model in ("constant", "dynamic"):
            s = SFSSettings(model=model)
            sfs.add_sfs(f, s, ERF, True, True, dg)                # compile
            wall, cpu = _timed(lambda f=f, s=s, dg=dg: sfs.add_sfs(f, s, ERF, True, True, dg),
                               args.repeat)
            rows.append(f"{model}: {wall:.3f} s wall, {cpu:.3f} s CPU, "
                        f"{pairs / wall / 1e6:.1f} M pairs/s, x{wall / t_eval[0]:.2f} of the "
                        "evaluation")
        print(f"N {n}: {pairs / n:.0f} neighbours within 4σ; evaluation (FMM 1e-3) "
              f"{t_eval[0]:.3f} s wall, {t_eval[1]:.3f} s CPU")
        for row in rows:
            print("   " + row)


if __name__ == "__main__":
    main()
