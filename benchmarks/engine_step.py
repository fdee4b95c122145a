"""Cost of one engine step against the particle count (issue 20): the swept wing, unbounded wake.

The packaged swept wing (``configs/swept_wing.yaml``: 100 spanwise elements, RK3 here, FMM
1e-3, Pedrizzetti relaxation with the third stage's ∇u, no ``wake.max_length``) flies on at
constant velocity; its wake grows by ~201 particles per step with ``wake.p_per_step`` 1.
Whenever the field first holds at least a target count, ``--samples`` engine steps are timed,
each the §5 step of docs/design.md (``SurfaceCoupling.solve``, phases 1-6, then ``advance``,
phase 7: the RK3 VPM step). Printed per target: particles, wall and CPU time per step [s]
(CPU: all threads of the process), the lattice solve's share of the step (assembly,
factorisation when its inputs change, and the substitution: ``LatticeSystem.solve``), CPU s per
1000 particles per RK3 step, and the load average. The steps between targets run untimed (they
are what grows the wake).

Run (the figures depend on the load of the machine: each row prints /proc/loadavg)::

    python benchmarks/engine_step.py                        # 10k, 20k, 40k particles
    python benchmarks/engine_step.py --max-particles 200000 # 10k ... 200k (long: ~1000 steps)
    python benchmarks/engine_step.py --targets 10000,40000 --samples 3 --p-per-step 4
    python benchmarks/engine_step.py --baseline             # and the issue's numerics beside

``--p-per-step`` sheds more particles per trailing-edge node and step (the scenario's is 1), so
the large counts are reached in fewer steps; the cost per particle is what is compared. Other
scenario settings: ``--set KEY=VALUE`` (repeatable, as ``vortexhub run --set``). The first
step compiles or loads the numba kernels and is not timed. ``--baseline`` steps a second wing
with the numerics the issue's figures were measured with (``BASELINE_SETS``: a fresh ∇u for the
relaxation, FMM 1e-4) beside the first, their steps alternating, and prints the ratio.
"""

from __future__ import annotations

import argparse
import os
import platform
import re
import subprocess
import time

import numpy as np

from vortexhub.core.config import load_scenario
from vortexhub.core.config.vehicle import build_vehicle
from vortexhub.core.engine.node import default_state
from vortexhub.core.engine.surfaces import SurfaceCoupling
from vortexhub.core.vpm.field import ParticleField
from vortexhub.core.vpm.solver import VPMSolver

DEFAULT_TARGETS = (10_000, 20_000, 40_000, 80_000, 120_000, 160_000, 200_000)
#: issue 20's target [CPU s per 1000 particles per RK3 step], and the figures it started from
TARGET = 0.05
BASELINE = "0.09-0.12 (issue 20, 8k-120k); 0.115 at 21k with --p-per-step 4 (2026-12-17, load 1.5)"
#: the numerics the issue's figures were measured with, where they differ from today's wing's
BASELINE_SETS = ["engine.vpm.relax_gradient=fresh", "engine.vpm.evaluator.accuracy=1e-4"]


def machine() -> str:
    """CPU model, SIMD flags, cores, numba threads and BLAS threads."""
    model = platform.processor() or "?"
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True, check=False).stdout
        m = re.search(r"Model name:\s*(.+)", out)
        model = m.group(1).strip() if m else model
    except OSError:
        pass
    flags = set()
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("flags"):
                    flags = set(line.split(":", 1)[1].split())
                    break
    except OSError:
        pass
    simd = [f for f in ("avx2", "fma", "avx512f", "avx512dq", "avx512vl") if f in flags]
    import numba
    from threadpoolctl import threadpool_info

    blas = ", ".join(f"{i['internal_api']} {i.get('version')} x{i['num_threads']}"
                     for i in threadpool_info() if i["user_api"] == "blas")
    return (f"CPU: {model}; flags: {' '.join(simd) or 'no avx2/avx512'}; "
            f"{os.cpu_count()} logical cores; numba {numba.threading_layer()} layer, "
            f"{numba.get_num_threads()} threads; BLAS: {blas}")


def load() -> str:
    """The 1-, 5- and 15-minute load averages."""
    try:
        with open("/proc/loadavg") as f:
            return " ".join(f.read().split()[:3])
    except OSError:
        return "?"


def build(sets: list[str]):
    """The swept wing's engine pieces (vehicle, solver, coupling), state, density and step."""
    sc = load_scenario("swept_wing", sets)
    cfg = next(p for p in sc.plugins.values() if p.key_path == "engine").config
    vehicle = build_vehicle(cfg.vehicle)
    solver = VPMSolver(cfg.vpm, ParticleField(), freestream=cfg.freestream_N)
    coupling = SurfaceCoupling(vehicle, cfg.wake, cfg.lattice, cfg.freestream_N, solver)
    return coupling, default_state(cfg), cfg.rho or 1.225, sc.run.dt


class Run:
    """One swept-wing engine (``build(sets)``) stepping on; ``step`` times one engine step."""

    def __init__(self, sets: list[str]):
        self.coupling, self.state0, self.rho, self.dt = build(sets)
        self.field = self.coupling.solver.field
        self.spent = {"wall": 0.0, "cpu": 0.0}
        self.k = 0
        solve = self.coupling.system.solve

        def timed_solve(*args):
            t0, c0 = time.perf_counter(), time.process_time()
            try:
                return solve(*args)
            finally:
                self.spent["wall"] += time.perf_counter() - t0
                self.spent["cpu"] += time.process_time() - c0

        self.coupling.system.solve = timed_solve

    def step(self):
        """(particles before, wall [s], CPU [s], lattice solve wall [s], its CPU [s])."""
        t = self.k * self.dt
        self.spent["wall"] = self.spent["cpu"] = 0.0
        n = self.field.n
        t0, c0 = time.perf_counter(), time.process_time()
        self.coupling.solve(t, self.dt, self.state0.extrapolated(t), rho=self.rho)
        self.coupling.advance(t, self.dt)
        w, c = time.perf_counter() - t0, time.process_time() - c0
        self.k += 1
        return n, w, c, self.spent["wall"], self.spent["cpu"]


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--max-particles", type=int, default=40_000)
    ap.add_argument("--targets", type=str, default=None,
                    help="comma-separated particle counts (default: 10k, 20k, 40k, 80k, "
                         "120k, 160k, 200k up to --max-particles)")
    ap.add_argument("--samples", type=int, default=2, help="timed steps per target")
    ap.add_argument("--p-per-step", type=int, default=1)
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--baseline", action="store_true",
                    help="also step a second wing with the numerics the issue started from "
                         f"({', '.join(BASELINE_SETS)}), its steps alternating with the "
                         "first's, and print the ratio of their CPU times")
    a = ap.parse_args(argv)
    targets = ([int(t) for t in a.targets.split(",")] if a.targets else
               [t for t in DEFAULT_TARGETS if t <= a.max_particles])
    # RK3 steps (the figure is per RK3 step; the packaged wing ships Euler since the scheme
    # table of docs/theory_fast.md "Scheme choices")
    sets = ["engine.wake.max_length=null", f"engine.wake.p_per_step={a.p_per_step}",
            "engine.vpm.integrator=rk3", *a.set]
    runs = {"now": Run(sets)}
    if a.baseline:
        runs["baseline"] = Run(sets + BASELINE_SETS)
    t_start = time.perf_counter()
    for r in runs.values():
        r.step()  # compiles / loads the kernels
    print(machine())
    print(f"swept wing, unbounded wake, p_per_step {a.p_per_step}, dt {runs['now'].dt:g} s, "
          f"RK3; load {load()}")
    if a.baseline:
        print(f"baseline: the same with {' '.join(BASELINE_SETS)} (the direct sums of the "
              "lattice's probes are float32 in both)")
    print(f"{'':>9} {'particles':>9} {'wall/step':>10} {'cpu/step':>9} {'lattice':>8} "
          f"{'lattice':>8} {'cpu s/1k':>9}  load (1, 5, 15 min)")
    print(f"{'':>9} {'':>9} {'[s]':>10} {'[s]':>9} {'wall %':>8} {'cpu %':>8} {'per RK3':>9}")
    for target in targets:
        for r in runs.values():
            while r.field.n < target:
                r.step()
        rows = {name: [] for name in runs}
        for _ in range(a.samples):
            for name, r in runs.items():  # alternating, so that the load hits both alike
                rows[name].append(r.step())
        per_1k = {}
        for name, samples in rows.items():
            n, w, c, lw, lc = np.array(samples).mean(axis=0)
            per_1k[name] = c / (n / 1000)
            print(f"{name:>9} {n:9.0f} {w:10.3f} {c:9.3f} {100 * lw / w:8.2f} "
                  f"{100 * lc / c:8.2f} {per_1k[name]:9.4f}  {load()}", flush=True)
        if a.baseline:
            print(f"{'ratio':>9} now / baseline CPU per 1k particles: "
                  f"{per_1k['now'] / per_1k['baseline']:.3f}", flush=True)
    print(f"target <= {TARGET} CPU s per 1000 particles per RK3 step; baseline {BASELINE}")
    print(f"{sum(r.k for r in runs.values())} steps in {time.perf_counter() - t_start:.0f} s "
          "wall")


if __name__ == "__main__":
    main()
