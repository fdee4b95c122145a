"""What keeps the MCAP logger recording over bad data (issue 18: a log that survives).

The logger is an observer: an exception in ``observe`` would disable it and lose every later
tick of every signal. Data never does that:

- a plain signal channel records NaN and infinities as such (``mcap_codec``: the finite
  entries, plus a ``nonfinite`` list of flat indices and kinds);
- the viewer channels (``foxglove.PointCloud`` of the particles, ``foxglove.SceneUpdate`` of
  the lifting lines, ``/tf``) are strict JSON with official schemas: a particle or segment
  with a non-finite coordinate is left out of that message, a pose with one writes no ``/tf``
  (nor vehicle-frame lines) at that tick — the raw value stays on its own signal channel
  where there is one;
- any other error while encoding one channel's message drops that message only.

Each signal's first such tick is a warning in ``run.log`` (the producing plugin's is the bus's
warning, which names it); the counts and first ticks go into the file's ``vortexhub.status``
metadata (``nonfinite``, ``dropped``), so a reader knows which ticks were cleaned. A write
error of the file itself (``OSError``: disk full, permissions) is not data: it propagates and
the bus ends the run FAILED.
"""

from __future__ import annotations

import logging

import numpy as np

__all__ = ["DataGuard"]


class DataGuard:
    """Non-finite viewer values and per-message encoding errors, counted and warned once.

    Parameters
    ----------
    log : logging.Logger
        Where the first occurrence per signal is warned.
    """

    def __init__(self, log: logging.Logger):
        self.log = log
        self.nonfinite: dict[str, dict[str, int]] = {}
        self.dropped: dict[str, dict[str, int | str]] = {}
        self._last: dict[str, int] = {}

    def _note_nonfinite(self, name: str, tick: int, what: str) -> None:
        entry = self.nonfinite.get(name)
        if entry is None:
            self.nonfinite[name] = {"first_tick": tick, "ticks": 1}
            self.log.warning("mcap logger: signal '%s' has NaN/inf at tick %d; %s (further "
                             "ticks counted in the file's vortexhub.status)", name, tick, what)
        elif self._last.get(name) != tick:  # /tf and the lines see one pose: counted once
            entry["ticks"] += 1
        self._last[name] = tick

    def finite_rows(self, name: str, tick: int, value: np.ndarray, row_size: int) -> np.ndarray:
        """``value`` without the rows (of ``row_size`` numbers) that hold NaN or infinity."""
        v = np.asarray(value)
        if v.dtype.kind not in "fc" or v.size == 0 or np.isfinite(v).all():
            return v
        rows = v.reshape(len(v), -1) if v.ndim > 1 else v.reshape(-1, row_size)
        keep = np.isfinite(rows).all(axis=1)
        self._note_nonfinite(name, tick, f"{int((~keep).sum())} of {len(keep)} entries left "
                                         "out of the viewer message")
        return v[keep] if v.ndim > 1 else rows[keep].reshape(-1)

    def finite_pose(self, names: str, tick: int, pose):
        """``pose`` ``(position_N, q_NB)`` if every number is finite, else None (noted)."""
        if pose is None:
            return None
        if all(np.isfinite(np.asarray(p, dtype=float)).all() for p in pose):
            return pose
        self._note_nonfinite(names, tick, "no /tf (nor vehicle-frame lines) at that tick")
        return None

    def failed(self, name: str, tick: int, exc: Exception) -> None:
        """One message of ``name`` at ``tick`` could not be encoded: count it, warn once."""
        entry = self.dropped.get(name)
        if entry is None:
            self.dropped[name] = {"first_tick": tick, "messages": 1,
                                  "error": f"{type(exc).__name__}: {exc}"[:300]}
            self.log.warning("mcap logger: message of '%s' at tick %d not written (%s: %s); "
                             "the logger goes on", name, tick, type(exc).__name__, exc)
        else:
            entry["messages"] = int(entry["messages"]) + 1

    def metadata(self) -> dict[str, dict]:
        """``{"nonfinite": ..., "dropped": ...}`` for ``vortexhub.status``."""
        return {"nonfinite": self.nonfinite, "dropped": self.dropped}
