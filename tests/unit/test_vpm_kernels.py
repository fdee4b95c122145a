"""VPM kernels and the direct sum against independent evaluations.

References: math/scipy for exp, erf and g(ρ); a numpy O(N²) Biot–Savart sum with scipy.special
.erf; central finite differences for ∇u (step 1e-5 m: truncation ~1e-10, round-off ~1e-11
relative, hence the 1e-8 tolerance); the analytic vector potential of one Gaussian particle,
ψ = Γ erf(r/(√2 σ))/(4π r), whose curl (by finite differences) is its velocity.
"""

import math

import numpy as np
import pytest
from scipy.special import erf

from vortexhub.core.vpm import direct, kernels
from vortexhub.core.vpm._approx import exp_neg

KIDS = [kernels.SINGULAR, kernels.GAUSSIAN, kernels.GAUSSIAN_ERF, kernels.WINCKELMANS]


def test_kernel_ids():
    assert kernels.KERNEL_IDS == {"singular": 0, "gaussian": 1, "gaussian_erf": 2,
                                  "winckelmans": 3}
    with pytest.raises(ValueError, match="unknown kernel 'gauss'"):
        kernels.kernel_id_of("gauss")


def test_exp_approximation():
    x = -np.concatenate([np.linspace(0.0, 1.0, 2001), np.linspace(1.0, 700.0, 5001)])
    approx = np.array([exp_neg(v) for v in x])
    # degree-11 Taylor on |r| <= ln2/2 (6e-15) plus rounding of n ln2 (|x| * 1.1e-16)
    assert np.max(np.abs(approx / np.exp(x) - 1.0) / (1e-14 + 2e-16 * np.abs(x))) < 1.0


@pytest.mark.parametrize("kid", KIDS[1:])
def test_pair_q_h_against_g(kid):
    """q = g/r³ and h = (ρ g' - 3 g)/(ρ⁵ σ⁵) from the math-library g, over ρ in [1e-3, 12]."""
    sigma = 0.3
    rho = np.concatenate([np.geomspace(1e-3, 1.0, 300), np.linspace(1.0, 12.0, 600)])
    for r in rho * sigma:
        q, h = kernels.pair_qh(kid, r * r, sigma * sigma, 1.0 / sigma)
        g, dg = kernels.g_dg(kid, r / sigma)
        q_ref = g / r ** 3
        h_ref = ((r / sigma) * dg - 3.0 * g) / (r / sigma) ** 5 / sigma ** 5
        # the reference g = erf(.) - (.) computed with math.erf has an absolute error of a few
        # eps, i.e. q_ref is off by ~eps/r³ at small ρ: that is the second term
        assert abs(q - q_ref) <= 1e-13 * abs(q_ref) + 4e-16 / r ** 3
        assert abs(q - kernels.pair_q(kid, r * r, sigma * sigma, 1.0 / sigma)) <= 1e-15 * q
        # h enters as h r² next to q: its error is measured against q / r². The math-library
        # reference itself cancels as ρ -> 0 (ρ g' - 3 g ~ ρ⁵), so h is compared for ρ >= 0.05
        if r / sigma >= 0.05:
            assert abs(h - h_ref) <= 1e-12 * (abs(h_ref) + q_ref / r ** 2)


def test_zeta_integrates_to_g():
    for kid in KIDS[1:]:
        for rho in (0.5, 1.0, 2.0, 4.0):
            t = np.linspace(0.0, rho, 4001)
            z = np.array([kernels.zeta(kid, v) for v in t])
            g_num = 4.0 * math.pi * np.trapezoid(z * t * t, t)
            assert g_num == pytest.approx(kernels.g_dg(kid, rho)[0], rel=1e-6)


def _reference_u(kid, t, x, gam, sig):
    d = t[:, None, :] - x[None, :, :]
    r = np.linalg.norm(d, axis=2)
    rho = r / sig[None, :]
    with np.errstate(all="ignore"):
        if kid == kernels.GAUSSIAN_ERF:
            g = erf(rho / np.sqrt(2)) - np.sqrt(2 / np.pi) * rho * np.exp(-rho ** 2 / 2)
        elif kid == kernels.GAUSSIAN:
            g = -np.expm1(-rho ** 3)
        elif kid == kernels.WINCKELMANS:
            g = rho ** 3 * (rho ** 2 + 2.5) / (rho ** 2 + 1) ** 2.5
        else:
            g = np.ones_like(r)
        q = np.where(r > 0, g / r ** 3, 0.0)
    return -1.0 / (4 * np.pi) * np.einsum("ij,ijk->ik", q, np.cross(d, gam[None, :, :]))


@pytest.fixture(scope="module")
def cloud():
    rng = np.random.default_rng(1)
    n = 300
    return (rng.normal(size=(n, 3)), rng.normal(size=(n, 3)), 0.1 + 0.3 * rng.random(n),
            rng.normal(size=(60, 3)))


@pytest.mark.parametrize("kid", KIDS)
def test_direct_velocity_and_gradient(kid, cloud):
    x, gam, sig, t = cloud
    u, J = direct.induced_velocity_gradient(t, x, gam, sig, kid)
    ref = _reference_u(kid, t, x, gam, sig)
    assert np.max(np.abs(u - ref)) <= 1e-12 * np.max(np.abs(ref))
    assert np.array_equal(direct.induced_velocity(t, x, gam, sig, kid), u) or \
        np.max(np.abs(direct.induced_velocity(t, x, gam, sig, kid) - u)) <= 1e-14 * np.max(
            np.abs(u))
    h = 1e-5
    for b in range(3):
        e = np.zeros(3)
        e[b] = h
        fd = (_reference_u(kid, t + e, x, gam, sig) - _reference_u(kid, t - e, x, gam, sig))
        fd /= 2 * h
        err = np.linalg.norm(J[:, :, b] - fd) / np.linalg.norm(J)
        assert err < 1e-8


def test_pairwise_core_rule(cloud):
    x, gam, sig, _ = cloud
    tsig = np.full(5, 0.2)
    t = x[:5] + 0.01
    u, J = direct.induced_velocity_gradient(t, x, gam, sig, kernels.GAUSSIAN_ERF,
                                            target_sigma=tsig)
    for i in range(5):
        s_ij = np.sqrt((tsig[i] ** 2 + sig ** 2) / 2)
        ref = _reference_u(kernels.GAUSSIAN_ERF, t[i:i + 1], x, gam, s_ij)
        assert np.max(np.abs(u[i] - ref[0])) <= 1e-12 * np.max(np.abs(ref))


def test_self_pair_rule():
    x = np.zeros((1, 3))
    gam = np.array([[0.0, 0.0, 2.0]])
    sig = np.array([0.5])
    u, J = direct.induced_velocity_gradient(x, x, gam, sig, kernels.GAUSSIAN_ERF)
    assert np.all(u == 0.0) and np.all(J == 0.0)
    u, J = direct.induced_velocity_gradient(x, x, gam, sig, kernels.GAUSSIAN_ERF,
                                            skip_self=False)
    # r -> 0 limit: q(0) = G(0)/σ³ with G(0) = √(2/π)/3, J_ab = -q(0) ε_abc Γ_c / 4π
    q0 = math.sqrt(2 / math.pi) / 3 / 0.5 ** 3
    assert J[0, 0, 1] == pytest.approx(-q0 * 2.0 / (4 * math.pi), rel=1e-13)
    assert J[0, 1, 0] == pytest.approx(q0 * 2.0 / (4 * math.pi), rel=1e-13)
    assert np.all(u == 0.0)


def test_single_gaussian_particle_analytic_potential():
    """u = ∇ × ψ, ψ = Γ erf(r/√2σ)/(4πr): the analytic field of one Gaussian-erf particle."""
    gam = np.array([0.3, -0.7, 1.1])
    sig = 0.25
    xp = np.array([[0.1, 0.2, -0.3]])
    rng = np.random.default_rng(5)
    t = xp + rng.normal(scale=0.4, size=(40, 3))

    def psi(p):
        r = np.linalg.norm(p - xp[0], axis=1)
        return (erf(r / (np.sqrt(2) * sig)) / (4 * np.pi * r))[:, None] * gam

    h = 1e-5
    grad = np.zeros((len(t), 3, 3))  # grad[i, a, b] = ∂ψ_a/∂x_b
    for b in range(3):
        e = np.zeros(3)
        e[b] = h
        grad[:, :, b] = (psi(t + e) - psi(t - e)) / (2 * h)
    curl = np.stack([grad[:, 2, 1] - grad[:, 1, 2], grad[:, 0, 2] - grad[:, 2, 0],
                     grad[:, 1, 0] - grad[:, 0, 1]], axis=1)
    u = direct.induced_velocity(t, xp, gam[None, :], np.array([sig]), kernels.GAUSSIAN_ERF)
    assert np.max(np.abs(u - curl)) <= 1e-8 * np.max(np.abs(u))


def test_bad_inputs_are_reported():
    x = np.zeros((3, 3))
    with pytest.raises(ValueError, match=r"src_gamma must have shape \(3, 3\)"):
        direct.induced_velocity(x, x, np.zeros((2, 3)), np.ones(3), 2)
    with pytest.raises(ValueError, match="src_sigma must be > 0"):
        direct.induced_velocity(x, x, np.ones((3, 3)), np.zeros(3), 2)
    with pytest.raises(ValueError, match="unknown kernel id 7"):
        direct.induced_velocity(x, x, np.ones((3, 3)), np.ones(3), 7)
