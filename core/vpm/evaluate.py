"""The one place where the particle field's u and ∇u are evaluated (direct or fast).

Every caller (the VPM solver, the engine's control points, probes) goes through ``evaluate``;
the choice between the O(N²) direct sum (``vortexhub.core.vpm.direct``) and the fast summation
(``vortexhub.core.vpm.fast``) is made here and only here (:func:`choose`), from
``EvaluatorSettings``:

- ``mode="direct"``: always the direct sum.
- ``mode="fast"``: the fast evaluator, at relative accuracy ``accuracy``.
- ``mode="auto"``: fast when targets x sources reach the square of the crossover
  (:func:`crossover_n`: ``crossover_n`` of the settings, or the measured
  ``vortexhub.core.vpm.fast.crossover.CROSSOVER_N``) and both number at least
  ``MIN_FAST_SIDE``, else direct.
- Probes (velocity at points other than the particles, such as the lattice's control points):
  the direct sum up to ``PROBE_DIRECT_PAIRS`` target-source pairs in ``auto`` and ``fast``
  mode too, since a few hundred points against the field cost less as M N pairs than the
  trees over the whole field; above that the rules above apply.

``precision`` picks the pair loops' arithmetic: ``auto`` = direct in float64 (probes outside
``mode: direct`` as the FMM near field: :func:`direct_precision`), the FMM near field and its
M2L as ``vortexhub.core.vpm.fast.fmm.near_precision`` and ``far_precision`` decide;
``float64``/``float32`` for all of them.
"""

from __future__ import annotations

import numpy as np

from vortexhub.core.config.vpm import EvaluatorSettings
from vortexhub.core.vpm import direct
from vortexhub.core.vpm.fast import fmm
from vortexhub.core.vpm.fast.crossover import CROSSOVER_N

__all__ = ["MIN_FAST_SIDE", "PROBE_DIRECT_PAIRS", "choose", "crossover_n", "direct_precision",
           "evaluate"]

#: Fewest targets and fewest sources for which ``auto`` considers the fast evaluator.
MIN_FAST_SIDE = 64
#: Target-source pairs up to which a probe evaluation (points that are not the particles,
#: velocity only) uses the direct sum whatever the mode, except ``direct`` which always does.
PROBE_DIRECT_PAIRS = 50_000_000


def crossover_n(settings: EvaluatorSettings) -> int:
    """Particle count N_c of ``auto``: the settings' ``crossover_n``, else the measured one."""
    if settings.crossover_n is not None:
        return settings.crossover_n
    return CROSSOVER_N


def choose(n_sources: int, settings: EvaluatorSettings, n_targets: int | None = None,
           probes: bool = False) -> str:
    """``"direct"`` or ``"fast"`` for ``n_targets`` points (default: the sources themselves).

    Parameters
    ----------
    n_sources : int
        Number of inducing particles N.
    settings : EvaluatorSettings
    n_targets : int, optional
        Number of evaluation points M (default N, the particles themselves).
    probes : bool
        The targets are points other than the particles (velocity only): up to
        ``PROBE_DIRECT_PAIRS`` pairs they are summed directly in every mode.

    Notes
    -----
    In ``auto`` mode the direct cost grows as M N and the fast one as M + N; the crossover
    N_c was measured with M = N, so the fast evaluator is used when M N >= N_c² and both M and
    N are at least ``MIN_FAST_SIDE`` (a few control points in a large field stay direct).
    """
    m = n_sources if n_targets is None else n_targets
    if settings.mode == "direct" or (probes and m * n_sources <= PROBE_DIRECT_PAIRS):
        return "direct"
    if settings.mode == "fast":
        return "fast"
    nc = crossover_n(settings)
    return "fast" if m * n_sources >= nc * nc and min(m, n_sources) >= MIN_FAST_SIDE \
        else "direct"


def direct_precision(settings: EvaluatorSettings, kernel_id: int, src_sigma,
                     probes: bool) -> str:
    """Arithmetic of a direct sum: the settings' ``precision``, or for ``auto`` float64 —
    except for probes in ``auto`` and ``fast`` mode, which take float32 wherever the FMM's near
    field would (``fmm.near_precision``: Gaussian-erf kernel, ``accuracy >= 1e-4``): the probes'
    ~1e-6 relative error is within that accuracy, and the float32 velocity rows have 2x the
    pair rate. ``mode: direct`` stays float64 (the exact reference)."""
    if settings.precision != "auto":
        return settings.precision
    if not probes or settings.mode == "direct":
        return "float64"
    min_sigma = float(np.min(src_sigma)) if len(src_sigma) else 1.0
    return fmm.near_precision(kernel_id, settings.accuracy, "auto", min_sigma)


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
    probes = targets_x is not None and not gradient
    if choose(len(sx), settings, len(tx), probes=probes) == "fast":
        u, J = fmm.induced_velocity_gradient_fast(
            tx, sx, sg, ss, kernel_id, target_sigma=target_sigma, out_u=out_u, out_J=out_J,
            skip_self=skip_self, accuracy=settings.accuracy, precision=settings.precision)
        return u, (J if gradient else None)
    precision = direct_precision(settings, kernel_id, ss, probes)
    if gradient:
        return direct.induced_velocity_gradient(tx, sx, sg, ss, kernel_id,
                                                target_sigma=target_sigma, out_u=out_u,
                                                out_J=out_J, skip_self=skip_self,
                                                precision=precision)
    u = direct.induced_velocity(tx, sx, sg, ss, kernel_id, target_sigma=target_sigma,
                                out_u=out_u, skip_self=skip_self, precision=precision)
    return u, None
