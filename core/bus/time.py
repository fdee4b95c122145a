"""Simulation time as integer nanoseconds (no drift from summing floats)."""

NS_PER_S = 1_000_000_000


def to_ns(seconds: float) -> int:
    """Convert seconds to integer nanoseconds, rounding to the nearest nanosecond.

    Parameters
    ----------
    seconds : float
        Time [s].

    Returns
    -------
    int
        Time [ns].
    """
    return int(round(float(seconds) * NS_PER_S))


def to_s(ns: int) -> float:
    """Convert integer nanoseconds to seconds [s]."""
    return ns / NS_PER_S
