"""Direct and fast evaluation give the same vortex ring and the same swept wing (issue 4, item 4).

Reference: the same run with ``engine.vpm.evaluator.mode=direct`` (the O(N²) sum,
``vortexhub.core.vpm.direct``). The fast evaluator (``vortexhub.core.vpm.fast``) promises a
relative L2 error ≤ ``accuracy`` in u (≤ 5 accuracy in ∇u) at every evaluation, so a quantity
integrated over the run that depends linearly on u differs from the direct run by about
``accuracy`` relative to it; the tolerances below are that bound (errors of successive steps
do not add up coherently: the measured differences are 3–1000× smaller).

Each test also checks that the mode asked for is the path that really ran (the evaluator's
entry points are wrapped and counted), so a silent fall-back to the direct sum fails.
"""

import numpy as np
import pytest

from vortexhub.core.config.vpm import EvaluatorSettings, VPMSettings
from vortexhub.core.vpm import direct
from vortexhub.core.vpm.fast import fmm
from vortexhub.core.vpm.field import ParticleField
from vortexhub.core.vpm.init_fields import thin_ring_speed, vortex_ring
from vortexhub.core.vpm.solver import VPMSolver
from vortexhub.runner import run

# FLOWVPM's test ring (configs/vortex_ring.yaml): R = 0.7906 m, a = 0.1 R, Γ = 1 m^2/s
R, A, GAMMA = 0.7906, 0.07906, 1.0
DT = 0.02


@pytest.fixture
def calls(monkeypatch):
    """Count the calls of the direct and the fast evaluator."""
    count = {"direct": 0, "fast": 0}

    def wrap(module, name, key):
        original = getattr(module, name)

        def counted(*args, **kwargs):
            count[key] += 1
            return original(*args, **kwargs)

        monkeypatch.setattr(module, name, counted)

    wrap(direct, "induced_velocity_gradient", "direct")
    wrap(direct, "induced_velocity", "direct")
    wrap(fmm, "induced_velocity_gradient_fast", "fast")
    return count


def run_ring(mode, accuracy, steps, n_azimuth=94):
    """Advance the ring; return (times [s], centroids (steps + 1, 3) [m], final positions)."""
    x, g, s, v = vortex_ring(R, A, GAMMA, (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), n_azimuth, 1)
    field = ParticleField()
    field.add(x, g, s, v)
    settings = VPMSettings(formulation="classic", relaxation="pedrizzetti",
                           evaluator=EvaluatorSettings(mode=mode, accuracy=accuracy))
    solver = VPMSolver(settings, field)
    cent = [field.x.mean(axis=0)]
    for _ in range(steps):
        solver.step(DT)
        cent.append(field.x.mean(axis=0))
    return DT * np.arange(steps + 1), np.array(cent), field.x.copy(), s[0]


def ring_speed(t, cent):
    """Centroid speed along the axis x [m/s], least-squares over the run."""
    return np.polyfit(t, cent[:, 0], 1)[0]


def check_ring(steps, accuracy, calls):
    td, cd, xd, sig = run_ring("direct", accuracy, steps)
    assert calls == {"direct": 4 * steps, "fast": 0}
    tf, cf, xf, _ = run_ring("fast", accuracy, steps)
    assert calls["fast"] == 4 * steps and calls["direct"] == 4 * steps
    ud, uf = ring_speed(td, cd), ring_speed(tf, cf)
    # sanity: the ring moves at about the thin-ring speed (Saffman, the core of these
    # particles; tests/validation/test_vpm_ring.py holds the 2 % check on a longer run)
    assert ud == pytest.approx(thin_ring_speed(R, A, GAMMA, 1, sig), rel=0.05)
    # same speed and same particle positions to within the set accuracy (relative to the
    # distance travelled, the velocity integrated over the run)
    assert uf == pytest.approx(ud, rel=accuracy)
    travel = np.linalg.norm(cd[-1] - cd[0])
    assert np.max(np.linalg.norm(xf - xd, axis=1)) <= accuracy * travel
    return ud, uf, np.max(np.linalg.norm(xf - xd, axis=1)) / travel


@pytest.mark.parametrize("accuracy", [1e-3, 1e-4])
def test_ring_direct_and_fast_agree(accuracy, calls):
    """30 RK3 steps (0.6 s, 0.22 m of travel) of the 846-particle ring."""
    check_ring(30, accuracy, calls)


@pytest.mark.validation
def test_ring_direct_and_fast_agree_long(calls):
    """100 steps, the length of configs/vortex_ring.yaml."""
    check_ring(100, 1e-3, calls)


def wing_figures(mode, steps, accuracy, out):
    """Final CL, CD and particle count of a short configs/swept_wing.yaml run, with RK3 steps
    (three evaluations per step, the relaxation reusing the third's ∇u: the scenario's
    ``relax_gradient: last_stage``; the call counts below expect them)."""
    res = run("swept_wing", [f"run.steps={steps}", "plugins.log.enabled=false",
                             "engine.vpm.integrator=rk3",
                             f"engine.vpm.evaluator.mode={mode}",
                             f"engine.vpm.evaluator.accuracy={accuracy}"], out=out)
    assert res.summary["status"] == "OK"
    f = res.summary["figures"]
    return f["final_CL"], f["final_CD"], f["n_particles"]


def check_wing(steps, accuracy, calls, tmp_path):
    cl_d, cd_d, n_d = wing_figures("direct", steps, accuracy, tmp_path / "direct")
    assert calls["fast"] == 0 and calls["direct"] > 0
    n_direct = calls["direct"]
    cl_f, cd_f, n_f = wing_figures("fast", steps, accuracy, tmp_path / "fast")
    # the wake (every VPM stage: 3 per step) runs on the fast evaluator; the
    # few hundred probe points may stay direct (vortexhub.core.vpm.evaluate.PROBE_DIRECT_PAIRS);
    # since the wake near field, a second direct sum per step: the newest rows' particles at
    # the lattice's points, which core/engine/near_wake.py replaces by filaments
    assert calls["fast"] >= 3 * steps
    assert calls["direct"] - n_direct <= 2 * steps
    # the wake has grown to a few thousand particles, and the lift is the steady one
    # (Weber & Brebner CL = 0.238 at the end of the full run)
    assert n_d > 1000 and 0.2 < cl_d < 0.27
    # the induced velocity at the lifting line is known to `accuracy` relative to the
    # freestream-scale velocity, so CL to `accuracy` relative and the induced drag
    # (CD ~ CL alpha_i) to `accuracy` CL
    assert cl_f == pytest.approx(cl_d, rel=accuracy)
    assert abs(cd_f - cd_d) <= accuracy * abs(cl_d)
    return cl_d, cl_f, cd_d, cd_f


def test_swept_wing_direct_and_fast_agree(calls, tmp_path):
    """15 steps of configs/swept_wing.yaml (3000 particles), at its accuracy 1e-4."""
    check_wing(15, 1e-4, calls, tmp_path)


@pytest.mark.validation
def test_swept_wing_direct_and_fast_agree_long(calls, tmp_path):
    """The full 40 steps of configs/swept_wing.yaml (8000 particles) at accuracy 1e-3."""
    check_wing(40, 1e-3, calls, tmp_path)
