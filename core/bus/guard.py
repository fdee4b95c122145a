"""Non-finite outputs (issue 18): warned once per signal naming the plugin, or the run ends.

The bus hands every output through :meth:`NonFiniteGuard.check` as it stores it. A float
output holding NaN or an infinity is, per plugin (``plugins.<name>.nonfinite``):

- ``warn`` (default): one warning per signal, ``plugin 'p': output 's' is NaN or infinite at
  tick k (t = ...)``, in ``run.log``; the value goes on the bus and into the log as it is
  (the MCAP logger records NaN/inf as such);
- ``fail``: :class:`NonFiniteOutput` (a :class:`~vortexhub.core.bus.deadline.FatalPluginError`)
  — the run ends FAILED at that tick naming plugin, method, tick and signal, whatever
  ``on_error`` says (a blown-up solution should not run on to exit 0 with null figures).

Cost: one ``np.isfinite(...).all()`` per float output per tick, until the signal was warned.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping

import numpy as np

from vortexhub.core.bus.deadline import FatalPluginError

__all__ = ["NONFINITE", "NonFiniteGuard", "NonFiniteOutput"]

NONFINITE = ("warn", "fail")


class NonFiniteOutput(FatalPluginError):
    """A plugin with ``nonfinite: fail`` returned NaN or an infinity."""


class NonFiniteGuard:
    """Check outputs for NaN/inf (see the module docstring).

    Parameters
    ----------
    policies : Mapping[str, str]
        Plugin name -> ``warn`` or ``fail`` (absent: ``warn``).
    dt_ns : int
        Base step [ns] (for the time in the warning).
    """

    def __init__(self, policies: Mapping[str, str], dt_ns: int):
        self.policies = dict(policies)
        self.dt_ns = int(dt_ns)
        self.warned: set[str] = set()

    def check(self, plugin: str, key: str, arr: np.ndarray, tick: int) -> None:
        """Warn once (``warn``) or raise :class:`NonFiniteOutput` (``fail``)."""
        fail = self.policies.get(plugin) == "fail"
        if (key in self.warned and not fail) or arr.dtype.kind not in "fc" \
                or np.isfinite(arr).all():
            return
        if fail:
            raise NonFiniteOutput(f"output '{key}' is NaN or infinite (plugins.{plugin}."
                                  "nonfinite: fail)")
        self.warned.add(key)
        logging.getLogger(f"vortexhub.{plugin}").warning(
            "plugin '%s': output '%s' is NaN or infinite at tick %d (t = %.6g s)",
            plugin, key, tick, tick * self.dt_ns / 1e9)
