"""The plugin bus: signals, resources, the plugin protocol, wiring, scheduler, failures,
checkpoints and a test harness.

What lives here is generic co-simulation machinery: it knows nothing of aerodynamics, of any
plugin or of any file format beyond its own checkpoint pickle. It may import numpy, the
standard library and the leaf module :mod:`vortexhub.core.units` (unit algebra) only; never
other ``vortexhub.core`` rooms, ``plugins``, ``adapters`` or top-level ``vortexhub`` modules.
The protocol's rules are in :mod:`vortexhub.core.bus.plugin`, the master algorithm in
:mod:`vortexhub.core.bus.scheduler`.
"""

from vortexhub.core.bus.graph import Connection
from vortexhub.core.bus.plugin import Observer, Plugin, PluginSpec, Role, SetupContext, Snapshot
from vortexhub.core.bus.resource import Resource
from vortexhub.core.bus.scheduler import Bus, PluginReport, RunReport
from vortexhub.core.bus.signal import Signal
from vortexhub.core.bus.status import BusBuildError, PluginError, Status, Terminate
from vortexhub.core.bus.time import to_ns, to_s

__all__ = ["Bus", "BusBuildError", "Connection", "Observer", "Plugin", "PluginError",
           "PluginReport", "PluginSpec", "Resource", "Role", "RunReport", "SetupContext", "Signal",
           "Snapshot", "Status", "Terminate", "to_ns", "to_s"]
