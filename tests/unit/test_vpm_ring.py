"""Vortex-ring initial fields, the thin-ring theory, and the ring monitor's logic.

References: Kelvin's uniform core U = Γ/4πR (ln 8R/a - 1/4) and Saffman's Gaussian core
U = Γ/4πR (ln 8R/δ - 0.558) for ω ∝ exp(-r²/δ²) (Saffman 1970; Saffman, Vortex Dynamics §10.3);
the linear impulse of a thin ring is Γ π R² along its axis.
"""

import numpy as np
import pytest

from vortexhub.core.bus import Snapshot
from vortexhub.core.vpm.init_fields import (
    cross_section,
    saffman_constant,
    thin_ring_speed,
    vortex_ring,
)
from vortexhub.plugins.monitors.vortex_rings import (
    VortexRingMonitor,
    count_swaps,
    impulse,
    ring_blocks,
    ring_theory,
)


def test_saffman_constant_gaussian_core():
    delta = 0.05
    c = saffman_constant([0.0], [0.0], [1.0], delta / np.sqrt(2))
    assert c + np.log(delta) == pytest.approx(-0.558, abs=5e-4)


def test_saffman_constant_uniform_core():
    # a disc of radius a tiled by 1861 equal-area cells (20 layers), each a narrow blob of the
    # cell size: -> ln(1/a) - 1/4, up to the O((r_l/a)²) smoothing of the rim
    a = 0.1
    r, th, rl = cross_section(a, 20)
    c = saffman_constant(r, th, np.ones_like(r), rl, n_r=4000)
    assert c + np.log(a) == pytest.approx(-0.25, abs=2e-3)


def test_ring_discretisation():
    R, a, G = 0.7906, 0.07906, 1.3
    x, g, s, v = vortex_ring(R, a, G, (1.0, 2.0, 3.0), (0.0, 0.0, 2.0), 50, 2)
    assert len(x) == 50 * (1 + 4 * 2 * 3)
    assert np.allclose(g.sum(0), 0.0, atol=1e-14)
    # impulse ½ Σ x × Γ of a ring: Γ π R² along the axis, to O((a/R)²)
    imp = 0.5 * np.cross(x, g).sum(0)
    assert imp[:2] == pytest.approx([0.0, 0.0], abs=1e-12)
    assert imp[2] == pytest.approx(G * np.pi * R ** 2, rel=2 * (a / R) ** 2)
    # every particle carries the same circulation share: |Γ_p| / arc length = Γ / 25
    r_perp = np.linalg.norm(x[:, :2] - [1.0, 2.0], axis=1)
    assert np.allclose(np.linalg.norm(g, axis=1) / (2 * np.pi * r_perp / 50), G / 25)
    r, th, rl = cross_section(a, 2)
    assert rl == pytest.approx(a / 5) and r.max() == pytest.approx(4 * a / 5)
    with pytest.raises(ValueError, match="0 < core_radius < radius"):
        vortex_ring(0.1, 0.2, 1.0)


def test_monitor_theory_matches_init_theory():
    R, a = 0.7906, 0.07906
    x, g, s, _ = vortex_ring(R, a, 1.0, (0, 0, 0), (1, 0, 0), 94, 1)
    rows = np.hstack([x, g, s[:, None]])
    axis = impulse(rows) / np.linalg.norm(impulse(rows))
    assert ring_theory(rows, axis) == pytest.approx(thin_ring_speed(R, a, 1.0, 1, s[0]),
                                                    rel=3e-3)


def test_swaps_and_blocks():
    assert count_swaps([1.0, 0.5, -0.2, -0.1, 0.0, 0.3, 0.2, -1.0]) == 3
    assert ring_blocks(10, 2) == [slice(0, 5), slice(5, 10)]
    with pytest.raises(ValueError, match="do not split into 3 equal rings"):
        ring_blocks(10, 3)


def test_monitor_on_a_translating_ring():
    """Synthetic snapshots of a ring moving at 0.3 m/s: the monitor measures 0.3."""
    x, g, s, _ = vortex_ring(0.5, 0.05, 1.0, (0, 0, 0), (0, 1, 0), 40, 1)
    mon = VortexRingMonitor("rings", {"n_rings": 1, "skip_fraction": 0.0})
    mon.initialize(0)
    for k in range(5):
        rows = np.hstack([x + [0.0, 0.3 * 0.1 * k, 0.0], g, s[:, None]])
        mon.observe(Snapshot(k, int(k * 1e8), {"aero/particles": rows}, {}, {}))
        mon.observe(Snapshot(k, int(k * 1e8), {"aero/particles": rows}, {}, {}))  # repeat
    out = mon.summary()
    assert out["ring_samples"] == 5
    assert out["ring_speed"] == pytest.approx(0.3, rel=1e-12)
    assert out["ring_speed_theory"] > 0 and out["impulse_drift"] < 1e-12
