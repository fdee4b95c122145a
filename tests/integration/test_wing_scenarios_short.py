"""Short, coarse versions of the heaving-wing and tandem-canard scenarios (default test run).

The full-length checks with their references are in tests/validation/test_wing_scenarios.py;
here the packaged scenarios run with a coarse lattice (12 spanwise elements on the wing) for
about two cycles of the 157 rad/s motion, enough to see the behaviour each one exists for.
"""

import numpy as np
import pytest

from vortexhub.core.bus.harness import Recorder
from vortexhub.core.bus.scheduler import Bus
from vortexhub.core.config import load_scenario


def run_recorded(name: str, overrides=()):
    """Run a packaged scenario's participants (no logger) recording fixed-shape outputs."""
    sc = load_scenario(name, list(overrides) + ["plugins.log.enabled=false",
                                                "engine.vpm.evaluator.mode=direct"])
    plugins = [e.cls(n, e.config) for n, e in sc.plugins.items() if e.role == "participant"]
    rec = Recorder("recorder", [s for p in plugins for s in p.spec().outputs if not s.variable])
    Bus(plugins + [rec], sc.run.dt_ns, sc.run.n_steps).run()
    data = {k: np.array(v) for k, v in rec.records.items()}
    data["t"] = np.arange(sc.run.n_steps + 1) * sc.run.dt_ns * 1e-9
    return data


def test_heaving_wing_short():
    d = run_recorded("heaving_wing", ["engine.vehicle.surfaces.wing.n_span=12",
                                      "run.t_end=0.09"])
    late = d["t"] > 0.02  # half a cycle after the impulsive start
    cl, cd = d["aero/CL"][late], d["aero/CD"][late]
    assert cl.min() > 0.0
    assert cd.min() < 0.0 < cd.max()  # thrust in part of the stroke only
    # the pitch rate is published by the prescribed plugin and seen by the engine
    q = d["vehicle/omega_B"][:, 1]
    assert q.max() == pytest.approx(157.0 * np.radians(1.4), rel=1e-3)


def test_tandem_canard_short():
    d = run_recorded("tandem_canard", ["engine.vehicle.surfaces.wing.n_span=12",
                                       "engine.vehicle.surfaces.canard.n_span=6",
                                       "run.t_end=0.12"])
    # the canard's circulation follows its pitch (zero mean incidence): its CL changes sign
    c = d["aero/canard/CL"][d["t"] > 0.01]
    assert c.min() < 0.0 < c.max()
    eta = d["aero/wing/eta_span"][-1]
    span = d["aero/wing/cl_span"][d["t"] > 0.06]  # once the canard's wake has arrived
    std_in = span[:, np.abs(eta) < 0.3].std(axis=0).mean()
    std_out = span[:, np.abs(eta) > 0.7].std(axis=0).mean()
    assert std_in > std_out
