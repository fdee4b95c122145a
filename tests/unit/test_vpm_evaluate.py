"""The single evaluation entry point: dispatch rules and agreement with the direct sum."""

import numpy as np
import pytest
from pydantic import ValidationError

from vortexhub.core.config.vpm import EvaluatorSettings, VPMSettings
from vortexhub.core.vpm import direct
from vortexhub.core.vpm.evaluate import (
    PROBE_DIRECT_PAIRS,
    choose,
    crossover_n,
    direct_precision,
    evaluate,
)
from vortexhub.core.vpm.fast import CROSSOVER_N
from vortexhub.core.vpm.field import ParticleField
from vortexhub.core.vpm.kernels import GAUSSIAN_ERF, WINCKELMANS


def test_choose():
    assert choose(10 ** 7, EvaluatorSettings(mode="direct")) == "direct"
    assert choose(10, EvaluatorSettings(mode="fast")) == "fast"
    assert choose(99, EvaluatorSettings(mode="auto", crossover_n=100)) == "direct"
    assert choose(101, EvaluatorSettings(mode="auto", crossover_n=100)) == "fast"
    # auto: M N >= N_c^2, and at least 64 of each; the measured N_c by default
    auto = EvaluatorSettings(mode="auto")
    n = crossover_n(auto)
    assert n == CROSSOVER_N
    assert choose(2 * n, auto) == "fast" and choose(n // 2, auto) == "direct"
    assert choose(100 * n, auto, n_targets=500) == "fast"
    assert choose(100 * n, auto, n_targets=10) == "direct"
    # probes (points that are not the particles) stay direct up to PROBE_DIRECT_PAIRS pairs
    assert choose(100 * n, auto, n_targets=500, probes=True) == "direct"
    assert choose(10 ** 4, EvaluatorSettings(mode="fast"), n_targets=200, probes=True) == "direct"
    big = PROBE_DIRECT_PAIRS // 200 + 1
    assert choose(big, auto, n_targets=200, probes=True) == "fast"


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


def test_precision_is_checked_before_the_run():
    with pytest.raises(ValidationError, match="precision"):
        EvaluatorSettings(precision="float16")
    with pytest.raises(ValidationError, match="float32.*gaussian_erf.*winckelmans"):
        VPMSettings(kernel="winckelmans", evaluator={"precision": "float32"})
    assert VPMSettings(evaluator={"precision": "float32"}).evaluator.precision == "float32"


@pytest.mark.parametrize("mode", ["direct", "fast"])
def test_float32_precision_reaches_the_evaluators(mode):
    # float32 pair loops: same result as float64 to ~1e-6 (their contract, see
    # tests/unit/test_vpm_single.py), and not bit-identical (so the setting did take effect)
    rng = np.random.default_rng(4)
    x, g, s = rng.random((400, 3)), rng.normal(size=(400, 3)), np.full(400, 0.1)
    u64, J64 = evaluate((x, g, s), GAUSSIAN_ERF, EvaluatorSettings(mode=mode, accuracy=1e-6))
    u32, J32 = evaluate((x, g, s), GAUSSIAN_ERF, EvaluatorSettings(mode=mode, accuracy=1e-6,
                                                                  precision="float32"))
    err = np.linalg.norm(u32 - u64) / np.linalg.norm(u64)
    assert 0.0 < err < 1e-5
    assert np.linalg.norm(J32 - J64) / np.linalg.norm(J64) < 1e-5


def test_probes_take_float32_where_the_fmm_near_field_does():
    """Probes (velocity at points that are not the particles) in auto/fast mode use the float32
    rows when the FMM would (Gaussian-erf, accuracy >= 1e-4): ~1e-6 relative error against the
    float64 sum (tests/unit/test_vpm_single.py), far inside the accuracy asked; ``mode:
    direct`` (the reference) and the particles' own evaluation stay float64."""
    sig = np.full(10, 0.1)
    auto = EvaluatorSettings(mode="auto", accuracy=1e-4)
    assert direct_precision(auto, GAUSSIAN_ERF, sig, probes=True) == "float32"
    assert direct_precision(auto, GAUSSIAN_ERF, sig, probes=False) == "float64"
    assert direct_precision(EvaluatorSettings(mode="fast", accuracy=1e-3), GAUSSIAN_ERF, sig,
                            probes=True) == "float32"
    assert direct_precision(EvaluatorSettings(mode="direct"), GAUSSIAN_ERF, sig,
                            probes=True) == "float64"
    assert direct_precision(EvaluatorSettings(accuracy=1e-5), GAUSSIAN_ERF, sig,
                            probes=True) == "float64"
    assert direct_precision(auto, WINCKELMANS, sig, probes=True) == "float64"
    assert direct_precision(auto, GAUSSIAN_ERF, sig * 1e-6, probes=True) == "float64"
    assert direct_precision(EvaluatorSettings(precision="float64"), GAUSSIAN_ERF, sig,
                            probes=True) == "float64"
    rng = np.random.default_rng(5)
    x, g, s = rng.random((400, 3)), rng.normal(size=(400, 3)), np.full(400, 0.05)
    t = rng.random((60, 3))
    u64 = direct.induced_velocity(t, x, g, s, GAUSSIAN_ERF)
    u_auto, _ = evaluate((x, g, s), GAUSSIAN_ERF, auto, targets_x=t, gradient=False)
    u_ref, _ = evaluate((x, g, s), GAUSSIAN_ERF, EvaluatorSettings(mode="direct"), targets_x=t,
                        gradient=False)
    assert np.array_equal(u_ref, u64) and not np.array_equal(u_auto, u64)
    assert np.linalg.norm(u_auto - u64) / np.linalg.norm(u64) < 3e-6
