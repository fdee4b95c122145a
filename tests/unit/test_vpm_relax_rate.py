"""Relaxation per unit time (``engine.vpm.relax_rate``, core/config/vpm.py, core/vpm/solver.py).

Reference: the exact step of dΓ/dt = -k (Γ - |Γ| ω̂) over an interval τ has the factor
1 - exp(-k τ); two applications at dt/2 compose to one at dt, (1 - r½)² = 1 - r (exact to
rounding, 1e-15). The packaged swept wing's 142.67 /s is rlxf 0.3 at 2.5 ms to 1e-6.
"""

import math

import numpy as np
import pytest
from pydantic import ValidationError

from vortexhub.core.config import load_scenario
from vortexhub.core.config.vpm import VPMSettings
from vortexhub.core.vpm.field import ParticleField
from vortexhub.core.vpm.solver import VPMSolver


def test_rate_factor_is_the_exact_step_and_composes():
    s = VPMSettings(relax_rate=142.67)
    assert s.relax_factor(0.0025) == pytest.approx(0.3, abs=1e-6)
    half = s.relax_factor(0.00125)
    assert (1 - half) ** 2 == pytest.approx(1 - s.relax_factor(0.0025), rel=1e-15)
    every2 = VPMSettings(relax_rate=142.67, relax_every=2)
    assert every2.relax_factor(0.00125) == pytest.approx(s.relax_factor(0.0025), rel=1e-15)
    assert VPMSettings(rlxf=0.2).relax_factor(1.0) == 0.2  # per step, whatever the step


def test_rate_and_factor_together_or_without_relaxation_are_refused():
    with pytest.raises(ValidationError, match="rlxf .* relax_rate"):
        VPMSettings(rlxf=0.3, relax_rate=100.0)
    with pytest.raises(ValidationError, match="relax_rate given with relaxation: 'none'"):
        VPMSettings(relaxation="none", relax_rate=100.0)
    with pytest.raises(ValidationError):
        VPMSettings(relax_rate=0.0)


def test_scenario_error_names_the_key():
    with pytest.raises(Exception, match=r"engine\.vpm.*rlxf"):
        load_scenario("vortex_ring", ["engine.vpm.relax_rate=100.0"])  # it gives rlxf: 0.3


def _ring_field():
    rng = np.random.default_rng(3)
    f = ParticleField()
    th = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    x = np.c_[np.cos(th), np.sin(th), np.zeros_like(th)]
    g = 0.1 * np.c_[-np.sin(th), np.cos(th), np.zeros_like(th)] + 0.02 * rng.normal(size=(24, 3))
    f.add(x, g, np.full(24, 0.4))
    return f


def test_solver_uses_the_rate_over_its_step():
    """One step at dt with rlxf r and with relax_rate -ln(1 - r)/dt give the same field."""
    dt, r = 0.01, 0.3
    a = VPMSolver(VPMSettings(rlxf=r, evaluator={"mode": "direct"}), _ring_field())
    b = VPMSolver(VPMSettings(relax_rate=-math.log(1 - r) / dt, evaluator={"mode": "direct"}),
                  _ring_field())
    a.step(dt)
    b.step(dt)
    assert b.field.gamma == pytest.approx(a.field.gamma, rel=1e-12, abs=1e-15)
