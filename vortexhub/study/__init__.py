"""Parameter studies: ``vortexhub sweep STUDY.yaml`` on dask.distributed (docs/studies.md).

:mod:`~vortexhub.study.schema` (the study file), :mod:`~vortexhub.study.cases` (the design
expanded into cases), :mod:`~vortexhub.study.execute` (one case, one task: ``vortexhub run`` in
a child process), :mod:`~vortexhub.study.results` (record and tables),
:mod:`~vortexhub.study.plots` and :mod:`~vortexhub.study.sweep` (the driver).
"""

from vortexhub.study.cases import Case, expand
from vortexhub.study.schema import Study, load_study
from vortexhub.study.sweep import SweepReport, sweep

__all__ = ["Case", "Study", "SweepReport", "expand", "load_study", "sweep"]
