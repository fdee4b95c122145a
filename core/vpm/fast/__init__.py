"""Fast summation (numba FMM) of the velocity and velocity gradient of vortex particles.

Public API::

    from vortexhub.core.vpm.fast import induced_velocity_gradient_fast, crossover_n

``induced_velocity_gradient_fast`` has the signature of
``vortexhub.core.vpm.direct.induced_velocity_gradient`` plus ``accuracy``; ``crossover_n()``
is the measured particle count above which it is faster than the direct sum, and
``use_fast(M, N)`` applies it to M targets and N sources. ``induced_velocity_fast`` mirrors
``direct.induced_velocity`` (it computes the gradient too and returns u only).
"""

from vortexhub.core.vpm.fast.crossover import CROSSOVER_N, crossover_n, measure_crossover, use_fast
from vortexhub.core.vpm.fast.fmm import (
    fmm_settings,
    induced_velocity_fast,
    induced_velocity_gradient_fast,
)

__all__ = ["CROSSOVER_N", "crossover_n", "fmm_settings", "induced_velocity_fast",
           "induced_velocity_gradient_fast", "measure_crossover", "use_fast"]
