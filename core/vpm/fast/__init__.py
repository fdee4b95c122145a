"""Fast summation (numba FMM) of the velocity and velocity gradient of vortex particles.

Public API::

    from vortexhub.core.vpm.fast import induced_velocity_gradient_fast, CROSSOVER_N

``induced_velocity_gradient_fast`` has the signature of
``vortexhub.core.vpm.direct.induced_velocity_gradient`` plus ``accuracy``; ``CROSSOVER_N`` is
the measured particle count above which it is faster than the direct sum (the choice between
the two is made only in ``vortexhub.core.vpm.evaluate.choose``). ``induced_velocity_fast``
mirrors ``direct.induced_velocity`` (it computes the gradient too and returns u only).
"""

from vortexhub.core.vpm.fast.crossover import CROSSOVER_N, measure_crossover
from vortexhub.core.vpm.fast.fmm import (
    fmm_settings,
    induced_velocity_fast,
    induced_velocity_gradient_fast,
)

__all__ = ["CROSSOVER_N", "fmm_settings", "induced_velocity_fast",
           "induced_velocity_gradient_fast", "measure_crossover"]
