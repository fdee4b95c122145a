"""Statuses, the termination request and the errors of the bus."""

from __future__ import annotations

import errno
from enum import IntEnum


class Status(IntEnum):
    """Health of a plugin or a run; the most severe wins (``max``)."""

    OK = 0
    WARNING = 1
    TERMINATE = 2
    FAILED = 3


class Terminate(Exception):  # noqa: N818 - a request, not an error
    """Raised by a plugin to end the run cleanly after the current tick.

    Parameters
    ----------
    message : str
        Why the run ends (shown in the report and in ``summary.json``).
    """


class PluginError(Exception):
    """An exception raised inside a plugin method, with where and when it happened.

    Parameters
    ----------
    plugin : str
        Instance name of the plugin.
    method : str
        Lifecycle method that raised (``setup``, ``get_outputs``, ``do_step`` ...).
    tick : int
        Base tick at which it raised (-1 before the first tick).
    t_ns : int
        Simulation time [ns] at which it raised.
    cause : BaseException
        The original exception (also chained as ``__cause__``).
    """

    def __init__(self, plugin: str, method: str, tick: int, t_ns: int, cause: BaseException):
        self.plugin = plugin
        self.method = method
        self.tick = tick
        self.t_ns = t_ns
        self.cause = cause
        t_s = t_ns / 1e9
        super().__init__(
            f"plugin '{plugin}' failed in {method} at tick {tick} (t = {t_s:.6g} s): "
            f"{type(cause).__name__}: {cause}"
        )


def write_error(exc: BaseException) -> bool:
    """Whether ``exc`` is a file-system write failure (disk full, quota, read-only, denied):
    the bus ends the run FAILED on one, also from an observer."""
    return isinstance(exc, OSError) and exc.errno in (
        errno.ENOSPC, errno.EDQUOT, errno.EROFS, errno.EACCES, errno.EPERM, errno.EFBIG)


class BusBuildError(Exception):
    """The plugin graph cannot be built; ``problems`` lists every reason found."""

    def __init__(self, problems: list[str]):
        self.problems = list(problems)
        super().__init__("cannot build the bus:\n" + "\n".join(f"  - {p}" for p in problems))
