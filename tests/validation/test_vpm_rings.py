"""VPM validation: the shipped ring scenarios, run through the solver (long: validation marker).

- Isolated ring (configs/vortex_ring.yaml): centroid speed within 2 % of Saffman's thin-ring
  formula for the core the particles make (init_fields.saffman_constant; the issue's 2 %).
- Leapfrogging (configs/leapfrog.yaml geometry, inviscid): at least two pass-throughs, total
  vorticity conserved to round-off (the transposed scheme conserves Σ Γ exactly:
  Σ_p Jᵀ_p Γ_p = 0 by antisymmetry of the pair terms), linear impulse within 1 %.
"""

from importlib import resources

import numpy as np
import pytest
import yaml

from vortexhub.core.config.vpm import VPMSettings
from vortexhub.core.vpm.field import ParticleField
from vortexhub.core.vpm.init_fields import vortex_ring
from vortexhub.core.vpm.solver import VPMSolver
from vortexhub.plugins.monitors.vortex_rings import centroid, count_swaps, ring_theory

pytestmark = pytest.mark.validation


def _scenario(name):
    text = resources.files("vortexhub.configs").joinpath(f"{name}.yaml").read_text()
    return yaml.safe_load(text)


def _field(rings):
    f = ParticleField()
    for r in rings:
        kw = {k: v for k, v in r.items() if k != "type"}
        f.add(*vortex_ring(**kw))
    return f


def test_isolated_ring_speed():
    sc = _scenario("vortex_ring")
    f = _field(sc["engine"]["initial_field"])
    s = VPMSolver(VPMSettings(**sc["engine"]["vpm"]), f)
    rows0 = f.as_rows()
    axis = np.array(sc["engine"]["initial_field"][0]["axis"], dtype=float)
    theory = ring_theory(rows0, axis)
    dt, steps = sc["run"]["dt"], sc["run"]["steps"]
    pos = [centroid(rows0) @ axis]
    for _ in range(steps):
        s.step(dt)
        pos.append(centroid(f.as_rows()) @ axis)
    t = np.arange(steps + 1) * dt
    k0 = steps // 4
    speed = np.polyfit(t[k0:], pos[k0:], 1)[0]
    assert abs(speed / theory - 1) < 0.02


def test_leapfrog_inviscid():
    sc = _scenario("leapfrog")
    vpm = dict(sc["engine"]["vpm"], viscous="inviscid", nu=0.0)
    f = _field(sc["engine"]["initial_field"])
    s = VPMSolver(VPMSettings(**vpm), f)
    m = f.n // 2
    axis = np.array([1.0, 0.0, 0.0])
    d0 = s.diagnostics()
    gabs = np.abs(f.gamma).sum()
    sep = []
    for _ in range(sc["run"]["steps"]):
        s.step(sc["run"]["dt"])
        sep.append((centroid(f.as_rows()[m:]) - centroid(f.as_rows()[:m])) @ axis)
    d1 = s.diagnostics()
    assert count_swaps(sep) >= 2
    assert np.max(np.abs(d1["total_vorticity"] - d0["total_vorticity"])) < 1e-13 * gabs
    imp0 = d0["linear_impulse"]
    assert np.linalg.norm(d1["linear_impulse"] - imp0) < 0.01 * np.linalg.norm(imp0)
