"""The one place where the particle field's u and ∇u are evaluated (direct or fast).

Every caller (the VPM solver, the engine's control points, probes) goes through ``evaluate``;
the choice between the O(N²) direct sum (``vortexhub.core.vpm.direct``) and the fast summation
(``vortexhub.core.vpm.fast``) is made here and only here, from ``EvaluatorSettings``:

- ``mode="direct"``: always the direct sum.
- ``mode="fast"``: always the fast evaluator, at relative accuracy ``accuracy``.
- ``mode="auto"``: fast when targets x sources exceed the square of the crossover
  (``crossover_n``, or the measured ``vortexhub.core.vpm.fast.CROSSOVER_N``), else direct.

``precision`` picks the pair loops' arithmetic: ``auto`` = direct in float64, the FMM near field
as ``vortexhub.core.vpm.fast.fmm.near_precision`` decides; ``float64``/``float32`` for both.
"""

from __future__ import annotations

import importlib

import numpy as np

from vortexhub.core.config.vpm import EvaluatorSettings
from vortexhub.core.vpm import direct


def _fast_module():
    try:
        return importlib.import_module("vortexhub.core.vpm.fast.fmm")
    except ImportError:
        return None


def crossover_n(settings: EvaluatorSettings) -> int | None:
    """Number of sources above which ``auto`` uses the fast evaluator (None: never)."""
    if settings.crossover_n is not None:
        return settings.crossover_n
    try:
        fast = importlib.import_module("vortexhub.core.vpm.fast")
    except ImportError:
        return None
    return getattr(fast, "CROSSOVER_N", None)


def choose(n_sources: int, settings: EvaluatorSettings, n_targets: int | None = None) -> str:
    """``"direct"`` or ``"fast"`` for ``n_targets`` points (default: the sources themselves).

    In ``auto`` mode the direct cost grows as M N and the fast one as M + N; the crossover
    N_c was measured with M = N, so the fast evaluator is used when M N >= N_c² and both M and
    N are at least 64 (a few control points in a large field stay direct).
    """
    if settings.mode == "direct":
        return "direct"
    if settings.mode == "fast":
        return "fast"
    nc = crossover_n(settings)
    if nc is None:
        return "direct"
    m = n_sources if n_targets is None else n_targets
    return "fast" if m * n_sources >= nc * nc and min(m, n_sources) >= 64 else "direct"


def evaluate(source, kernel_id: int, settings: EvaluatorSettings | None = None,
             targets_x=None, gradient: bool = True, target_sigma=None, out_u=None, out_J=None,
             skip_self: bool = True):
    """Velocity (and gradient) induced by a particle field.

    Parameters
    ----------
    source : ParticleField or tuple (x (N, 3) [m], gamma (N, 3) [m^3/s], sigma (N,) [m])
        The inducing particles (for a field: all of them, free and static).
    kernel_id : int
        ``vortexhub.core.vpm.kernels`` id.
    settings : EvaluatorSettings, optional
        Direct / fast choice and accuracy (defaults: ``EvaluatorSettings()``).
    targets_x : (M, 3) array, optional
        Evaluation points [m]; None = the source particles themselves.
    gradient : bool
        Also return J = ∇u.
    target_sigma : (M,) array, optional
        Target cores for the symmetric pair rule σ_ij = sqrt((σ_i² + σ_j²)/2); None gives
        σ_ij = σ_j.
    out_u, out_J : arrays, optional
        Output buffers (overwritten).

    Returns
    -------
    u : (M, 3) array [m/s]
    J : (M, 3, 3) array [1/s] or None
    """
    settings = settings or EvaluatorSettings()
    if isinstance(source, tuple):
        sx, sg, ss = source
    else:
        sx, sg, ss = source.x, source.gamma, source.sigma
    tx = sx if targets_x is None else targets_x
    if len(sx) == 0:
        m = np.asarray(tx).reshape(-1, 3).shape[0]
        u = np.zeros((m, 3)) if out_u is None else out_u
        u[...] = 0.0
        if not gradient:
            return u, None
        J = np.zeros((m, 3, 3)) if out_J is None else out_J
        J[...] = 0.0
        return u, J
    if choose(len(sx), settings, len(tx)) == "fast":
        fast = _fast_module()
        if fast is None:
            raise RuntimeError("evaluator mode 'fast' asked for, but vortexhub.core.vpm.fast "
                               "is not available")
        u, J = fast.induced_velocity_gradient_fast(
            tx, sx, sg, ss, kernel_id, target_sigma=target_sigma, out_u=out_u, out_J=out_J,
            skip_self=skip_self, accuracy=settings.accuracy, precision=settings.precision)
        return u, (J if gradient else None)
    precision = "float64" if settings.precision == "auto" else settings.precision
    if gradient:
        return direct.induced_velocity_gradient(tx, sx, sg, ss, kernel_id,
                                                target_sigma=target_sigma, out_u=out_u,
                                                out_J=out_J, skip_self=skip_self,
                                                precision=precision)
    u = direct.induced_velocity(tx, sx, sg, ss, kernel_id, target_sigma=target_sigma,
                                out_u=out_u, skip_self=skip_self, precision=precision)
    return u, None
