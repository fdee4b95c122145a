"""vortexhub: unsteady mixed-fidelity aerodynamics (VPM wake) as a co-simulation hub.

The Python front door is the YAML path: the same scenario files (or mappings with the same
keys), the same all-at-once error report, the same run folder as ``vortexhub run``.

```python
import vortexhub

result = vortexhub.run("swept_wing")                    # a packaged scenario, or a file
print(result.figures["CL"], result.run_dir)

sim = vortexhub.Simulation("swept_wing", ["run.steps=10"])
sim.step(5)                                             # five base ticks
print(sim.t, sim["aero/CL"])                            # [s], a signal's value at sim.t
sim.finish()                                            # summary.json in sim.run_dir
```

Public names: :func:`load_scenario`, :func:`check`, :func:`run`, :class:`Simulation`,
:class:`RunResult`, :class:`Scenario`, :class:`ConfigError`. The bus and plugin protocol are in
:mod:`vortexhub.core.bus`; the shared signals in :mod:`vortexhub.core.signals`.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("vortexhub")
except PackageNotFoundError:  # pragma: no cover - running from a bare checkout
    __version__ = "0.0.0"

from vortexhub.numba_cache import use_source_keyed_cache  # noqa: E402

use_source_keyed_cache()  # before any numba function is defined (vortexhub/numba_cache.py)

from vortexhub.core.config import ConfigError, Scenario, load_scenario  # noqa: E402
from vortexhub.rundir import RunResult  # noqa: E402
from vortexhub.runner import check, run  # noqa: E402
from vortexhub.simulation import Simulation  # noqa: E402

__all__ = ["ConfigError", "RunResult", "Scenario", "Simulation", "__version__", "check",
           "load_scenario", "run"]
