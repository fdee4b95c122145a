"""Signals: the typed, named values that plugins exchange on the bus."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np


@dataclass(frozen=True)
class Signal:
    """A named value on the bus.

    Parameters
    ----------
    name : str
        Global topic name, ``group/quantity_frame`` (``aero/force_B``); also the MCAP topic.
    unit : str
        SI unit (``N``, ``N*m``, ``m/s``, ``rad``, ``1`` for dimensionless).
    shape : tuple of int
        ``()`` for a scalar, ``(3,)`` for a vector; ``-1`` marks a variable-length dimension.
    dtype : str
        numpy dtype name of the values.
    frame : str or None
        Frame of vector quantities (``N`` world NED, ``B`` body), or None.
    start : Any
        Start value, broadcast to ``shape`` (for variable shapes: an empty array).
    rate_hz : float or None
        Nominal rate [Hz], informational; None means every tick of its producer.
    optional : bool
        For inputs: may stay unconnected, and then holds ``start``.
    doc : str
        One line saying what the value is.
    """

    name: str
    unit: str = "1"
    shape: tuple[int, ...] = ()
    dtype: str = "float64"
    frame: str | None = None
    start: Any = 0.0
    rate_hz: float | None = None
    optional: bool = False
    doc: str = ""

    def __post_init__(self) -> None:
        if not self.name or self.name.startswith("/") or self.name.endswith("/"):
            raise ValueError(f"signal name {self.name!r}: expected 'group/quantity'")
        object.__setattr__(self, "shape", tuple(int(s) for s in self.shape))
        np.dtype(self.dtype)  # raises TypeError for an unknown dtype

    @property
    def variable(self) -> bool:
        """True if some dimension has variable length."""
        return any(s < 0 for s in self.shape)

    def start_value(self) -> np.ndarray:
        """The start value as an array of this signal's shape and dtype."""
        if self.variable:
            if self.start is None or np.size(self.start) == 0:
                fixed = tuple(0 if s < 0 else s for s in self.shape)
                return np.zeros(fixed, dtype=self.dtype)
            return self.coerce(self.start)
        return np.broadcast_to(np.asarray(self.start, dtype=self.dtype), self.shape).copy()

    def coerce(self, value: Any) -> np.ndarray:
        """Convert ``value`` to an array of this signal's dtype, checking its shape.

        Raises
        ------
        ValueError
            If the shape does not match (``-1`` dimensions match any length).
        """
        arr = np.asarray(value, dtype=self.dtype)
        if not self.shape_matches(arr.shape):
            raise ValueError(f"signal '{self.name}': expected shape {self.shape}, got {arr.shape}")
        return arr

    def shape_matches(self, shape: tuple[int, ...]) -> bool:
        """Whether a concrete (or declared) ``shape`` is compatible with this signal's."""
        if len(shape) != len(self.shape):
            return False
        return all(a < 0 or b < 0 or a == b for a, b in zip(self.shape, shape, strict=True))

    def describe(self) -> str:
        """Short text: ``name [unit] shape frame``."""
        frame = f" frame {self.frame}" if self.frame else ""
        shape = "scalar" if self.shape == () else "x".join("n" if s < 0 else str(s)
                                                            for s in self.shape)
        return f"{self.name} [{self.unit}] {shape}{frame}"
