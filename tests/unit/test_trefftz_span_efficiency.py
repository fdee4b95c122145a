"""``benchmarks/wing_near_field.trefftz_e``: the span efficiency the wing near-field validation
asserts (issue 13's 0.97 <= e <= 1.00).

References: Munk's theorem (a planar wake's induced drag at given lift and span is least for the
elliptic loading, e = 1), so e <= 1 for every loading, to round-off, since the integral is exact;
an independent adaptive quadrature (scipy.integrate.quad, tolerance 1e-10) of the same
piecewise-linear loading's ∫Γ w dy; and the elliptic loading's e -> 1 as the strips refine.
"""

import numpy as np
import pytest
from scipy.integrate import quad
from wing_near_field import trefftz_e


def _strips(n, spacing):
    if spacing == "uniform":
        y = np.linspace(-1.0, 1.0, n + 1)
    else:
        y = np.cos(np.linspace(np.pi, 0.0, n + 1))
    return y, 0.5 * (y[1:] + y[:-1])


def _e_by_quadrature(gamma, y):
    ys = np.r_[y[0], 0.5 * (y[1:] + y[:-1]), y[-1]]
    gs = np.r_[0.0, gamma, 0.0]
    a, b = ys[:-1], ys[1:]
    s = np.diff(gs) / (b - a)

    def gw(t):
        return np.interp(t, ys, gs) * np.sum(s / (2 * np.pi) * np.log(np.abs((t - a) / (t - b))))

    gamma_w = sum(quad(gw, lo, hi, epsabs=1e-13, epsrel=1e-10, limit=200)[0]
                  for lo, hi in zip(a, b, strict=True))
    lift = np.sum(0.5 * (gs[1:] + gs[:-1]) * (b - a))
    return 4 * lift ** 2 / (np.pi * (y[-1] - y[0]) ** 2 * gamma_w)


@pytest.mark.parametrize("spacing", ["uniform", "cosine"])
def test_matches_an_independent_quadrature(spacing):
    y, yc = _strips(24, spacing)
    gamma = np.sqrt(1.0 - yc ** 2) * (1.0 + 0.3 * yc ** 2)
    assert trefftz_e(gamma, y) == pytest.approx(_e_by_quadrature(gamma, y), rel=1e-8)


@pytest.mark.parametrize("spacing", ["uniform", "cosine"])
def test_munk_bound_for_elliptic_and_random_loadings(spacing):
    rng = np.random.default_rng(7)
    for n in (10, 40, 160):
        y, yc = _strips(n, spacing)
        assert trefftz_e(np.sqrt(1.0 - yc ** 2), y) <= 1.0 + 1e-12
        for _ in range(5):
            gamma = np.sqrt(1.0 - yc ** 2) * (1.0 + 0.05 * rng.standard_normal(n))
            assert trefftz_e(gamma, y) <= 1.0 + 1e-12


def test_elliptic_loading_converges_to_one():
    e = [trefftz_e(np.sqrt(1.0 - yc ** 2), y) for y, yc in (_strips(n, "uniform")
                                                               for n in (20, 40, 80, 160))]
    assert all(a < b for a, b in zip(e, e[1:], strict=False))
    assert 1.0 - e[-1] < 2e-3
