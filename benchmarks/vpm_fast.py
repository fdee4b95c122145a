"""Benchmark of the fast (FMM) evaluation of u and grad u against direct and FMM3D + correction.

Prints, for N = 20k, 100k, 300k (and 1M with ``--large``), on a wake-like particle cloud
(``vortexhub.core.vpm.fast.clouds.wake_cloud``: shed sheet, tip vortices, rotor rings,
sigma ~ 1.3 spacing, Gaussian-erf kernel, targets = the particles):

- direct: time per evaluation. At N <= 20k measured on all N targets; above, measured on the
  error sample (``--sample`` targets x N sources) and extrapolated to N targets (x N/sample,
  i.e. O(N^2) from the rate measured at that N);
- fast: ``induced_velocity_gradient_fast`` (best of ``--repeat``), its stage times and peak RSS;
- reference: ``fmm3d_reference.induced_velocity_gradient_fmm3d`` (fmm3dpy single core + numba
  near correction), and the ratio fast / reference;
- relative L2 errors of u and grad u of both against the direct sum on the sample;
- the crossover N between direct and fast (measured at several N).

Wall times are per evaluation; the CPU time of the process (all threads) is printed as well,
since on a shared machine the wall time depends on what else runs.

The machine is shared: the load average is printed before and after as a measure of contention.
"""

import argparse
import os
import platform
import threading
import time

import numpy as np
from fmm3d_reference import induced_velocity_gradient_fmm3d  # benchmarks/, beside this script

from vortexhub.core.vpm.direct import induced_velocity_gradient as direct
from vortexhub.core.vpm.fast import fmm_settings, induced_velocity_gradient_fast, measure_crossover
from vortexhub.core.vpm.fast.clouds import wake_cloud
from vortexhub.core.vpm.kernels import GAUSSIAN_ERF


def rss_mb():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


class PeakRSS:
    """Peak resident set size [MB] while the block runs (sampled every 5 ms)."""

    def __enter__(self):
        self.peak = rss_mb()
        self._stop = False
        self._t = threading.Thread(target=self._run, daemon=True)
        self._t.start()
        return self

    def _run(self):
        while not self._stop:
            self.peak = max(self.peak, rss_mb())
            time.sleep(0.005)

    def __exit__(self, *exc):
        self._stop = True
        self._t.join()
        self.peak = max(self.peak, rss_mb())


def rel(a, b):
    return float(np.linalg.norm(a - b) / np.linalg.norm(b))


def cpu_name():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


def run_size(n, args, rng):
    x, g, s = wake_cloud(n, seed=1)
    sample = rng.choice(n, min(args.sample, n), replace=False)
    row = {"n": n}
    # direct
    if n <= 20000:
        t0 = time.perf_counter()
        ud_all, jd_all = direct(x, x, g, s, GAUSSIAN_ERF)
        row["t_direct"] = time.perf_counter() - t0
        row["direct_how"] = "measured"
        ud, jd = ud_all[sample], jd_all[sample]
    else:
        t0 = time.perf_counter()
        ud, jd = direct(x[sample], x, g, s, GAUSSIAN_ERF)
        row["t_direct"] = (time.perf_counter() - t0) * n / sample.size
        row["direct_how"] = f"extrap. from {sample.size} targets"
    # fast
    best = np.inf
    for _ in range(args.repeat):
        stats = {}
        rss0 = rss_mb()
        with PeakRSS() as pk:
            t0 = time.perf_counter()
            c0 = time.process_time()
            u, J = induced_velocity_gradient_fast(x, x, g, s, GAUSSIAN_ERF,
                                                  accuracy=args.accuracy, stats=stats)
            t = time.perf_counter() - t0
            c = time.process_time() - c0
        if t < best:
            best, row["stats"], row["rss_fast"] = t, stats, (pk.peak, pk.peak - rss0)
            row["cpu_fast"] = c
    row["t_fast"] = best
    row["e_fast"] = (rel(u[sample], ud), rel(J[sample], jd))
    del u, J
    # reference
    if not args.no_reference:
        rss0 = rss_mb()
        with PeakRSS() as pk:
            t0 = time.perf_counter()
            c0 = time.process_time()
            ur, jr = induced_velocity_gradient_fmm3d(x, x, g, s, GAUSSIAN_ERF, eps=args.eps_ref)
            row["t_ref"] = time.perf_counter() - t0
            row["cpu_ref"] = time.process_time() - c0
        row["rss_ref"] = (pk.peak, pk.peak - rss0)
        row["e_ref"] = (rel(ur[sample], ud), rel(jr[sample], jd))
        del ur, jr
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--large", action="store_true", help="add N = 1M")
    ap.add_argument("--sizes", type=int, nargs="*", help="override the sizes")
    ap.add_argument("--accuracy", type=float, default=1e-3, help="fast evaluator accuracy")
    ap.add_argument("--eps-ref", type=float, default=1e-3, help="FMM3D precision")
    ap.add_argument("--sample", type=int, default=2000, help="targets for the error check")
    ap.add_argument("--repeat", type=int, default=1, help="repeats of the fast evaluation")
    ap.add_argument("--no-reference", action="store_true", help="skip FMM3D + correction")
    ap.add_argument("--no-crossover", action="store_true", help="skip the crossover search")
    ap.add_argument("--crossover-only", action="store_true")
    args = ap.parse_args()
    sizes = args.sizes or ([20000, 100000, 300000] + ([1000000] if args.large else []))
    print(f"machine: {cpu_name()}, {os.cpu_count()} cores, numba threads "
          f"{os.environ.get('NUMBA_NUM_THREADS', 'default')}; load average at start "
          f"{os.getloadavg()[0]:.2f} (shared machine: figures are under contention)")
    p, theta = fmm_settings(args.accuracy)
    print(f"fast: accuracy {args.accuracy:g} -> order p = {p}, theta = {theta}; reference: "
          f"fmm3dpy eps {args.eps_ref:g} + numba near correction")
    # warm up (numba compilation) outside the timings
    xw, gw, sw = wake_cloud(3000, seed=2)
    induced_velocity_gradient_fast(xw, xw, gw, sw, GAUSSIAN_ERF, accuracy=args.accuracy)
    # leaves of 2: a tree of more than _traverse.THREADED_MIN_CELLS cells, so that the threaded
    # traversal is compiled (or loaded from the cache) here and not in the first timed call
    induced_velocity_gradient_fast(xw, xw, gw, sw, GAUSSIAN_ERF, accuracy=args.accuracy,
                                   leaf_size=2)
    direct(xw[:10], xw, gw, sw, GAUSSIAN_ERF)
    if not args.no_reference:
        induced_velocity_gradient_fmm3d(xw, xw, gw, sw, GAUSSIAN_ERF, eps=args.eps_ref)
    if not args.crossover_only:
        rng = np.random.default_rng(0)
        hdr = (f"{'N':>8} {'direct [s]':>11} {'(how)':<26} {'fast [s]':>9} {'us/part':>8} "
               f"{'ref [s]':>8} {'fast/ref':>8} {'err u fast':>10} {'err du fast':>11} "
               f"{'err u ref':>10} {'err du ref':>10} {'RSS fast MB (+)':>16}")
        print(hdr)
        rows = []
        for n in sizes:
            r = run_size(n, args, rng)
            rows.append(r)
            ref = r.get("t_ref", float("nan"))
            er = r.get("e_ref", (float("nan"), float("nan")))
            print(f"{n:>8} {r['t_direct']:>11.2f} {r['direct_how']:<26} {r['t_fast']:>9.3f} "
                  f"{1e6 * r['t_fast'] / n:>8.2f} {ref:>8.2f} {r['t_fast'] / ref:>8.3f} "
                  f"{r['e_fast'][0]:>10.2e} {r['e_fast'][1]:>11.2e} {er[0]:>10.2e} "
                  f"{er[1]:>10.2e} {r['rss_fast'][0]:>9.0f} ({r['rss_fast'][1]:.0f})", flush=True)
            st = r["stats"]
            print("         fast stages [s]: " + ", ".join(
                f"{k[2:]} {v:.3f}" for k, v in st.items() if k.startswith("t_"))
                + f"; CPU time fast {r['cpu_fast']:.2f} s, "
                f"ref {r.get('cpu_ref', float('nan')):.2f} s"
                + f"; near pairs/particle {st['n_near_pairs'] / n:.0f}, "
                f"M2L/particle {st['n_far'] / n:.2f}, cells {st['n_src_cells']}, "
                f"near field {st['near_precision']}", flush=True)
        if len(rows) > 1:
            cpp = [r["t_fast"] / r["n"] for r in rows if r["n"] >= 100000]
            if len(cpp) > 1:
                print(f"fast cost per particle, max/min over N >= 100k: {max(cpp) / min(cpp):.2f}")
    if not args.no_crossover:
        cross, crow = measure_crossover()
        print("crossover (time both, best of 3): " + ", ".join(
            f"N={n}: direct {td:.3f} s, fast {tf:.3f} s" for n, td, tf in crow))
        print(f"crossover N = {cross}")
    print(f"load average at end {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
