"""Step-response figures of a controlled variable: rise time, overshoot, steady-state error.

Definitions (the usual ones of control textbooks, e.g. Ogata, *Modern Control Engineering*,
§5-3), for a set point stepping from r0 to r1 at ``t_step``, with ``y0`` the measurement at the
step and ``z = (y - y0) / (r1 - y0)`` the normalised response after it:

- rise time: from the first time z reaches 10 % to the first time it reaches 90 % [s]
  (crossing times interpolated linearly between samples);
- overshoot: ``max(z) - 1`` in percent, 0 when z never exceeds 1;
- settling time: from the step to the last time ``|z - 1| > 2 %`` [s];
- steady-state error: ``r1 - y`` at the last sample [same unit as y].

A figure that the response does not reach (it never rises to 90 %) is NaN.
"""

from __future__ import annotations

import numpy as np


def _crossing(t: np.ndarray, z: np.ndarray, level: float) -> float:
    above = np.nonzero(z >= level)[0]
    if above.size == 0:
        return float("nan")
    i = above[0]
    if i == 0:
        return float(t[0])
    frac = (level - z[i - 1]) / (z[i] - z[i - 1])
    return float(t[i - 1] + frac * (t[i] - t[i - 1]))


def step_response(t: np.ndarray, setpoint: np.ndarray, y: np.ndarray,
                  t_step: float | None = None, band: float = 0.02) -> dict[str, float]:
    """Figures of the response ``y(t)`` to the last step of ``setpoint(t)``.

    Parameters
    ----------
    t : array
        Sample times [s], increasing.
    setpoint, y : array
        Set point and measurement at the samples (same unit).
    t_step : float, optional
        Time of the step [s]; default: the last sample at which the set point changed.
    band : float
        Settling band, fraction of the step [1].

    Returns
    -------
    dict
        ``rise_time_s``, ``overshoot_pct``, ``settling_time_s``, ``steady_state_error``,
        ``step_time_s``, ``step_size``.
    """
    t, r, y = (np.asarray(a, dtype=float) for a in (t, setpoint, y))
    if t_step is None:
        changes = np.nonzero(np.diff(r) != 0.0)[0]
        if changes.size == 0:
            raise ValueError("the set point never changes: no step response to measure")
        i0 = int(changes[-1]) + 1
    else:
        i0 = int(np.searchsorted(t, t_step - 1e-12))
    r1, y0 = r[-1], y[max(i0 - 1, 0)]
    if r1 == y0:
        raise ValueError("the step size r1 - y0 is zero")
    ts, z = t[i0:], (y[i0:] - y0) / (r1 - y0)
    rise = _crossing(ts, z, 0.9) - _crossing(ts, z, 0.1)
    outside = np.nonzero(np.abs(z - 1.0) > band)[0]
    if outside.size == 0:
        settle = 0.0
    elif outside[-1] == z.size - 1:
        settle = float("nan")
    else:
        settle = float(ts[outside[-1] + 1] - t[i0])
    return {"rise_time_s": float(rise), "overshoot_pct": float(max(z.max() - 1.0, 0.0) * 100.0),
            "settling_time_s": settle, "steady_state_error": float(r1 - y[-1]),
            "step_time_s": float(t[i0]), "step_size": float(r1 - y0)}
