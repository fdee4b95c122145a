"""The single evaluation entry point: dispatch rules and agreement with the direct sum."""

import numpy as np
import pytest
from pydantic import ValidationError

from vortexhub.core.config.vpm import EvaluatorSettings
from vortexhub.core.vpm import direct
from vortexhub.core.vpm.evaluate import choose, evaluate
from vortexhub.core.vpm.field import ParticleField
from vortexhub.core.vpm.kernels import GAUSSIAN_ERF


def test_choose():
    assert choose(10 ** 7, EvaluatorSettings(mode="direct")) == "direct"
    assert choose(10, EvaluatorSettings(mode="fast")) == "fast"
    assert choose(99, EvaluatorSettings(mode="auto", crossover_n=100)) == "direct"
    assert choose(101, EvaluatorSettings(mode="auto", crossover_n=100)) == "fast"


def test_evaluate_field_and_arrays_agree_with_direct():
    rng = np.random.default_rng(2)
    x, g, s = rng.random((50, 3)), rng.normal(size=(50, 3)), np.full(50, 0.1)
    f = ParticleField()
    f.add(x, g, s)
    t = rng.random((7, 3))
    settings = EvaluatorSettings(mode="direct")
    u1, J1 = evaluate(f, GAUSSIAN_ERF, settings, targets_x=t)
    u2, J2 = direct.induced_velocity_gradient(t, x, g, s, GAUSSIAN_ERF)
    assert np.array_equal(u1, u2) and np.array_equal(J1, J2)
    u3, none = evaluate((x, g, s), GAUSSIAN_ERF, settings, targets_x=t, gradient=False)
    assert none is None and np.allclose(u3, u2, rtol=1e-13, atol=0)
    u0, J0 = evaluate(ParticleField(), GAUSSIAN_ERF, settings, targets_x=t)
    assert np.all(u0 == 0) and J0.shape == (7, 3, 3)


def test_float32_is_refused_before_the_run():
    # no float32 mode is offered (it was slower here); asking for one is a config error
    with pytest.raises(ValidationError, match="precision"):
        EvaluatorSettings(precision="float32")
