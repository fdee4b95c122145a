"""Tip- and chord-aware trailing particles (``engine.wake.near_field``, core/aero/shedding.py).

References: the rule itself (docs/theory_wing.md, "Wake near field": per trailing-edge node
``p = clip(ceil(λ|d| / σ_max), p_per_step, max_per_step)``, ``σ_max = f_c c`` or
``min(f_c c, f_s Δs)``, particles of core
``λ|d|/p``), the conservation of the shed circulation (the particles of a node carry
``Γ_node d`` in all, whatever p), and for the short engine run the same-mesh rigid-wake
lattice (straight legs 1000 spans long), towards which shrinking the trailing cores moves the
tip loading.
"""

import numpy as np
import pytest
from pydantic import ValidationError

from vortexhub.core.aero.shedding import near_field_per_step, trailing_particles
from vortexhub.core.config.engine import WakeSettings
from vortexhub.core.engine.node import AeroEngine
from vortexhub.core.kinematics.frames import dcm_from_euler


def test_default_is_filaments_and_bad_settings_are_refused():
    w = WakeSettings()
    assert w.near_field.mode == "filaments" and w.near_field.rows == 4
    assert WakeSettings(sigma=0.01).near_field.mode == "filaments"  # any core rule
    nf = WakeSettings(near_field={"mode": "chord"}).near_field
    assert (nf.chord_fraction, nf.spacing_fraction, nf.max_per_step) == (0.125, None, 32)
    with pytest.raises(ValidationError, match="fixed 'sigma'"):
        WakeSettings(sigma=0.01, near_field={"mode": "chord"})
    with pytest.raises(ValidationError, match="max_per_step"):
        WakeSettings(p_per_step=4, near_field={"mode": "chord", "max_per_step": 2})
    with pytest.raises(ValidationError):
        WakeSettings(near_field={"mode": "rings"})  # no such mode
    with pytest.raises(ValidationError):
        WakeSettings(near_field={"mode": "chord", "chord_fraction": 0.0})
    with pytest.raises(ValidationError):
        WakeSettings(near_field={"mode": "chord", "spacing": 0.5})  # a misspelt key


def _lattice(n_span=8):
    eng = AeroEngine("aero", {
        "state": {"v_N": [10.0, 0.0, 0.0]},
        "vehicle": {"surfaces": {"wing": {"planform": {"type": "elliptic", "span": 2.0,
                                                       "root_chord": 0.32},
                                          "n_span": n_span, "spacing": "uniform"}}}})
    coupling_nodes = eng.vehicle.surfaces[0].mesh.nodes_B @ dcm_from_euler(
        [0.0, np.radians(4.0), 0.0]).T
    from vortexhub.core.aero.lattice import build_lattice

    m = eng.vehicle.surfaces[0].mesh
    return build_lattice([coupling_nodes], ["wing"], [m.eta_nodes], [m.chord_strip], [True])


def test_particles_per_node_follow_the_rule_and_conserve_circulation():
    lat = _lattice()
    t = lat.te.shape[0]
    gap = np.tile([0.08, 0.0, 0.0], (t, 1))
    lam, fc, fs = 2.0, 0.25, 0.5
    p = near_field_per_step(lat, gap, lam, 1, fc, fs, 1000)
    c, w = lat.strip_chord, lat.strip_width
    c_node = np.r_[c[0], np.minimum(c[:-1], c[1:]), c[-1]]
    w_node = np.r_[w[0], np.minimum(w[:-1], w[1:]), w[-1]]
    sig_max = np.minimum(fc * c_node, fs * w_node)
    assert np.array_equal(p, np.ceil(lam * 0.08 / sig_max).astype(int))
    p_chord = near_field_per_step(lat, gap, lam, 1, fc, None, 1000)
    assert np.array_equal(p_chord, np.ceil(lam * 0.08 / (fc * c_node)).astype(int))
    sigma = lam * 0.08 / p
    assert np.all(sigma <= sig_max * (1 + 1e-12))
    assert p[0] == p[-1] > p[t // 2]  # the narrow tips shed the most
    # bounds
    assert near_field_per_step(lat, gap, lam, 3, 100.0, 100.0, 10).min() == 3
    assert near_field_per_step(lat, gap, lam, 1, 1e-6, 1e-6, 10).max() == 10
    # the particles of a node carry the node's Γ d, spaced by |d|/p, whatever p
    gamma = np.linspace(1.0, 2.0, lat.n_elem)
    x1, g1, l1, _ = trailing_particles(lat, gamma, gap, 1)
    xp, gp, lp, _ = trailing_particles(lat, gamma, gap, p)
    assert xp.shape[0] == p.sum() and gp.shape == xp.shape and lp.shape == (p.sum(),)
    node = np.repeat(np.arange(t), p)
    for i in range(t):
        assert gp[node == i].sum(0) == pytest.approx(g1[i], rel=1e-12, abs=1e-15)
        assert lp[node == i] == pytest.approx(np.full(p[i], 0.08 / p[i]))
        xs = xp[node == i, 0] - lat.te[i, 0]
        assert xs == pytest.approx((np.arange(p[i]) + 0.5) * 0.08 / p[i])
    # a uniform p as an array is the scalar path
    xa, ga, la, _ = trailing_particles(lat, gamma, gap, np.full(t, 2))
    xb, gb, lb, _ = trailing_particles(lat, gamma, gap, 2)
    order = np.lexsort((xb[:, 0], xb[:, 1]))
    order_a = np.lexsort((xa[:, 0], xa[:, 1]))
    assert xa[order_a] == pytest.approx(xb[order]) and ga[order_a] == pytest.approx(gb[order])


def test_short_run_moves_the_tip_towards_the_rigid_lattice():
    """Elliptic AR 8, 12 uniform elements, α = 4°, 12 steps of a quarter root chord (0.48
    spans of wake): with the near field on, the tip strip's cl/CL and the CL are much closer
    to the same-mesh rigid-wake lattice's than with it off (measured at 12 steps: tip 1.277
    against 1.287, off 1.559; CL +4.0 % against +13.7 % with the one-panel unsteady term
    ``added_mass``, which adds nothing in this steady start; +2.5 % against +12.5 % with the
    ``ring`` term, whose dΓ/dt takes ~1.3 % off while the lift settles from above)."""
    from wing_near_field import run_case

    off = run_case("ell8", "off", 12, "uniform", 0.48, {})
    on = run_case("ell8", "chord", 12, "uniform", 0.48, {})
    assert on["n_particles"] > 3 * off["n_particles"]
    assert abs(on["tip"] - on["tip_lat"]) < 0.25 * abs(off["tip"] - off["tip_lat"])
    assert abs(on["dCL_lat"]) < abs(off["dCL_lat"]) / 3
