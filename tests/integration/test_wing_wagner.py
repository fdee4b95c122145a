"""Unsteady lift of a lifting line in the particle wake: impulsive start and pitching.

The published CL (Kutta–Joukowski + the unsteady term of ``engine.lattice.unsteady``, default
``auto``: ``lumped`` for one chordwise panel, the flat plate's apparent mass of the motion
plus the lumped vortex's lead ρ (c/10) dΓ/dt, docs/theory_wing.md "Unsteady lift") against
two analytic 2-D references and an independent UVLM of the same model:

- Wagner's function (R. T. Jones's approximation, φ(s) = 1 - 0.165 exp(-0.0455 s)
  - 0.335 exp(-0.3 s), s = 2 V t / c the distance travelled in semichords) for a flat plate
  started impulsively at α: CL(s) = 2π α φ(s) for t > 0 (the apparent mass of a step is an
  impulse at t = 0 only). A rectangular wing of aspect ratio 40 (80 uniform elements) stands in
  for the plate. Measured (V dt = c/8, the defaults: near wake as filaments, the vortex shed in
  a step 0.25 of the step behind the trailing edge, ``wake.te_offset``): −3.4, −1.9, −2.9,
  −3.5 % at s = 1, 2, 5, 10 (c/16: −3.8, −1.9, −2.8, −2.8 %; the rigid-wake UVLM of
  benchmarks/wing_unsteady.py with the same offset: −3.6, −1.9, −2.7, −3.6 %). With the shed
  vortex on the trailing edge (``te_offset: 0``, a first-order step error) s = 1 is −6.1 % and
  its test a strict expected failure. The lead's 0.1 c is not fitted to this case: it is the
  least-squares fit of the lumped vortex's transfer function to Theodorsen's C(k), checked
  here too.
- A wing pitching about its quarter chord at k = ω c/(2V) = 0.2 (α = 2° sin ωt, AR 20, 40
  elements, V dt = c/4), amplitude and phase of CL over the last cycle of 1.5, against the
  same-model UVLM shedding where the engine does (the issue's check to keep; measured −0.0 %,
  +0.1°) and Theodorsen's circulatory plus non-circulatory lift (measured −3.6 %, +1.0°: the
  AR 20 wing's smaller circulatory lift, the UVLM's own −3.6 %, +0.8°; the 2-D lumped vortex
  is +1.0 %, −0.2°).
Tolerances: 5 % in φ (the issue's); pitch amplitude 3 % and phase 2° against the UVLM, 8 %
and 4° against Theodorsen (2-D: the 3-D wing is 4-6 % below it); the lead's fit within
0.01 c of 0.1 c.
"""

import numpy as np
import pytest
from scipy.special import hankel2

from vortexhub.core.config.engine import LatticeSettings, WakeSettings
from vortexhub.core.config.vehicle import VehicleConfig, build_vehicle
from vortexhub.core.config.vpm import VPMSettings
from vortexhub.core.engine.surfaces import SurfaceCoupling
from vortexhub.core.kinematics.frames import quat_from_euler
from vortexhub.core.kinematics.vehicle import VehicleState
from vortexhub.core.vpm.solver import VPMSolver

C, V = 1.0, 10.0


def _coupling(span, n_span, pivot, shed_starting=True, evaluator="direct"):
    veh = build_vehicle(VehicleConfig(surfaces={"wing": {
        "span": span, "chord": C, "n_span": n_span, "spacing": "uniform",
        "position_B": [pivot, 0.0, 0.0]}}))  # root leading edge `pivot` ahead of the origin
    solver = VPMSolver(VPMSettings(evaluator={"mode": evaluator}))
    return SurfaceCoupling(veh, WakeSettings(shed_starting=shed_starting), LatticeSettings(),
                           (0.0, 0.0, 0.0), solver)


def _require_motion(res):
    """The engine hands the motion to the loads (``lattice_loads(u_motion=...)`` in
    core/engine/surfaces.py): without it ``auto`` is the ring term, wrong for one panel."""
    assert res.loads.w_motion is not None, "SurfaceCoupling does not pass u_motion"


def _wagner(s):
    return 1 - 0.165 * np.exp(-0.0455 * s) - 0.335 * np.exp(-0.3 * s)


@pytest.fixture(scope="module")
def impulsive_start():
    ar, alpha = 40.0, np.radians(2.0)
    dt = C / 8 / V
    coupling = _coupling(ar * C, 80, 0.0)
    q = quat_from_euler([0.0, alpha, 0.0])
    s_all, phi, phi_kj = [], [], []
    for k in range(41):
        st = VehicleState([V * k * dt, 0.0, 0.0], q, [V, 0.0, 0.0], np.zeros(3))
        res = coupling.solve(k * dt, dt, st, rho=1.0)
        qs = 0.5 * V * V * ar * C * C
        phi.append(-res.loads.force.sum(0)[2] / qs / (2 * np.pi * alpha))  # published
        phi_kj.append(-res.loads.f_kj.sum(0)[2] / qs / (2 * np.pi * alpha))
        s_all.append(2 * V * k * dt / C)
        coupling.advance(k * dt, dt)
    return np.array(s_all), np.array(phi), np.array(phi_kj), res


def test_impulsive_start_circulation_rises_like_wagner(impulsive_start):
    """The Kutta–Joukowski part (the lumped vortex's circulation): the unsteady shedding is
    stable at V dt = c/8 (one step late and explicit it would not be) and rises monotonically
    within 0.07 of φ over 3 <= s <= 12 (measured at most 0.029)."""
    s, _, phi_kj, _ = impulsive_start
    window = (s >= 3.0) & (s <= 12.0)
    assert np.max(np.abs(phi_kj[window] - _wagner(s[window]))) < 0.07
    assert np.all(np.diff(phi_kj[s >= 0.5]) > 0.0)


@pytest.mark.parametrize("s_at", [2.0, 5.0, 10.0])
def test_impulsive_start_published_lift_follows_wagner(impulsive_start, s_at):
    s, phi, _, res = impulsive_start
    _require_motion(res)
    i = int(np.argmin(np.abs(s - s_at)))
    assert phi[i] == pytest.approx(_wagner(s[i]), rel=0.05)
    assert np.all(np.diff(phi[s >= 0.5]) > 0.0)  # monotonic rise, no oscillation


#: where the engine puts the vortex shed in a step, in steps behind the trailing edge
TE_OFFSET = getattr(WakeSettings(), "te_offset", 0.0)


@pytest.mark.xfail(TE_OFFSET == 0.0, strict=True,
                   reason="wake.te_offset 0: the shed vortex on the trailing edge, a step error "
                   "at s = 1 (measured -6.1 % at V dt = c/8; -3.4 % at the default 0.25)")
def test_impulsive_start_published_lift_at_one_semichord(impulsive_start):
    """s = 1, where the lumped vortex's own lift is 6-7 % low even in 2-D with a fine step
    (its transfer function's lag, which the lead corrects: 2-D −1.9 %) and where the step
    error of shedding on the trailing edge is largest."""
    s, phi, _, res = impulsive_start
    _require_motion(res)
    i = int(np.argmin(np.abs(s - 1.0)))
    assert phi[i] == pytest.approx(_wagner(s[i]), rel=0.05)


def test_lumped_lead_is_the_fit_to_theodorsen():
    """LUMPED_LEAD against its derivation: the 2-D lumped vortex (bound vortex at c/4, control
    point at 3c/4, a flat wake convected at V) has the transfer function
    C_lv(k) = 1 / (1 + i k e^(ik/2) E1(ik/2)), which agrees with Theodorsen's C(k) to first
    order in k and lags it beyond; (1 + 2 i k ℓ/c) C_lv, the lift ρ V Γ(t + ℓ/V), fits C(k)
    over 0.02 <= k <= 1 in least squares at ℓ = 0.096 c (tolerance 0.01 c). With ℓ = 0.1 c
    the phase error stays within 2.1° and the amplitude within 6.2 % there (without: 9.4°)."""
    from scipy.optimize import minimize_scalar
    from scipy.special import exp1

    from vortexhub.core.aero.forces import LUMPED_LEAD

    ks = np.linspace(0.02, 1.0, 50)
    c_lv = 1.0 / (1.0 + 1j * ks * np.exp(0.5j * ks) * exp1(0.5j * ks))
    ref = _theodorsen(ks)
    fit = minimize_scalar(lambda lead: np.sum(np.abs((1 + 2j * ks * lead) * c_lv / ref - 1) ** 2),
                          bounds=(0.0, 0.3), method="bounded").x
    assert fit == pytest.approx(LUMPED_LEAD, abs=0.01)
    r = (1 + 2j * ks * LUMPED_LEAD) * c_lv / ref
    assert np.max(np.abs(np.degrees(np.angle(r)))) < 2.1
    assert np.max(np.abs(np.abs(r) - 1)) < 0.062
    assert np.max(np.abs(np.degrees(np.angle(c_lv / ref)))) > 9.0  # the lag it corrects


def _theodorsen(k):
    h1, h0 = hankel2(1, k), hankel2(0, k)
    return h1 / (h1 + 1j * h0)


def _cycle_amplitude(t, cl, om):
    """Complex amplitude z of CL = Im(z e^{iωt}) + mean over the last cycle."""
    last = t >= t[-1] - 2 * np.pi / om + 1e-9
    m = np.c_[np.sin(om * t[last]), np.cos(om * t[last]), np.ones(last.sum())]
    a, b, _ = np.linalg.lstsq(m, cl[last], rcond=None)[0]
    return complex(a, b)  # as α = Im(a1 e^{iωt})


def test_pitching_wing_against_uvlm_and_theodorsen():
    from wing_unsteady import uvlm  # benchmarks/ (tests/conftest.py)

    ar, k, a1 = 20.0, 0.2, np.radians(2.0)
    dt = C / 4 / V
    om = 2 * k * V / C
    coupling = _coupling(ar * C, 40, 0.25 * C, evaluator="auto")  # pitch about c/4
    n = int(round(1.5 * 2 * np.pi / om / dt)) + 1
    t = np.arange(n) * dt
    cl = np.empty(n)
    for i, ti in enumerate(t):
        st = VehicleState([V * ti, 0.0, 0.0], quat_from_euler([0.0, a1 * np.sin(om * ti), 0.0]),
                          [V, 0.0, 0.0], np.array([0.0, a1 * om * np.cos(om * ti), 0.0]))
        res = coupling.solve(ti, dt, st, rho=1.0)
        _require_motion(res)
        cl[i] = -res.loads.force.sum(0)[2] / (0.5 * V * V * ar * C * C)
        coupling.advance(ti, dt)
    z = _cycle_amplitude(t, cl, om)
    r = uvlm(lambda tt: a1 * np.sin(om * tt), ar, 40, dt, n, unsteady="lumped",
             te_offset=TE_OFFSET)  # the engine's shedding
    z_uvlm = _cycle_amplitude(r[:, 0], r[:, 1], om)
    assert abs(z) == pytest.approx(abs(z_uvlm), rel=0.03)
    assert np.degrees(np.angle(z / z_uvlm)) == pytest.approx(0.0, abs=2.0)
    # Theodorsen, pitch about the quarter chord (a = -1/2), semichord h = c/2
    h, pa = C / 2, -0.5
    lift = (np.pi * h * h * (V * 1j * om - h * pa * (1j * om) ** 2)
            + 2 * np.pi * V * h * _theodorsen(k) * (V + h * (0.5 - pa) * 1j * om)) * a1
    ref = lift / (0.5 * V * V * C)
    assert abs(z) == pytest.approx(abs(ref), rel=0.08)
    assert np.degrees(np.angle(z / ref)) == pytest.approx(0.0, abs=4.0)
