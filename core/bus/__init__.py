"""The plugin bus: signals, plugin protocol, wiring, scheduler, failures, test harness."""

from vortexhub.core.bus.graph import Connection
from vortexhub.core.bus.plugin import Observer, Plugin, PluginSpec, Role, SetupContext, Snapshot
from vortexhub.core.bus.scheduler import Bus, PluginReport, RunReport
from vortexhub.core.bus.signal import Signal
from vortexhub.core.bus.status import BusBuildError, PluginError, Status, Terminate
from vortexhub.core.bus.time import to_ns, to_s

__all__ = ["Bus", "BusBuildError", "Connection", "Observer", "Plugin", "PluginError",
           "PluginReport", "PluginSpec", "Role", "RunReport", "SetupContext", "Signal",
           "Snapshot", "Status", "Terminate", "to_ns", "to_s"]
