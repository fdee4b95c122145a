"""Per-plugin call deadlines: a hung plugin ends the run FAILED, naming plugin, method and tick.

The bus arms a :class:`Watchdog` around every per-tick plugin call (``set_inputs``,
``get_outputs``, ``do_step``, ``observe``; not ``setup``, which may compile kernels) whose
plugin has a deadline [s]. One daemon thread waits for the armed call's deadline:

1. at the deadline, if the call has not returned, it raises :class:`DeadlineExceeded` in the
   thread that made the call (``PyThreadState_SetAsyncExc``): Python code stops at its next
   bytecode, the bus records ``PluginError(plugin, method, tick)`` and ends the run FAILED
   (whatever the plugin's ``on_error``), summarised and finalized as after any failure;
2. native code (a C extension, a compiled loop, an FMU) does not run bytecode and so cannot be
   interrupted this way: if the call still has not returned a grace later (the deadline,
   between 1 and ``grace_s`` = 10 s), the watchdog calls ``on_stuck(plugin, method, tick,
   seconds)`` from its own thread (the runner writes a FAILED ``summary.json`` naming the
   plugin, closes the log and ends the process).

A call that returns disarms the watchdog under a lock and clears an exception raised but not
yet delivered, so a plugin that returns just at its deadline is never hit after it returned.
Cost: a lock and a tuple per call (1.5 µs measured here); the thread looks every 0.1 s (or
a tenth of the shortest deadline).
"""

from __future__ import annotations

import ctypes
import threading
import time
from collections.abc import Callable, Mapping

__all__ = ["DeadlineExceeded", "FatalPluginError", "Watchdog"]

Stuck = Callable[[str, str, int, float], None]


class FatalPluginError(Exception):
    """A failure that ends the run whatever the plugin's ``on_error`` (a hang, a dead child)."""


class DeadlineExceeded(FatalPluginError):  # noqa: N818 - named for what happened
    """A plugin call ran past its deadline (raised in the caller's thread by the watchdog)."""


def _async_raise(ident: int, exc: type[BaseException] | None) -> None:
    ctypes.pythonapi.PyThreadState_SetAsyncExc(ctypes.c_ulong(ident),
                                               ctypes.py_object(exc) if exc else None)


class Watchdog:
    """Arms a deadline per plugin call (see the module docstring).

    Parameters
    ----------
    deadlines : Mapping[str, float]
        Plugin name -> longest call [s]; a plugin not named (or None) has no deadline.
    on_stuck : callable, optional
        ``on_stuck(plugin, method, tick, seconds)`` when a call has not returned ``grace_s``
        after its deadline (native hang). Without it the watchdog only raises.
    grace_s : float
        Longest wait after the deadline before ``on_stuck`` [s]; the wait is the deadline
        itself, between 1 s and this (Python code answers within milliseconds).
    """

    def __init__(self, deadlines: Mapping[str, float | None], on_stuck: Stuck | None = None,
                 grace_s: float = 10.0):
        self.deadlines = {k: float(v) for k, v in deadlines.items() if v}
        self.on_stuck = on_stuck
        self.grace_s = float(grace_s)
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._poll = min(0.1, min(self.deadlines.values(), default=1.0) / 10.0)
        self._armed: tuple | None = None  # (token, plugin, method, tick, ident, t_end)
        self._fired = False
        self._token = 0
        self._thread: threading.Thread | None = None

    def __bool__(self) -> bool:
        return bool(self.deadlines)

    def arm(self, plugin: str, method: str, tick: int, timed: bool = True) -> None:
        """Start the clock of one call of ``plugin`` (without a deadline, or not ``timed``:
        only remembered, for :meth:`current`)."""
        limit = self.deadlines.get(plugin) if timed else None
        with self._lock:
            self._token += 1
            self._armed = (self._token, plugin, method, tick, threading.get_ident(),
                           float("inf") if limit is None else time.monotonic() + limit)
            self._fired = False
        if self._thread is None and limit is not None:
            self._thread = threading.Thread(target=self._watch, name="vortexhub-deadline",
                                            daemon=True)
            self._thread.start()

    def disarm(self) -> bool:
        """Stop the clock (idempotent); True if the deadline had fired for this call."""
        with self._lock:
            armed, fired = self._armed, self._fired
            self._armed, self._fired = None, False
            if armed is not None and fired:
                _async_raise(armed[4], None)  # an exception not yet delivered: cleared
            return armed is not None and fired

    def current(self) -> tuple[str, str, int] | None:
        """``(plugin, method, tick)`` of the plugin call running now, or None (between calls)."""
        armed = self._armed
        return None if armed is None else (armed[1], armed[2], armed[3])

    def close(self) -> None:
        """End the watchdog thread."""
        with self._lock:
            self._armed = None
        self._stop.set()

    def _grace(self, plugin: str) -> float:
        return min(self.grace_s, max(1.0, self.deadlines[plugin]))

    def _watch(self) -> None:
        """Look at the armed call every ``_poll`` seconds (no wake-up per call)."""
        while not self._stop.wait(self._poll):
            stuck = None
            with self._lock:
                if self._armed is None or time.monotonic() < self._armed[5]:
                    continue
                token, plugin, method, tick, ident, t_end = self._armed
                if not self._fired:
                    self._fired = True
                    _async_raise(ident, DeadlineExceeded)
                    self._armed = (token, plugin, method, tick, ident,
                                   t_end + self._grace(plugin))
                    continue
                self._armed = None  # still inside the call after the grace: native hang
                stuck = (plugin, method, tick, self.deadlines[plugin] + self._grace(plugin))
            if stuck is not None and self.on_stuck is not None:
                self.on_stuck(*stuck)
