"""The drag and unsteady-lift models of ``lattice_loads`` (``engine.lattice.drag`` and
``engine.lattice.unsteady``) on single strips, against their closed forms.

References: simple sweep theory (independence principle) for a yawed strip in a uniform stream:
``cl_n = cl / cos²Λ`` and streamwise ``cd = cd_n(cl_n) cos³Λ``, no spanwise force; the flat
plate's apparent mass ``ρ π c²/4`` per unit span (Theodorsen's non-circulatory lift
``π ρ b² ḧ``). Tolerances: round-off.
"""

import numpy as np
import pytest

from vortexhub.core.aero.forces import lattice_loads
from vortexhub.core.aero.lattice import build_lattice
from vortexhub.core.geometry.airfoil import Polar


def _strip(sweep_deg: float, chord=1.0, width=0.5):
    """One flat strip in the x-y plane (normal +z) whose quarter-chord line is swept back."""
    t = np.tan(np.radians(sweep_deg))
    le = np.array([[0.0, 0.0, 0.0], [-t * width, width, 0.0]])  # body axes: LE -> TE is -x
    nodes = np.stack([le, le + np.array([-chord, 0.0, 0.0])], axis=1)  # (2, 2, 3)
    # the lattice wants the lifting side along the diagonals' cross product: flip if needed
    lat = build_lattice([nodes], ["w"], [np.array([0.0, width])], [np.array([chord])], [True])
    if lat.normal[0, 2] < 0:
        nodes = nodes[::-1]
        lat = build_lattice([nodes], ["w"], [np.array([0.0, width])], [np.array([chord])],
                            [True])
    return lat


_A = np.linspace(-20.0, 20.0, 401)  # [deg]
POLAR = Polar("thin", _A, 2 * np.pi * np.radians(_A), 0.006 + np.radians(_A) ** 2, 0 * _A)


@pytest.mark.parametrize("sweep_deg", [0.0, 30.0, 45.0])
def test_sweep_drag_is_normal_section_polar_times_cos_cubed(sweep_deg):
    lat = _strip(sweep_deg)
    lam = np.radians(sweep_deg)
    v = np.array([[-10.0, 0.0, 0.0]])  # air relative to the strip: from +x (the LE) to -x
    gamma = np.array([0.8])
    loads = lattice_loads(lat, gamma, None, 0.0, v, 1.2, [POLAR], drag="sweep")
    c, width, q = 1.0, 0.5, 0.5 * 1.2 * 100.0
    cl = abs(2 * gamma[0] / (10.0 * c))
    cd_n = POLAR.cd_at(POLAR.alpha_from_cl(cl / np.cos(lam) ** 2))
    f = loads.f_parasitic[0]
    assert -f[0] == pytest.approx(q * c * width * cd_n * np.cos(lam) ** 3, rel=1e-9)
    span = lat.bound_b[0] - lat.bound_a[0]
    assert f @ span == pytest.approx(0.0, abs=1e-12)  # no force along the span line
    strip = lattice_loads(lat, gamma, None, 0.0, v, 1.2, [POLAR])  # default: strip theory
    assert -strip.f_parasitic[0, 0] == pytest.approx(
        q * c * width * POLAR.cd_at(POLAR.alpha_from_cl(cl)), rel=1e-9)
    if sweep_deg == 0.0:
        assert loads.f_parasitic == pytest.approx(strip.f_parasitic, rel=1e-12)


def test_added_mass_of_a_heaving_strip():
    lat = _strip(0.0)
    gamma, prev, dt = np.array([1.0]), np.array([0.5]), 0.01
    n = lat.normal[0]
    u_now = np.array([[-10.0, 0.0, 0.0]]) + 0.3 * n  # normal velocity of the air 0.3 m/s
    w_prev = np.array([0.1])
    loads = lattice_loads(lat, gamma, prev, dt, np.array([[-10.0, 0.0, 0.0]]), 1.2, None,
                          unsteady="added_mass", u_motion=u_now, w_motion_prev=w_prev)
    assert loads.w_motion == pytest.approx([0.3])
    mass = 1.2 * np.pi * 1.0 ** 2 / 4 * 0.5  # ρ π c²/4 Δs
    assert loads.f_unsteady[0] == pytest.approx(mass * (0.3 - 0.1) / dt * n, rel=1e-12)
    # 'lumped' (the default 'auto' for one panel given the motion): plus ρ (0.1 c) Δs dΓ/dt
    lumped = lattice_loads(lat, gamma, prev, dt, np.array([[-10.0, 0.0, 0.0]]), 1.2, None,
                           u_motion=u_now, w_motion_prev=w_prev)
    lead = 1.2 * 0.1 * 1.0 * 0.5 * (1.0 - 0.5) / dt
    assert lumped.f_unsteady[0] == pytest.approx((mass * (0.3 - 0.1) / dt + lead) * n,
                                                 rel=1e-12)
    # 'ring': the lumped (3c/4) dΓ/dt term instead, whatever the motion
    ring = lattice_loads(lat, gamma, prev, dt, np.array([[-10.0, 0.0, 0.0]]), 1.2, None,
                         unsteady="ring", u_motion=u_now, w_motion_prev=w_prev)
    assert ring.f_unsteady[0] == pytest.approx(1.2 * 0.5 / dt * 0.75 * 0.5 * n, rel=1e-12)
    # without the motion, 'auto' is 'ring' (callers that do not pass u_motion keep their terms)
    auto = lattice_loads(lat, gamma, prev, dt, np.array([[-10.0, 0.0, 0.0]]), 1.2, None)
    assert auto.f_unsteady == pytest.approx(ring.f_unsteady, rel=1e-12)


def test_models_per_surface_and_refused_names():
    lat = _strip(30.0)
    v = np.array([[-10.0, 0.0, 0.0]])
    a = lattice_loads(lat, np.array([0.8]), None, 0.0, v, 1.2, [POLAR], drag={"w": "sweep"})
    b = lattice_loads(lat, np.array([0.8]), None, 0.0, v, 1.2, [POLAR], drag="sweep")
    assert a.f_parasitic == pytest.approx(b.f_parasitic, rel=1e-12)
    with pytest.raises(ValueError, match="unknown model"):
        lattice_loads(lat, np.array([0.8]), None, 0.0, v, 1.2, [POLAR], drag="swept")
