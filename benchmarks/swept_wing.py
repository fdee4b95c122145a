"""Wall time, time per step and particle count of the swept-wing cases.

Cases
-----
- ``default``: ``configs/swept_wing.yaml`` as shipped (``vortexhub run swept_wing``).
- ``matched``: the case used to compare unsteady solvers: 40 spanwise elements, 150 steps of
  one chordwise-panel length each (a quarter chord, dt = 2.5 ms at 49.7 m/s), impulsive
  start, the whole wake kept (7.5 m, 3 spans), with the scenario's numerics (Euler steps since
  the scheme table of docs/theory_fast.md, RK3 before; FMM 1e-4,
  relaxation every step). A free-wake unsteady vortex-lattice code in Python (O(N²) free wake
  on one thread) needs about 160 s on this machine for it.
- ``matched_fast``: the same with the numerics chosen for speed at the same lift (see
  ``CASES``).

Both run through the bus (``vortexhub.runner``) without the logger, so the figures include
everything a user pays for except writing the MCAP file. Run::

    python benchmarks/swept_wing.py [default|matched|matched_fast|all] [KEY=VALUE ...]

The first run compiles the numba kernels (cached afterwards); the script runs a 3-step warm-up
first so that compilation is not counted. Figures measured on a shared 2-core machine vary
with the load on it: the CPU time (all threads) is printed next to the wall time; on an
otherwise idle 2-core machine the wall time is about half of it.
"""

from __future__ import annotations

import sys
import time

from vortexhub.core.config import load_scenario
from vortexhub.runner import run_scenario

CASES = {
    "default": [],
    "matched": ["engine.vehicle.surfaces.wing.n_span=40", "run.dt=0.0025", "run.steps=150",
                "engine.wake.shed_starting=true"],
}
# the matched case with numerics chosen for speed at unchanged lift: forward Euler, FMM at
# relative accuracy 1e-2 (order 3), relaxation every second step. Measured on the shared
# machine: CL 0.2383 against 0.2383 with the scenario's then RK3 / 1e-4 / every step (and 0.2357
# without relaxation, which is therefore kept).
CASES["matched_fast"] = CASES["matched"] + ["engine.vpm.integrator=euler",
                                            "engine.vpm.evaluator.accuracy=1e-2",
                                            "engine.vpm.relax_every=2"]
COMMON = ["plugins.log.enabled=false"]


def run_case(name: str, extra: list[str]) -> dict:
    """Run one case; return its figures."""
    sets = CASES[name] + COMMON + extra
    warm = load_scenario("swept_wing", sets + ["run.steps=3"])
    run_scenario(warm, out=f"runs/bench-{name}-warmup")
    scenario = load_scenario("swept_wing", sets)
    t0, c0 = time.perf_counter(), time.process_time()
    res = run_scenario(scenario, out=f"runs/bench-{name}")
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    fig = res.summary["figures"]
    steps = res.summary["steps"]
    return {"case": name, "wall_s": wall, "cpu_s": cpu, "steps": steps,
            "s_per_step": wall / max(steps, 1),
            "n_particles": fig.get("n_particles"), "CL": fig.get("final_CL"),
            "CD": fig.get("final_CD"), "status": res.summary["status"]}


def main(argv: list[str]) -> None:
    which = argv[0] if argv and not argv[0].startswith("--") else "all"
    extra = [a.removeprefix("--set=") for a in argv[1:] if a != "--set"]
    names = list(CASES) if which == "all" else [which]
    print(f"{'case':<8} {'status':<7} {'wall [s]':>9} {'cpu [s]':>8} {'steps':>6} "
          f"{'s/step':>8} {'particles':>10} {'CL':>8} {'CD':>8}")
    for name in names:
        r = run_case(name, extra)
        print(f"{r['case']:<8} {r['status']:<7} {r['wall_s']:9.1f} {r['cpu_s']:8.1f} "
              f"{r['steps']:6d} "
              f"{r['s_per_step']:8.3f} {r['n_particles']:10.0f} {r['CL']:8.4f} {r['CD']:8.5f}")
    print("reference: free-wake UVLM in Python (O(N^2), one thread), matched case ~160 s")


if __name__ == "__main__":
    main(sys.argv[1:])
