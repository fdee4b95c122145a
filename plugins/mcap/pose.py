"""Where the logger's ``/tf`` takes the vehicle's pose from.

The pose is ``vehicle/position_N`` and ``vehicle/q_NB`` where a plugin publishes them. Where
none does, the aero engine flies its ``engine.state`` at constant velocity and body rates
(docs/design.md §5: ``position_N = p0 + v_N t``, ``q_NB = q0 ⊗ exp(omega_B t / 2)``, with
``v_N`` and ``omega_B`` the published signals where there are some); the logger reads that
state from the resolved scenario (the ``run/config`` resource) and flies it the same way, so
a run with a vehicle always has ``/tf``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from vortexhub.core.bus.time import to_s
from vortexhub.core.kinematics.frames import quat_from_euler, quat_integrate

POSITION, ATTITUDE = "vehicle/position_N", "vehicle/q_NB"
VELOCITY, RATES = "vehicle/v_N", "vehicle/omega_B"


class PoseSource:
    """The vehicle pose at each tick: the bus's signals, else the engine's flown state."""

    def __init__(self, signals: Mapping[str, Any], config: Mapping[str, Any] | None):
        self.on_bus = {n: n in signals for n in (POSITION, ATTITUDE, VELOCITY, RATES)}
        self.state = None
        if not (self.on_bus[POSITION] and self.on_bus[ATTITUDE]):
            self.state = engine_state(config)

    @property
    def available(self) -> bool:
        return (self.on_bus[POSITION] and self.on_bus[ATTITUDE]) or self.state is not None

    @property
    def origin(self) -> str:
        """Channel metadata: where the pose comes from."""
        if self.state is None:
            return f"{POSITION},{ATTITUDE}"
        return (f"engine.state flown at constant v_N, omega_B (docs/design.md §5); "
                f"bus signals where published: "
                f"{','.join(n for n, on in self.on_bus.items() if on) or 'none'}")

    def pose(self, values: Mapping[str, np.ndarray], t_ns: int):
        """``(position_N, q_NB)`` at ``t_ns``, or None where a published one is missing."""
        if self.state is None:
            if POSITION not in values or ATTITUDE not in values:
                return None
            return values[POSITION], values[ATTITUDE]
        p0, q0, v0, w0 = self.state
        t = to_s(t_ns)
        pos = values.get(POSITION) if self.on_bus[POSITION] else None
        if pos is None:
            pos = p0 + np.asarray(values.get(VELOCITY, v0), dtype=float) * t
        q = values.get(ATTITUDE) if self.on_bus[ATTITUDE] else None
        if q is None:
            q = quat_integrate(q0, np.asarray(values.get(RATES, w0), dtype=float), t)
        return pos, q


def engine_state(config: Mapping[str, Any] | None):
    """``(p0, q0, v_N, omega_B)`` of the scenario's aero engine with a vehicle, or None."""
    if not config:
        return None
    engine = config.get("engine") or {}
    plugins = config.get("plugins") or {}
    running = any(isinstance(p, Mapping) and p.get("use") == "engine"
                  and p.get("enabled", True) for p in plugins.values())
    state = engine.get("state")
    if not running or engine.get("vehicle") is None or not state:
        return None
    return (np.asarray(state["position_N"], dtype=float),
            quat_from_euler(np.radians(np.asarray(state["euler_deg"], dtype=float))),
            np.asarray(state["v_N"], dtype=float), np.asarray(state["omega_B"], dtype=float))
