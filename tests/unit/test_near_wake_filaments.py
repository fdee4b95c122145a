"""The newest wake as filaments at the surfaces' own points (``near_field.mode: filaments``).

References: the closed-form velocity of a straight vortex segment (Katz & Plotkin Eq. 2.68,
``Γ/(4π h) (cos θ1 - cos θ2)``) and the Gaussian-erf blob of the direct sum; the tolerance
is the segments' cut-off (ε = 1e-6 of the length: relative ε² l² / |r1 × r2|² ≈ 2e-9 at
these points, 1e-8 allowed). The engine-level check compares a short run of an elliptic wing
with the same-mesh rigid-wake lattice (see ``benchmarks/wing_near_field.py``).
"""

from __future__ import annotations

import numpy as np
import pytest

from vortexhub.core.engine.near_wake import near_wake_correction
from vortexhub.core.vpm import direct
from vortexhub.core.vpm.field import ParticleField
from vortexhub.core.vpm.kernels import KERNEL_IDS

KID = KERNEL_IDS["gaussian_erf"]


def _segment(target, a, b, circ):
    """Closed-form straight segment a -> b of circulation ``circ`` at ``target``."""
    r0, r1, r2 = b - a, target - a, target - b
    h_vec = np.cross(r0, r1)
    h = np.linalg.norm(h_vec) / np.linalg.norm(r0)
    cos1 = r0 @ r1 / (np.linalg.norm(r0) * np.linalg.norm(r1))
    cos2 = r0 @ r2 / (np.linalg.norm(r0) * np.linalg.norm(r2))
    return circ / (4 * np.pi * h) * (cos1 - cos2) * h_vec / np.linalg.norm(h_vec)


def _field():
    f = ParticleField()
    # surface 0, shed at step 5: a filament 0.1 m long along +x, circulation 2 m^2/s
    f.add([[0.05, 0.0, 0.0]], [[0.2, 0.0, 0.0]], 0.2, circulation=2.0, origin=0, born=5)
    # surface 0, shed at step 1 (old), and surface 1, shed at step 5
    f.add([[0.5, 0.0, 0.0]], [[0.2, 0.0, 0.0]], 0.2, circulation=2.0, origin=0, born=1)
    f.add([[0.05, 0.3, 0.0]], [[0.0, 0.1, 0.0]], 0.2, circulation=1.0, origin=1, born=5)
    return f


def test_a_recent_own_particle_is_replaced_by_its_filament():
    f = _field()
    targets = np.array([[-0.05, 0.02, 0.01], [0.0, -0.03, 0.0]])
    corr = near_wake_correction(f, KID, targets, np.array([0, 0]), step=5, rows=4, eps=1e-6)
    x, g, s = f.x[:1], f.gamma[:1], f.sigma[:1]
    blob = direct.induced_velocity(targets, x, g, s, KID)
    for i, t in enumerate(targets):
        fil = _segment(t, np.array([0.0, 0, 0]), np.array([0.1, 0, 0]), 2.0)
        assert corr[i] == pytest.approx(fil - blob[i], rel=1e-8, abs=1e-14)
    # the field plus the correction: the filament for the recent one, the blobs for the rest
    full = direct.induced_velocity(targets, f.x, f.gamma, f.sigma, KID) + corr
    rest = direct.induced_velocity(targets, f.x[1:], f.gamma[1:], f.sigma[1:], KID)
    fil = np.array([_segment(t, np.zeros(3), np.array([0.1, 0, 0]), 2.0) for t in targets])
    assert full == pytest.approx(rest + fil, rel=1e-8, abs=1e-14)


def test_other_surfaces_older_rows_and_static_particles_keep_their_blobs():
    f = _field()
    t = np.array([[-0.05, 0.02, 0.01]])
    # a target of surface 1 sees only surface 1's recent particle corrected
    c1 = near_wake_correction(f, KID, t, np.array([1]), step=5, rows=4, eps=1e-6)
    fil = _segment(t[0], np.array([0.05, 0.25, 0.0]), np.array([0.05, 0.35, 0.0]), 1.0)
    blob = direct.induced_velocity(t, f.x[2:], f.gamma[2:], f.sigma[2:], KID)[0]
    assert c1[0] == pytest.approx(fil - blob, rel=1e-8)
    # four steps later the particle of step 5 is out of the rows: no correction at all
    assert np.all(near_wake_correction(f, KID, t, np.array([0]), step=9, rows=4,
                                       eps=1e-6) == 0.0)
    assert np.any(near_wake_correction(f, KID, t, np.array([0]), step=8, rows=4,
                                       eps=1e-6) != 0.0)
    # particles not shed by a surface (origin -1) are never corrected
    g = ParticleField()
    g.add([[0.05, 0.0, 0.0]], [[0.2, 0.0, 0.0]], 0.2)
    assert np.all(near_wake_correction(g, KID, t, np.array([0]), 5, 4, 1e-6) == 0.0)


def test_a_short_run_with_filaments_nears_the_rigid_lattice():
    """A short run of an elliptic AR 8 wing (12 uniform elements, α = 4°, 12 steps of a
    quarter root chord, a wake of 0.48 spans): CL and the tip strip's cl/CL are nearer the
    same-mesh rigid-wake lattice's than with ``mode: off``, with the same particles. CL is
    compared with the lattice whose legs are as long as the particle wake (the lift settles
    from above over ~1.5 spans); measured: +2.2 % (off +10.5 %), tip cl/CL 1.278 against the
    lattice's 1.287 (off 1.561)."""
    from wing_near_field import run_case

    off = run_case("ell8", "off", 12, "uniform", 0.48, {})
    on = run_case("ell8", "filaments", 12, "uniform", 0.48, {})
    # no extra particles (±2: a node whose trailing strength is zero to round-off sheds or not)
    assert abs(on["n_particles"] - off["n_particles"]) <= 2
    assert abs(on["tip"] - on["tip_lat"]) < 0.25 * abs(off["tip"] - off["tip_lat"])
    def dcl(r):
        return r["CL"] / r["CL_lat_L"] - 1

    assert abs(dcl(on)) < 0.03 and abs(dcl(on)) < abs(dcl(off)) / 3
