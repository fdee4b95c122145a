"""Which ∇u the relaxation takes ω from (``engine.vpm.relax_gradient``, core/vpm/solver.py).

``last_stage`` relaxes with the ∇u of the step's last evaluation (FLOWVPM's Euler step, MyVPM's
RK3), ``fresh`` evaluates ∇u once more at the new positions (FLOWVPM's RK3). References: the
evaluation count per step follows from the schemes (Euler 1 stage, Williamson RK3 3, plus one
for ``fresh``); an Euler step with ``last_stage`` is by construction Euler's update followed by
``equations.relax`` with the J of the step's start, to the bit; a thin ring with a Gaussian core
with noise on Γ is realigned with ω by either at about the rate (1 − rlxf) per step and moves
at Saffman's U = Γ/4πR (ln 8R/δ − 0.558); the two agree to O(dt) (0.1 % in speed, the scheme
table's rule in docs/theory_fast.md).
"""

import numpy as np
import pytest

from vortexhub.core.config.vpm import VPMSettings
from vortexhub.core.vpm import equations, evaluate, solver
from vortexhub.core.vpm.field import ParticleField
from vortexhub.core.vpm.init_fields import thin_ring_speed, vortex_ring
from vortexhub.core.vpm.kernels import GAUSSIAN_ERF


def _ring(n_azimuth=32, n_layers=1, seed=None):
    f = ParticleField()
    x, g, s, v = vortex_ring(0.5, 0.05, 1.0, (0, 0, 0), (1, 0, 0), n_azimuth, n_layers)
    if seed is not None:  # misalign Γ from ω so that the relaxation has work to do
        g = g + 0.05 * np.abs(g).max() * np.random.default_rng(seed).normal(size=g.shape)
    f.add(x, g, s, v)
    return f


def _settings(**kw):
    return VPMSettings(evaluator={"mode": "direct"}, **kw)


@pytest.mark.parametrize(("integrator", "gradient", "relax_every", "expected"), [
    ("euler", "fresh", 1, [2, 2]), ("euler", "last_stage", 1, [1, 1]),
    ("rk3", "fresh", 1, [4, 4]), ("rk3", "last_stage", 1, [3, 3]),
    ("rk3", "fresh", 2, [3, 4]), ("euler", "last_stage", 2, [1, 1])])
def test_evaluations_per_step(monkeypatch, integrator, gradient, relax_every, expected):
    calls = []

    def counting(*args, **kwargs):
        calls.append(1)
        return evaluate.evaluate(*args, **kwargs)

    monkeypatch.setattr(solver, "evaluate", counting)
    s = solver.VPMSolver(_settings(integrator=integrator, relax_gradient=gradient,
                                   relax_every=relax_every), _ring(16, 0))
    per_step = []
    for _ in range(2):
        n0 = len(calls)
        s.step(0.01)
        per_step.append(len(calls) - n0)
    assert per_step == expected


def test_euler_last_stage_relaxes_with_the_gradient_of_the_step_start():
    dt, rlxf = 0.01, 0.3
    f0 = _ring(seed=1)
    # by hand: ∇u at the start, Euler's update (no relaxation), then relax with that ∇u
    plain = solver.VPMSolver(_settings(integrator="euler", relaxation="none"), f0.copy())
    u, J = evaluate.evaluate(plain.field, GAUSSIAN_ERF, plain.settings.evaluator)
    plain.step(dt)
    expected = plain.field.gamma.copy()
    equations.relax(plain.field.static, expected, J, rlxf, False)

    last = solver.VPMSolver(_settings(integrator="euler", relax_gradient="last_stage",
                                      rlxf=rlxf), f0.copy())
    last.step(dt)
    np.testing.assert_array_equal(last.field.gamma, expected)
    np.testing.assert_array_equal(last.field.x, plain.field.x)

    fresh = solver.VPMSolver(_settings(integrator="euler", relax_gradient="fresh",
                                       rlxf=rlxf), f0.copy())
    fresh.step(dt)
    # the fresh gradient is taken at the moved particles: a different (O(dt)) result
    assert not np.array_equal(fresh.field.gamma, expected)
    assert fresh.field.gamma == pytest.approx(expected, abs=1e-3 * np.abs(expected).max())


def _misalignment(f, settings):
    """Mean |Γ̂ × ω̂| over the particles, ω = ∇ × u of the field [1]."""
    _, J = evaluate.evaluate(f, GAUSSIAN_ERF, settings.evaluator)
    w = np.c_[J[:, 2, 1] - J[:, 1, 2], J[:, 0, 2] - J[:, 2, 0], J[:, 1, 0] - J[:, 0, 1]]
    c = np.linalg.norm(np.cross(f.gamma, w), axis=1)
    return float(np.mean(c / np.linalg.norm(f.gamma, axis=1) / np.linalg.norm(w, axis=1)))


@pytest.mark.parametrize("integrator", ["euler", "rk3"])
def test_both_gradients_realign_a_noisy_ring_alike(integrator):
    """FLOWVPM's test ring (configs/vortex_ring.yaml: R = 0.7906 m, a = 0.1 R, Γ = 1 m²/s,
    94 × 9 particles) with 30 % noise on Γ, 30 steps of 0.02 s, rlxf 0.3.

    Reference: with ω fixed, each relaxation shrinks the part of Γ across ω by (1 - rlxf), so
    0.7¹⁰ = 0.03 of the misalignment is left after 10 steps; ω moves with Γ, so the test asks
    for 0.1 (measured 0.05 with either gradient), and without relaxation it does not shrink
    at all. The two gradients differ by O(dt): misalignment within 10 % of each other at step
    10, the ring's speed within 0.1 % (the scheme table's rule, docs/theory_fast.md)."""
    radius, core, dt = 0.7906, 0.07906, 0.02
    x, g, sig, v = vortex_ring(radius, core, 1.0, (0, 0, 0), (1, 0, 0), 94, 1)
    g = g + 0.3 * np.abs(g).max() * np.random.default_rng(1).normal(size=g.shape)
    runs = {}
    for name, kw in (("none", {"relaxation": "none"}), ("fresh", {"relax_gradient": "fresh"}),
                     ("last_stage", {"relax_gradient": "last_stage"})):
        f = ParticleField()
        f.add(x, g, sig, v)
        st = _settings(integrator=integrator, formulation="classic", **kw)
        s = solver.VPMSolver(st, f)
        m0 = _misalignment(f, st)
        cent = [f.x[:, 0].mean()]
        for k in range(30):
            s.step(dt)
            cent.append(f.x[:, 0].mean())
            if k == 9:
                m10 = _misalignment(f, st)
        runs[name] = (m10 / m0, np.polyfit(dt * np.arange(31), cent, 1)[0])
    assert runs["none"][0] > 0.9
    for name in ("fresh", "last_stage"):
        assert runs[name][0] < 0.1
    assert runs["last_stage"][0] == pytest.approx(runs["fresh"][0], rel=0.1)
    assert runs["last_stage"][1] == pytest.approx(runs["fresh"][1], rel=1e-3)
    # and the realigned ring moves at about Saffman's speed (5 %: this discretisation, as in
    # tests/integration/test_vpm_fast_equivalence.py)
    theory = thin_ring_speed(radius, core, 1.0, 1, sig[0])
    assert runs["last_stage"][1] == pytest.approx(theory, rel=0.05)
