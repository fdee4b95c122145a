"""Time per step of the ``jsbsim`` plugin (set_inputs + get_outputs + do_step), and its parts.

Run: ``/work/venv/bin/python benchmarks/jsbsim_step.py [--steps N]``. Prints microseconds per
step for: one raw ``FGFDMExec.run()``; the adapter's lag-free step with changing loads (two
``run()`` calls) and with constant loads (one); the whole plugin cycle with changing loads.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from vortexhub.adapters.jsbsim import JSBSimBody
from vortexhub.adapters.jsbsim_aircraft import RigidBody
from vortexhub.adapters.jsbsim_state import InitialState
from vortexhub.core.bus import SetupContext
from vortexhub.plugins.jsbsim.plugin import JSBSimPlugin


def _per_step(fn, steps: int) -> float:
    fn(10)  # warm up
    t0 = time.perf_counter()
    fn(steps)
    return (time.perf_counter() - t0) / steps * 1e6


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=5000)
    n = ap.parse_args().steps
    body = RigidBody(2.0, np.diag([0.1, 0.2, 0.3]))
    sim = JSBSimBody(body, dt=0.001)
    sim.initialize(InitialState(altitude=5000.0, v_B=(20.0, 0.0, 0.0)))
    rng = np.random.default_rng(0)
    loads = rng.normal(size=(n + 10, 6)) * 0.1

    def raw(k):
        for _ in range(k):
            sim.fdm.run()

    def changing(k):
        for i in range(k):
            sim.set_loads(loads[i, :3], loads[i, 3:])
            sim.step()

    def constant(k):
        for _ in range(k):
            sim.set_loads((0.1, 0.0, 0.0), (0.0, 0.0, 0.0))
            sim.step()

    rows = [("FGFDMExec.run() alone", _per_step(raw, n)),
            ("adapter step, loads change every step (2 runs + read-back)",
             _per_step(changing, n)),
            ("adapter step, constant loads (1 run + read-back)", _per_step(constant, n))]
    sim.close()

    plugin = JSBSimPlugin("fdm", {"mass": {"mass": 2.0, "principal": [0.1, 0.2, 0.3]},
                                  "initial": {"altitude": 5000.0, "v_B": [20.0, 0.0, 0.0]}})
    plugin.setup(SetupContext(dt_ns=1_000_000, steps=n))
    plugin.initialize(0)

    def cycle(k):
        for i in range(k):
            plugin.set_inputs({"aero/force_B": loads[i, :3], "aero/moment_B": loads[i, 3:]})
            plugin.get_outputs()
            plugin.do_step(i * 1_000_000, 1_000_000)

    rows.append(("plugin cycle (set_inputs + get_outputs + do_step)", _per_step(cycle, n)))
    plugin.finalize("completed")
    print(f"jsbsim step timing, {n} steps (jsbsim 1.3, dt = 1 ms):")
    for name, us in rows:
        print(f"  {name:<62s} {us:8.1f} us")


if __name__ == "__main__":
    main()
