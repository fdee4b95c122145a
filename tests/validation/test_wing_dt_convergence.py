"""Time-step convergence of the packaged swept wing (``pytest -m validation``).

Issue 13 item 5: halving the step of ``swept_wing`` (same wake length: twice the steps, and no
other key) changes CL by less than 0.3 % (the issue's tolerance). Reference: the scenario
itself at dt/2 (a self-convergence check; the experiment is in test_wing_weber_sweep.py).
The packaged scenario gives its Pedrizzetti relaxation per unit time
(``engine.vpm.relax_rate``, 142.67 /s: the factor 0.3 per step at the packaged 2.5 ms, 0.163 at
1.25 ms), so dt/2 keeps the relaxation's rate and only the step changes
(docs/theory_wing.md "Time-step convergence": measured +0.09 % that way; +0.55 % with the
factor 0.3 per step at both steps). Two full runs (about 10 s and 50 s on an idle 2-core
machine).
"""

import time

import pytest

import vortexhub
from vortexhub.core.config import load_scenario

pytestmark = pytest.mark.validation


def test_halving_dt_changes_cl_less_than_0p3_percent(tmp_path):
    sc = load_scenario("swept_wing")
    assert sc.engine.vpm.relax_rate is not None, (
        "swept_wing gives its relaxation per step (rlxf): halving run.dt doubles its rate per "
        "unit time; give engine.vpm.relax_rate [1/s]")
    run = sc.run
    cl = {}
    for name, k in (("dt", 1), ("dt2", 2)):
        t0 = time.perf_counter()
        res = vortexhub.run("swept_wing", [f"run.dt={run.dt / k!r}", f"run.steps={k * run.n_steps}",
                                           "plugins.vtk.enabled=false"], out=tmp_path / name)
        cl[name] = float(res.figures["CL"])
        print(f"{name}: dt {run.dt / k:g} s, {k * run.n_steps} steps, CL {cl[name]:.5f}, "
              f"{time.perf_counter() - t0:.0f} s")
    assert abs(cl["dt2"] / cl["dt"] - 1.0) < 0.003
