"""Checkpoints of the ``jsbsim`` plugin by deterministic replay of the FDM's inputs.

JSBSim has no exact state save: re-initialising an ``FGFDMExec`` from a dump of its property
tree does not restore what is not a property (the Adams-Bashforth derivative histories of
``FGPropagate``, the loads last evaluated, the integrator start-up), so such a restart drifts
from the run it copies. JSBSim itself is deterministic, though: the same model, initial
conditions and sequence of ``set_dt`` / ``set_loads`` / ``step`` calls give the same state to
the last bit. So a checkpoint keeps that sequence (a :class:`Journal` around the adapter, 7
numbers per step) with the plugin's own attributes, and a restore replays it on the freshly
initialised FDM of the new run (JSBSim runs a few hundred thousand steps a second, so this
costs little next to the aero engine).

:class:`vortexhub.plugins.jsbsim.plugin.JSBSimPlugin` wraps its FDM in a :class:`Journal` at
setup and delegates ``checkpoint()`` / ``restore()`` to the functions here.
"""

from __future__ import annotations

import copy
from typing import Any

import numpy as np

__all__ = ["Journal", "checkpoint", "restore"]

_ATTRIBUTES = ("_state", "_start", "_loads", "_any_input_load", "_history", "_CL", "_CD",
               "_t0_ns", "_dt_ns", "message")


class Journal:
    """An FDM adapter (``JSBSimBody``) that records every call that changes its state after
    ``initialize``; every other attribute is the adapter's."""

    def __init__(self, body):
        self.body = body
        self.calls: list[tuple] = []

    def __getattr__(self, name: str) -> Any:
        return getattr(self.body, name)

    def initialize(self, ic):
        """``body.initialize`` (starts a new journal)."""
        self.calls = []
        return self.body.initialize(ic)

    def set_dt(self, dt: float) -> None:
        """``body.set_dt``, recorded."""
        self.body.set_dt(dt)
        self.calls.append(("set_dt", float(dt)))

    def set_loads(self, force_B, moment_B) -> None:
        """``body.set_loads``, recorded."""
        self.body.set_loads(force_B, moment_B)
        self.calls.append(("set_loads", np.array(force_B, dtype=float),
                           np.array(moment_B, dtype=float)))

    def step(self, substeps: int = 1):
        """``body.step``, recorded."""
        state = self.body.step(substeps)
        self.calls.append(("step", int(substeps)))
        return state

    def replay(self, calls: list[tuple]):
        """Apply recorded calls in order (recording them again); the state after the last."""
        state = None
        for call in calls:
            name, args = call[0], call[1:]
            out = getattr(self, name)(*args)
            if name == "step":
                state = out
        return state


def checkpoint(plugin) -> dict:
    """The plugin's state as plain data: the FDM's journal and the plugin's attributes."""
    return {"calls": copy.deepcopy(plugin.fdm.calls),
            "attributes": copy.deepcopy({k: getattr(plugin, k) for k in _ATTRIBUTES
                                         if hasattr(plugin, k)})}


def restore(plugin, state: dict) -> None:
    """Replay a :func:`checkpoint` on a set-up, freshly initialised plugin of the same config.

    Raises
    ------
    NotImplementedError
        If the plugin's FDM has stepped already (JSBSim cannot be rewound).
    RuntimeError
        If the replayed state differs from the saved one (another model or JSBSim build).
    """
    fdm = plugin.fdm
    if fdm.calls:
        raise NotImplementedError(f"plugin '{plugin.name}' (jsbsim): JSBSim cannot be rewound; "
                                  "restore into a freshly started run of the scenario")
    replayed = fdm.replay(state["calls"])
    attrs = copy.deepcopy(state["attributes"])
    saved = attrs.get("_state")
    if replayed is not None and saved is not None and not _same_state(replayed, saved):
        raise RuntimeError(f"plugin '{plugin.name}' (jsbsim): replaying the checkpoint gave "
                           f"another state (t = {replayed.t} s vs {saved.t} s): another model "
                           "or JSBSim build")
    for k, v in attrs.items():
        setattr(plugin, k, v)


def _same_state(a, b) -> bool:
    fields = vars(a)
    return all(np.array_equal(np.asarray(v), np.asarray(getattr(b, k)), equal_nan=True)
               for k, v in fields.items())
