"""The subfilter-scale stretching model (``vortexhub.core.vpm.sfs``).

References: the model's definition (Alvarez & Ning 2024; FLOWVPM's ``Estr`` and
``pseudo3level`` procedure) for the identities below, and the direct O(N²) evaluator of the
code for the test-filter gradient change.
"""

import numpy as np
import pytest

from vortexhub.core.config.vpm import SFSSettings, VPMSettings
from vortexhub.core.vpm import direct, sfs
from vortexhub.core.vpm.field import ParticleField
from vortexhub.core.vpm.init_fields import vortex_ring
from vortexhub.core.vpm.kernels import KERNEL_IDS
from vortexhub.core.vpm.solver import VPMSolver

ERF = KERNEL_IDS["gaussian_erf"]


def _blob_field(n=600, seed=0):
    rng = np.random.default_rng(seed)
    f = ParticleField()
    f.add(rng.uniform(0.0, 1.0, (n, 3)), rng.normal(0.0, 1e-3, (n, 3)),
          0.1 * rng.uniform(0.8, 1.2, n))
    _, J = direct.induced_velocity_gradient(f.x, f.x, f.gamma, f.sigma, ERF)
    f.J[...] = J
    return f


@pytest.mark.parametrize("alpha", [0.999, 0.99])
def test_test_filter_gradient_change_matches_two_direct_evaluations(alpha):
    # ΔJ = J(α σ) - J(σ) from the near-field pairs, to first order in 1 - α, against two
    # full direct sums; the cut at RHO_CUT = 4 cores leaves the pairs beyond, whose
    # regularisation weight dg/dρ ρ is 4e-3 of its peak at ρ = 4, and the linearisation
    # leaves O(1 - α): 1 % of max|ΔJ| bounds both.
    f = _blob_field(1500)
    _, J1 = direct.induced_velocity_gradient(f.x, f.x, f.gamma, f.sigma * alpha, ERF)
    ref = J1 - f.J
    order, cells = sfs.cell_list(f.x, sfs.RHO_CUT * f.sigma.max() / sfs.CELLS_PER_CUT)
    dJ = np.zeros_like(ref)
    sfs._gradient_change(f.x[order], f.gamma[order], f.sigma[order], ERF, alpha, *cells,
                         sfs.RHO_CUT, dJ)
    # measured: 0.56 % at α = 0.999 (the cut), 1.36 % at 0.99
    assert np.abs(dJ - ref[order]).max() <= (0.007 + (1.0 - alpha)) * np.abs(ref).max()


def test_uniform_gradient_gives_no_sfs_term():
    # E = Σ ζ (J_p - J_q)ᵀ Γ_q vanishes when every particle sees the same ∇u: no unresolved
    # stretching in a linear velocity field
    f = _blob_field()
    f.J[...] = np.array([[0.1, 2.0, 0.0], [-1.0, 0.3, 0.5], [0.2, 0.0, -0.4]])
    dg = np.zeros((f.n, 3))
    sfs.add_sfs(f, SFSSettings(model="constant", clip_backscatter=False), ERF, True, True, dg)
    # J_pᵀ W_p - Σ w J_qᵀ Γ_q cancels to round-off of either sum
    W = np.abs(f.gamma).sum() * f.sigma.max() ** 3 * sfs.zeta0(ERF) / f.sigma.min() ** 3
    assert np.abs(dg).max() <= 1e-13 * W * np.abs(f.J[0]).max()


def test_pair_sum_matches_its_definition():
    # E_p by a plain double loop over the definition, classic and transposed
    f = _blob_field(200, seed=3)
    z = sfs.zeta0(ERF) * np.exp(-0.5 * (np.linalg.norm(f.x[:, None] - f.x[None], axis=2)
                                        / f.sigma[None]) ** 2) / f.sigma[None] ** 3
    dJ = f.J[:, None] - f.J[None]                            # (p, q, a, b)
    for transposed in (True, False):
        if transposed:
            ref = np.einsum("pq,pqba,qb->pa", z, dJ, f.gamma)
        else:
            ref = np.einsum("pq,pqab,qb->pa", z, dJ, f.gamma)
        settings = SFSSettings(model="constant", C=1.0, clip_backscatter=False)
        dg = np.zeros((f.n, 3))
        sfs.add_sfs(f, settings, ERF, transposed, True, dg)
        # the cut at 4 σ drops ζ weights below exp(-8) = 3e-4 of ζ(0)
        assert f.view("sfs_E") == pytest.approx(ref, abs=1e-3 * np.abs(ref).max())
        expected = -f.sigma[:, None] ** 3 / sfs.zeta0(ERF) * f.view("sfs_E")
        assert dg == pytest.approx(expected, rel=1e-12, abs=1e-30)


@pytest.mark.parametrize("model", ["constant", "dynamic"])
def test_clipped_term_only_removes_enstrophy(model):
    # with backscatter clipping Γ_p · (dΓ_p/dt)_sfs <= 0 for every particle, and the dynamic
    # coefficient stays within [C_min, C_max]
    f = _blob_field(800, seed=1)
    settings = SFSSettings(model=model, C=0.7, C_max=0.8, rlxf=1.0)
    dg = np.zeros((f.n, 3))
    sfs.add_sfs(f, settings, ERF, True, True, dg)
    assert np.all(np.einsum("ij,ij->i", f.gamma, dg) <= 0.0)
    C = f.view("sfs_C")
    assert np.all((C >= 0.0) & (C <= 0.8 + 1e-15))
    assert np.count_nonzero(C) > 0.2 * f.n and np.count_nonzero(dg[:, 0]) > 0


def test_dynamic_coefficient_bounds_and_average():
    # Lagrangian average: with rlxf = 1 the new value alone; the bounds clip |C|
    gamma = np.array([[1.0, 0.0, 0.0]])
    sigma = np.array([1.0])
    dJ = np.zeros((1, 3, 3))
    dJ[0, 0, 0] = 2.0                                        # Γ·(ΔJᵀΓ) = 2
    E = np.zeros((1, 3))
    Et = np.array([[4.0, 0.0, 0.0]])                         # Γ·(E^α - E) = 4
    z0 = sfs.zeta0(ERF)
    num, den, C = np.zeros(1), np.zeros(1), np.zeros(1)
    free = np.ones(1, dtype=bool)
    alpha = 0.9
    sfs._dynamic_coefficient(free, gamma, sigma, dJ, E, Et, True, alpha, z0, 1.0, 0.0, 10.0,
                             num, den, C)
    expected = (3 * alpha - 2) * 2.0 / (4.0 / z0)
    assert C[0] == pytest.approx(expected)
    sfs._dynamic_coefficient(free, gamma, sigma, dJ, E, Et, True, alpha, z0, 1.0, 0.0, 0.01,
                             num, den, C)
    assert C[0] == pytest.approx(0.01)


def test_settings_refuse_a_singular_kernel_and_bad_bounds():
    with pytest.raises(ValueError, match="regularised kernel"):
        VPMSettings(kernel="singular", sfs={"model": "dynamic"})
    with pytest.raises(ValueError, match="C_min"):
        SFSSettings(C_min=0.5, C_max=0.2)


def test_a_resolved_ring_is_left_almost_unchanged():
    # a well-resolved thin ring (overlap 1.5 along and across the core) is a laminar,
    # resolved flow: the dynamic model's dissipation over 20 steps must stay below 1 % of
    # |Γ| (reference: the same run without SFS), while it is not identically zero
    def run(model):
        x, g, s, _ = vortex_ring(1.0, 0.1, 1.0, n_azimuth=60, n_layers=1, sigma_factor=1.5)
        f = ParticleField()
        f.add(x, g, s)
        settings = VPMSettings(relaxation="none", sfs={"model": model},
                               evaluator={"mode": "direct"})
        solver = VPMSolver(settings, f)
        for _ in range(20):
            solver.step(0.01)
        return np.linalg.norm(f.gamma, axis=1).sum()
    base = run("none")
    with_sfs = run("dynamic")
    assert with_sfs < base
    assert abs(with_sfs - base) <= 0.01 * base
