"""Integrator, relaxation and evaluator choices at equal accuracy: the cost/accuracy table.

Usage: ``python benchmarks/vpm_scheme_choices.py [--scenario swept_wing] [KEY=VALUE ...]``

Runs the scenario (default: the packaged ``swept_wing``, 40 steps) once per variant of the
VPM's numerics (each names its integrator, relaxation gradient and accuracy, so that the rows
do not depend on what the scenario ships) and prints, for each, the lift ``CL`` (the aero
monitor's mean over the last 10 % of the steps), its difference from the reference variant, the
wall and process CPU time and the particle count. The reference is the most accurate variant
here: RK3, relaxation every step with ∇u evaluated afresh at the new positions
(``relax_gradient: fresh``), the direct O(N²) sum (no fast-evaluator error) at the scenario's
step. "last" rows relax with the step's last evaluation of ∇u instead (``relax_gradient:
last_stage``: no extra evaluation). Issue 20's rule: the cheapest variant whose CL is within
0.1 % of the reference is the one to ship. A row with the step halved shows the time-step error
that every variant shares. Each variant runs after a 3-step warm-up (numba compiles once per
process); the logger is off.
"""

from __future__ import annotations

import argparse
import time

from vortexhub.core.config import load_scenario
from vortexhub.runner import run_scenario

FRESH = "engine.vpm.relax_gradient=fresh"
LAST = "engine.vpm.relax_gradient=last_stage"
RK3 = "engine.vpm.integrator=rk3"
EULER = "engine.vpm.integrator=euler"
VARIANTS = {
    "reference: rk3, relax 1, direct": [RK3, "engine.vpm.evaluator.mode=direct", FRESH],
    "rk3, relax 1, FMM 1e-4": [RK3, "engine.vpm.evaluator.accuracy=1e-4", FRESH],
    "rk3, relax 1 last, FMM 1e-4": [RK3, "engine.vpm.evaluator.accuracy=1e-4", LAST],
    "rk3, relax 1, FMM 1e-3": [RK3, "engine.vpm.evaluator.accuracy=1e-3", FRESH],
    "rk3, relax 2, FMM 1e-4": [RK3, "engine.vpm.evaluator.accuracy=1e-4",
                               "engine.vpm.relax_every=2", FRESH],
    "euler, relax 1, FMM 1e-4": [EULER, "engine.vpm.evaluator.accuracy=1e-4", FRESH],
    "euler, relax 1 last, FMM 1e-4": [EULER, "engine.vpm.evaluator.accuracy=1e-4", LAST],
    "euler, relax 1, FMM 1e-3": [EULER, "engine.vpm.evaluator.accuracy=1e-3", FRESH],
    "euler, relax 1 last, FMM 1e-3": [EULER, "engine.vpm.evaluator.accuracy=1e-3", LAST],
    "euler, relax 2, FMM 1e-3": [EULER, "engine.vpm.evaluator.accuracy=1e-3",
                                 "engine.vpm.relax_every=2", FRESH],
    "rk3, relax 1, FMM 1e-4, dt/2": [RK3, "engine.vpm.evaluator.accuracy=1e-4", "run.dt/2",
                                     FRESH],
    "euler, relax 1 last, FMM 1e-3, dt/2": [EULER, "engine.vpm.evaluator.accuracy=1e-3",
                                            "run.dt/2", LAST],
}
COMMON = ["plugins.log.enabled=false", "plugins.vtk.enabled=false"]


def _sets(scenario: str, variant: list[str], extra: list[str]) -> list[str]:
    """Overrides of one variant; ``run.dt/2`` halves the step and doubles the steps."""
    out = []
    for s in variant:
        if s == "run.dt/2":
            base = load_scenario(scenario, extra)
            out += [f"run.dt={base.run.dt / 2}", f"run.steps={2 * base.run.steps}"]
        else:
            out.append(s)
    return out + COMMON + extra


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="swept_wing")
    ap.add_argument("overrides", nargs="*", help="KEY=VALUE for every variant")
    args = ap.parse_args()
    rows = []
    for name, variant in VARIANTS.items():
        sets = _sets(args.scenario, variant, args.overrides)
        run_scenario(load_scenario(args.scenario, sets + ["run.steps=3"]),
                     out=f"runs/bench-schemes-warmup-{len(rows)}", force=True)
        scenario = load_scenario(args.scenario, sets)
        t0, c0 = time.perf_counter(), time.process_time()
        res = run_scenario(scenario, out=f"runs/bench-schemes-{len(rows)}", force=True)
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        fig = res.summary["figures"]
        rows.append((name, res.summary["status"], fig.get("CL"), wall, cpu,
                     fig.get("n_particles")))
    cl_ref = rows[0][2]
    print(f"{args.scenario}: {'variant':<32} {'status':<7} {'CL':>8} {'dCL %':>7} "
          f"{'wall s':>7} {'CPU s':>7} {'CPU x':>6} {'particles':>9}")
    for name, status, cl, wall, cpu, n in rows:
        print(f"{'':<{len(args.scenario) + 2}}{name:<32} {status:<7} {cl:8.5f} "
              f"{100 * (cl / cl_ref - 1):+7.3f} {wall:7.1f} {cpu:7.1f} "
              f"{cpu / rows[0][4]:6.2f} {n:9.0f}")


if __name__ == "__main__":
    main()
