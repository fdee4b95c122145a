"""Where the logger's ``/tf`` takes the vehicle's pose from: declared signals only.

The aero engine publishes the pose it flew at t_k (``aero/position_N``, ``aero/q_NB``), whoever
drives the vehicle — a prescribed maneuver, JSBSim, or its own ``engine.state``. Where there is
no engine, the driver's ``vehicle/position_N`` and ``vehicle/q_NB`` are the pose.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

#: Pose signal pairs, in order of preference: the engine's flown pose, then the driver's.
POSES = (("aero/position_N", "aero/q_NB"), ("vehicle/position_N", "vehicle/q_NB"))


class PoseSource:
    """The vehicle pose at each tick, from the first pair of :data:`POSES` on the bus."""

    def __init__(self, signals: Mapping[str, Any]):
        self.pair = next(((p, q) for p, q in POSES if p in signals and q in signals), None)

    @property
    def available(self) -> bool:
        """Whether some plugin publishes a pose."""
        return self.pair is not None

    @property
    def origin(self) -> str:
        """Channel metadata: the signals the pose comes from."""
        return ",".join(self.pair) if self.pair else ""

    def pose(self, values: Mapping[str, np.ndarray], t_ns: int):
        """``(position_N, q_NB)`` at ``t_ns``, or None where one is missing."""
        if self.pair is None or self.pair[0] not in values or self.pair[1] not in values:
            return None
        return values[self.pair[0]], values[self.pair[1]]
