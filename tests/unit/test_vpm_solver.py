"""VPM solver: restart, settings errors, blow-up message, static particles, viscous schemes.

Viscous references: a Gaussian vorticity blob ω = Γ (2πs²)^(-3/2) exp(-r²/2s²) solves
∂ω/∂t = ν∇²ω with s² = s0² + 2νt (the heat kernel), so one Gaussian-erf particle under core
spreading must follow σ² = σ0² + 2νt, and a lattice of particles carrying a wide Gaussian blob
under PSE must match the diffused blob (error budget: PSE is second order in σ/s, here ~1 %).
"""

import numpy as np
import pytest
from pydantic import ValidationError

from vortexhub.core.config.vpm import VPMSettings
from vortexhub.core.vpm import viscous
from vortexhub.core.vpm.field import ParticleField
from vortexhub.core.vpm.init_fields import vortex_ring
from vortexhub.core.vpm.kernels import GAUSSIAN_ERF
from vortexhub.core.vpm.solver import VPMBlowUp, VPMSolver


def _ring_field(n_azimuth=24, n_layers=0):
    f = ParticleField()
    x, g, s, v = vortex_ring(0.5, 0.05, 1.0, (0, 0, 0), (1, 0, 0), n_azimuth, n_layers)
    f.add(x, g, s, v)
    return f


@pytest.mark.parametrize("sfs", ["none", "dynamic"])
def test_restart_is_bit_for_bit(tmp_path, sfs):
    # the dynamic SFS model's Lagrangian averages live in the field's columns, so a restart
    # continues them
    settings = VPMSettings(viscous="core_spreading", nu=1e-3, sfs={"model": sfs})
    a = VPMSolver(settings, _ring_field())
    for _ in range(4):
        a.step(0.02)
    b = VPMSolver(settings, _ring_field())
    for _ in range(2):
        b.step(0.02)
    path = b.field.save(tmp_path / "half")
    c = VPMSolver(settings, ParticleField.load(path))
    assert c.step_count == 2 and c.t_s == pytest.approx(0.04)
    for _ in range(2):
        c.step(0.02)
    for name in ("x", "gamma", "sigma"):
        assert np.array_equal(a.field.view(name), c.field.view(name))


def test_bad_settings_are_clear():
    with pytest.raises(ValidationError, match="needs nu > 0"):
        VPMSettings(viscous="core_spreading")
    with pytest.raises(ValidationError, match="Extra inputs are not permitted"):
        VPMSettings(kernal="gaussian")
    with pytest.raises(ValidationError, match="Input should be 'rk3' or 'euler'"):
        VPMSettings(integrator="rk4")
    with pytest.raises(ValidationError, match="beta"):
        VPMSettings(beta=0.9)
    with pytest.raises(ValueError, match="time step must be > 0"):
        VPMSolver(VPMSettings(), _ring_field()).step(0.0)


def test_blow_up_names_step_and_particle():
    f = ParticleField()
    f.add([[0, 0, 0], [1e-9, 0, 0]], [[0, 0, 1e3], [0, 1e3, 0]], 1e-4)
    s = VPMSolver(VPMSettings(kernel="singular", relaxation="none", integrator="euler"), f)
    with pytest.raises(VPMBlowUp, match=r"VPM blew up at step 1 .*particle"):
        s.step(1.0)


def test_static_particles_induce_but_stay():
    f = _ring_field()
    f.add([[0.0, 0.0, 0.0]], [[0.0, 0.0, 0.01]], 0.05, static=True)
    s = VPMSolver(VPMSettings(), f, freestream=(1.0, 0.0, 0.0))
    x0, g0 = f.x[-1].copy(), f.gamma[-1].copy()
    u_pts = s.induced_velocity(np.array([[0.0, 0.3, 0.0]]))
    s.step(0.01)
    assert np.array_equal(f.x[-1], x0) and np.array_equal(f.gamma[-1], g0)
    assert u_pts.shape == (1, 3)
    # the static particle contributes: removing it changes the induced velocity
    f2 = _ring_field()
    u2 = VPMSolver(VPMSettings(), f2).induced_velocity(np.array([[0.0, 0.3, 0.0]]))
    assert not np.allclose(u_pts, u2)


def test_conservation_few_steps():
    s = VPMSolver(VPMSettings(), _ring_field(40, 1))
    s.step(0.01)
    d0 = s.diagnostics()
    for _ in range(3):
        s.step(0.01)
    d1 = s.diagnostics()
    assert np.max(np.abs(d1["total_vorticity"] - d0["total_vorticity"])) < 1e-14
    assert d1["n"] == s.field.n and d1["max_gamma"] > 0 and d1["enstrophy"] > 0


def test_core_spreading_single_blob():
    nu, s0, dt, n = 2e-3, 0.1, 0.05, 20
    f = ParticleField()
    f.add([[0.0, 0.0, 0.0]], [[0.0, 0.0, 1e-3]], s0)
    s = VPMSolver(VPMSettings(viscous="core_spreading", nu=nu, beta=10.0), f)
    for _ in range(n):
        s.step(dt)
    s2 = s0 ** 2 + 2 * nu * n * dt
    assert f.sigma[0] ** 2 == pytest.approx(s2, rel=1e-6)   # RK3 on dσ/dt = ν/σ
    # the particle's vorticity field equals the analytic diffused Gaussian
    pts = np.array([[0.0, 0.0, 0.0], [0.1, 0.05, 0.0], [0.2, -0.1, 0.1]])
    w = np.empty((3, 3))
    viscous.vorticity_at(pts, f.x.copy(), f.gamma.copy(), f.sigma.copy(), GAUSSIAN_ERF, w)
    r2 = (pts ** 2).sum(1)
    w_ref = 1e-3 * (2 * np.pi * s2) ** -1.5 * np.exp(-r2 / (2 * s2))
    assert np.allclose(w[:, 2], w_ref, rtol=3e-6)


def test_rbf_reset_preserves_vorticity():
    rng = np.random.default_rng(3)
    h = 0.1
    g1 = np.arange(-3, 4) * h
    x = np.stack(np.meshgrid(g1, g1, g1, indexing="ij"), -1).reshape(-1, 3)
    x += rng.normal(scale=0.01, size=x.shape)
    gam = rng.normal(size=x.shape) * 1e-3
    sig = 0.12 * (1.0 + 0.4 * rng.random(len(x)))
    new, info = viscous.rbf_refit(x, gam, sig, 0.12, GAUSSIAN_ERF, tol=1e-4, max_iter=500)
    w_old = np.empty_like(x)
    w_new = np.empty_like(x)
    viscous.vorticity_at(x, x, gam, sig, GAUSSIAN_ERF, w_old)
    viscous.vorticity_at(x, x, new, np.full(len(x), 0.12), GAUSSIAN_ERF, w_new)
    rel = np.linalg.norm(w_new - w_old, axis=0) / np.linalg.norm(w_old, axis=0)
    # the residual CG stops at is exactly the vorticity mismatch at the particles
    assert info["residual"] <= 1e-4 and np.all(rel <= 1.0001e-4)
    assert info["iterations"] < 500


def test_core_spreading_reset_happens():
    f = _ring_field()
    s = VPMSolver(VPMSettings(viscous="core_spreading", nu=0.2, beta=1.2, rbf_tol=1e-4,
                              rbf_max_iter=200), f)
    sig0 = s.sigma0
    resets = 0
    for _ in range(5):
        s.step(0.01)
        resets += s.last_reset_info is not None
    assert resets >= 1 and np.max(f.sigma) < 1.2 * sig0


def test_pse_rate_on_gaussian_blob():
    """PSE with uniform σ is (2ν/σ²)(G_σ * ω - ω) evaluated by lattice quadrature; for a Gaussian
    blob of variance s² the convolution is the Gaussian of variance s² + σ² (exact), and the
    lattice sum of Gaussians of width >= h is spectrally accurate (tolerance 1e-6)."""
    nu, h, s_blob = 0.01, 0.1, 0.3
    sig = h
    g1 = np.arange(-9, 10) * h
    x = np.stack(np.meshgrid(g1, g1, g1, indexing="ij"), -1).reshape(-1, 3)
    vol = np.full(len(x), h ** 3)
    r2 = (x ** 2).sum(1)

    def blob(s2):
        return (2 * np.pi * s2) ** -1.5 * np.exp(-r2 / (2 * s2))

    gam = np.zeros((len(x), 3))
    gam[:, 2] = blob(s_blob ** 2) * vol
    rate = np.empty_like(gam)
    viscous.pse_rate(x, gam, np.full(len(x), sig), vol, nu, rate)
    core = r2 < s_blob ** 2
    ref = nu * 2 / sig ** 2 * (blob(s_blob ** 2 + sig ** 2) - blob(s_blob ** 2))
    got = rate[:, 2] / vol
    assert np.max(np.abs(got[core] - ref[core])) <= 1e-6 * np.max(np.abs(ref))
    assert abs(rate[:, 2].sum()) <= 1e-12 * np.abs(rate[:, 2]).sum()   # conservative
    # and it is ν∇²ω to second order: (σ/s)² = 0.11 -> within 20 % at the centre
    lap = blob(s_blob ** 2) * (r2 / s_blob ** 4 - 3 / s_blob ** 2)
    i0 = np.argmin(r2)
    assert got[i0] == pytest.approx(nu * lap[i0], rel=0.2)
