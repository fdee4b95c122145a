"""The lifting lines for the viewer: static geometry once, only the moving parts per tick.

The engine publishes ``aero/lifting_lines_N`` (bound-vortex segments (n, 2, 3) in N [m]) at
every tick, so a translating vehicle changes every coordinate every tick. In the vehicle frame
(FLU about the reference point, the child frame of ``/tf``) a rigid wing does not change at
all: :class:`VehicleLines` writes the set there, in a frame-locked entity that the viewer moves
with ``/tf``, once; segments that move in the vehicle frame (rotor blades, tilting or deflecting
surfaces) go into a second entity ``lifting_lines_moving`` that is rewritten only at ticks
where they moved again. A segment counts as moved where an end point differs from the one last
written by more than ``rtol`` times the largest coordinate of the set or of the pose [m] (the
round-off of the transform is ~1e-16 of it); once moving it stays in the moving entity.
"""

from __future__ import annotations

import numpy as np

from vortexhub.adapters import mcap_codec as codec


class VehicleLines:
    """Decide which lifting-line entities to (re)write at a tick (see the module docstring).

    Parameters
    ----------
    rtol : float
        Relative tolerance of "unchanged" [1], of the coordinates' magnitude.
    """

    def __init__(self, rtol: float = 1e-9):
        self.rtol = rtol
        self.ref: np.ndarray | None = None  # segments in F as last written, (n, 2, 3)
        self.moving: np.ndarray | None = None  # rows in the moving entity (bool, n)

    def update(self, t_ns: int, seg_N: np.ndarray, position_N: np.ndarray,
               q_NB: np.ndarray) -> dict | None:
        """The ``foxglove.SceneUpdate`` to write at ``t_ns``, or None if nothing moved."""
        seg_N = np.asarray(seg_N, dtype=float).reshape(-1, 2, 3)
        F = codec.to_vehicle(seg_N, position_N, q_NB)
        n = len(F)
        if self.ref is None or self.ref.shape != F.shape:
            dele = (codec.LINES_MOVING,) if self.moving is not None and self.moving.any() else ()
            self.ref, self.moving = F, np.zeros(n, dtype=bool)
            return codec.vehicle_lines(t_ns, n, {codec.LINES_STATIC: (np.arange(n), F)}, dele)
        scale = max(1.0, float(np.max(np.abs(seg_N), initial=0.0)),
                    float(np.max(np.abs(position_N), initial=0.0)))
        moved = ~(np.abs(F - self.ref).reshape(n, -1).max(axis=1, initial=0.0)
                  <= self.rtol * scale)  # NaN counts as moved
        if not moved.any():
            return None
        parts = {}
        if (moved & ~self.moving).any():  # new moving rows: the static entity shrinks
            self.moving = self.moving | moved
            still = np.flatnonzero(~self.moving)
            parts[codec.LINES_STATIC] = (still, self.ref[still])
        rows = np.flatnonzero(self.moving)
        self.ref[rows] = F[rows]
        parts[codec.LINES_MOVING] = (rows, F[rows])
        return codec.vehicle_lines(t_ns, n, parts)
