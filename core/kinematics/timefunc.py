"""Functions of time for prescribed maneuvers, as typed, validated YAML blocks.

Kinds (the ``type`` key selects one; every other key is checked, unknown keys are errors)::

    {type: constant, value: 4.2deg}
    {type: linear, offset: 0.0, slope: 2.0}                    # offset + slope * t
    {type: ramp, t_start: 0.0, t_end: 0.5, start: 0.0, end: 10deg}   # held outside
    {type: sine, amplitude: 1.4deg, frequency: 25.0, phase: 0.0, offset: 4.2deg}
    {type: sine, amplitude: 1.4deg, omega: 157.0}              # frequency [Hz] xor omega [rad/s]
    {type: table, t: [0, 1, 2], values: [0, 5deg, 0]}          # piecewise linear, held outside
    {type: table, t: [0, 1, 2], values: [0, 5deg, 0], interpolation: smooth}   # C1 blend
    {type: step, t_step: 0.1, before: 0.0, after: 2deg}
    {type: expr, expr: "4.2*deg + 1.4*deg*sin(157*t)"}

Shorthands: a bare number is a ``constant``; a bare string is an ``expr``. Every number field
also takes a constant expression with units (``"1.4deg"``, ``"2*pi"``).

The expression language (``type: expr`` and every number field) is
:mod:`vortexhub.core.kinematics.expression`: a whitelisted :mod:`ast` tree compiled into
closures, never ``eval``; it carries the derivative along, so :meth:`derivative` is exact for
every kind.

Every function offers ``value(t)``, ``derivative(t)`` [unit/s] and ``integral(t0, t1)``
[unit*s]; ``t`` [s] may be a float or an array. Integrals are analytic for all kinds except
``expr``, which uses 5-point Gauss-Legendre quadrature on ``n`` equal sub-intervals (exact for
polynomials up to degree 9; pass a larger ``n`` for long intervals or kinks).
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal, Union

import numpy as np
from pydantic import BeforeValidator, ConfigDict, Field, PrivateAttr, model_validator

from vortexhub.core.config.base import FrozenStrictModel
from vortexhub.core.kinematics.expression import (
    MAX_EXPRESSION_CHARS,
    MAX_EXPRESSION_DEPTH,
    ExpressionError,
    compile_expression,
    parse_quantity,
)

__all__ = [
    "MAX_EXPRESSION_CHARS",
    "MAX_EXPRESSION_DEPTH",
    "ExpressionError",
    "compile_expression",
    "parse_quantity",
    "Quantity",
    "Constant",
    "Linear",
    "Ramp",
    "Sine",
    "Table",
    "Step",
    "Expr",
    "TimeFunction",
    "time_function",
]

Quantity = Annotated[float, BeforeValidator(parse_quantity)]


# ------------------------------------------------------------------------------------- models


class _Fn(FrozenStrictModel):
    """Base of the time functions: immutable, strict (``vortexhub.core.config.base``)."""

    def value(self, t):
        """Value at ``t`` [s]."""
        return self._dual(np.asarray(t, dtype=float))[0] + 0.0 * np.asarray(t, dtype=float)

    def derivative(self, t):
        """Exact time derivative at ``t`` [unit/s]."""
        return self._dual(np.asarray(t, dtype=float))[1] + 0.0 * np.asarray(t, dtype=float)

    def integral(self, t0, t1):
        """Integral over ``[t0, t1]`` [unit*s]."""
        return self._antiderivative(np.asarray(t1, float)) - self._antiderivative(
            np.asarray(t0, float))

    def __call__(self, t):
        return self.value(t)


class Constant(_Fn):
    """``value``."""

    type: Literal["constant"] = "constant"
    value_: Quantity = Field(alias="value")

    model_config = ConfigDict(serialize_by_alias=True)

    def _dual(self, t):
        return self.value_, 0.0

    def _antiderivative(self, t):
        return self.value_ * t


class Linear(_Fn):
    """``offset + slope * t``."""

    type: Literal["linear"]
    offset: Quantity = 0.0
    slope: Quantity

    def _dual(self, t):
        return self.offset + self.slope * t, self.slope

    def _antiderivative(self, t):
        return self.offset * t + 0.5 * self.slope * t * t


class Ramp(_Fn):
    """``start`` until ``t_start``, linear to ``end`` at ``t_end``, then ``end``."""

    type: Literal["ramp"]
    t_start: Quantity = 0.0
    t_end: Quantity
    start: Quantity = 0.0
    end: Quantity

    @model_validator(mode="after")
    def _order(self):
        if not self.t_end > self.t_start:
            raise ValueError(f"t_end ({self.t_end}) must be greater than t_start ({self.t_start})")
        return self

    def _dual(self, t):
        rate = (self.end - self.start) / (self.t_end - self.t_start)
        inside = (t > self.t_start) & (t < self.t_end)
        tc = np.clip(t, self.t_start, self.t_end)
        return self.start + rate * (tc - self.t_start), np.where(inside, rate, 0.0)

    def _antiderivative(self, t):
        rate = (self.end - self.start) / (self.t_end - self.t_start)
        tc = np.clip(t, self.t_start, self.t_end)
        return (self.start * (np.minimum(t, self.t_start))
                + self.start * (tc - self.t_start) + 0.5 * rate * (tc - self.t_start) ** 2
                + self.end * np.maximum(t - self.t_end, 0.0))


class Sine(_Fn):
    """``offset + amplitude * sin(omega * t + phase)``; give ``frequency`` [Hz] or ``omega``
    [rad/s]."""

    type: Literal["sine"]
    amplitude: Quantity
    frequency: Quantity | None = None
    omega: Quantity | None = None
    phase: Quantity = 0.0
    offset: Quantity = 0.0

    @model_validator(mode="after")
    def _one_rate(self):
        if (self.frequency is None) == (self.omega is None):
            raise ValueError("give exactly one of 'frequency' [Hz] or 'omega' [rad/s]")
        return self

    @property
    def w(self) -> float:
        """Angular frequency [rad/s]."""
        return self.omega if self.omega is not None else 2.0 * math.pi * self.frequency

    def _dual(self, t):
        arg = self.w * t + self.phase
        return (self.offset + self.amplitude * np.sin(arg),
                self.amplitude * self.w * np.cos(arg))

    def _antiderivative(self, t):
        if self.w == 0.0:
            return (self.offset + self.amplitude * math.sin(self.phase)) * t
        return self.offset * t - self.amplitude / self.w * np.cos(self.w * t + self.phase)


class Table(_Fn):
    """Through ``(t[i], values[i])``, held constant outside the table.

    ``interpolation``:

    - ``linear`` (default): straight lines between the rows (the rate jumps at every row);
    - ``smooth``: the monotone piecewise-cubic Hermite interpolant (Fritsch & Carlson 1980,
      the slopes of SciPy's ``PchipInterpolator`` inside the table) with zero slope at the
      first and the last row, so that the function and its rate are continuous everywhere,
      the held ends included (C1), and its second derivative is bounded (piecewise linear):
      a velocity table gives finite accelerations. Between two rows the values stay within
      theirs (no overshoot); the rate is zero at a row where the values turn (a maximum, a
      minimum, a hold on either side), otherwise the weighted harmonic mean of the two
      neighbouring secants, so a row inside a monotone ramp does not stop it. A two-row table
      is the smoothstep ``v0 + (v1 - v0)(3u^2 - 2u^3)``, ``u = (t - t0) / (t1 - t0)``.

    Both take the row values exactly; value, rate and integral are analytic.
    """

    type: Literal["table"]
    t: list[Quantity]
    values: list[Quantity]
    interpolation: Literal["linear", "smooth"] = "linear"

    @model_validator(mode="after")
    def _check(self):
        if len(self.t) != len(self.values):
            raise ValueError(f"'t' has {len(self.t)} entries but 'values' has {len(self.values)}")
        if len(self.t) < 1:
            raise ValueError("a table needs at least one point")
        if any(b <= a for a, b in zip(self.t, self.t[1:], strict=False)):
            raise ValueError("'t' must be strictly increasing")
        return self

    def slopes(self) -> np.ndarray:
        """Rate at every row [unit/s]: the secant slopes' harmonic mean (``smooth``), zero at
        the ends and where the values turn; for ``linear`` the slope of the segment after
        the row (0 at the last)."""
        tt, vv = np.asarray(self.t, dtype=float), np.asarray(self.values, dtype=float)
        m = np.zeros(len(tt))
        if len(tt) < 2:
            return m
        h, d = np.diff(tt), np.diff(vv) / np.diff(tt)
        if self.interpolation == "linear":
            m[:-1] = d
            return m
        for k in range(1, len(tt) - 1):
            if d[k - 1] * d[k] > 0.0:
                w1, w2 = 2.0 * h[k] + h[k - 1], h[k] + 2.0 * h[k - 1]
                m[k] = (w1 + w2) / (w1 / d[k - 1] + w2 / d[k])
        return m

    def _hermite(self, t):
        """Segment data of the smooth interpolant at ``t`` (clipped into the table)."""
        tt, vv = np.asarray(self.t, dtype=float), np.asarray(self.values, dtype=float)
        m = self.slopes()
        i = np.clip(np.searchsorted(tt, t, side="right") - 1, 0, len(tt) - 2)
        h = tt[i + 1] - tt[i]
        u = np.clip((t - tt[i]) / h, 0.0, 1.0)
        return i, h, u, vv[i], vv[i + 1], h * m[i], h * m[i + 1]

    def _dual(self, t):
        tt, vv = np.asarray(self.t), np.asarray(self.values)
        if len(tt) < 2:
            return np.interp(t, tt, vv), 0.0 * t
        if self.interpolation == "linear":
            val = np.interp(t, tt, vv)
            slopes = np.diff(vv) / np.diff(tt)
            i = np.clip(np.searchsorted(tt, t, side="right") - 1, 0, len(tt) - 2)
            inside = (t >= tt[0]) & (t < tt[-1])
            return val, np.where(inside, slopes[i], 0.0)
        _, h, u, v0, v1, a0, a1 = self._hermite(t)  # a = h m: slopes per unit u
        u2, u3 = u * u, u * u * u
        val = ((2 * u3 - 3 * u2 + 1) * v0 + (u3 - 2 * u2 + u) * a0 + (3 * u2 - 2 * u3) * v1
               + (u3 - u2) * a1)
        rate = ((6 * u2 - 6 * u) * (v0 - v1) + (3 * u2 - 4 * u + 1) * a0
                + (3 * u2 - 2 * u) * a1) / h
        inside = (t > tt[0]) & (t < tt[-1])
        return val, np.where(inside, rate, 0.0)

    def _antiderivative(self, t):
        tt, vv = np.asarray(self.t, dtype=float), np.asarray(self.values, dtype=float)
        tc = np.clip(t, tt[0], tt[-1])
        if len(tt) < 2:
            inner = 0.0 * tc
        elif self.interpolation == "linear":
            cum = np.concatenate([[0.0], np.cumsum(0.5 * (vv[1:] + vv[:-1]) * np.diff(tt))])
            i = np.clip(np.searchsorted(tt, tc, side="right") - 1, 0, len(tt) - 2)
            inner = cum[i] + 0.5 * (vv[i] + np.interp(tc, tt, vv)) * (tc - tt[i])
        else:  # the Hermite basis integrated from the segment's start to u
            hs, m = np.diff(tt), self.slopes()
            seg = hs * (0.5 * (vv[:-1] + vv[1:]) + hs * (m[:-1] - m[1:]) / 12.0)
            cum = np.concatenate([[0.0], np.cumsum(seg)])
            i, h, u, v0, v1, a0, a1 = self._hermite(tc)
            u2, u3, u4 = u * u, u ** 3, u ** 4
            inner = cum[i] + h * ((0.5 * u4 - u3 + u) * v0
                                  + (0.25 * u4 - 2.0 * u3 / 3.0 + 0.5 * u2) * a0
                                  + (u3 - 0.5 * u4) * v1 + (0.25 * u4 - u3 / 3.0) * a1)
        return vv[0] * np.minimum(t - tt[0], 0.0) + inner + vv[-1] * np.maximum(t - tt[-1], 0.0)


class Step(_Fn):
    """``before`` for ``t < t_step``, ``after`` from ``t_step`` on."""

    type: Literal["step"]
    t_step: Quantity = 0.0
    before: Quantity = 0.0
    after: Quantity

    def _dual(self, t):
        return np.where(t < self.t_step, self.before, self.after), 0.0 * t

    def _antiderivative(self, t):
        return self.before * np.minimum(t, self.t_step) + self.after * np.maximum(
            t - self.t_step, 0.0)


_GL_X, _GL_W = np.polynomial.legendre.leggauss(5)


class Expr(_Fn):
    """A whitelisted expression of ``t`` (see the module docstring)."""

    type: Literal["expr"]
    expr: str
    _f: Any = PrivateAttr(None)

    @model_validator(mode="after")
    def _compile(self):
        self._f = compile_expression(self.expr)
        return self

    def _dual(self, t):
        return self._f(t)

    def __eq__(self, other) -> bool:  # the compiled closure is derived state
        return isinstance(other, Expr) and other.expr == self.expr

    def __hash__(self) -> int:
        return hash(("expr", self.expr))

    def integral(self, t0, t1, n: int = 1):
        """5-point Gauss-Legendre on ``n`` equal sub-intervals of ``[t0, t1]`` [unit*s]."""
        t0, t1 = float(t0), float(t1)
        edges = np.linspace(t0, t1, n + 1)
        half = 0.5 * np.diff(edges)
        mids = 0.5 * (edges[1:] + edges[:-1])
        nodes = mids[:, None] + half[:, None] * _GL_X[None, :]
        return float(np.sum(half[:, None] * _GL_W[None, :] * self.value(nodes)))


def _shorthand(value: Any) -> Any:
    if isinstance(value, bool):
        return value  # let pydantic reject it
    if isinstance(value, int | float):
        return {"type": "constant", "value": value}
    if isinstance(value, str):
        try:  # a constant expression ("4.2deg") stays a constant
            return {"type": "constant", "value": parse_quantity(value)}
        except ExpressionError:
            return {"type": "expr", "expr": value}
    return value


TimeFunction = Annotated[
    Union[Constant, Linear, Ramp, Sine, Table, Step, Expr],  # noqa: UP007
    Field(discriminator="type"),
    BeforeValidator(_shorthand),
]
"""A validated function of time: a dict with ``type``, a number, or an expression string."""


def time_function(spec: Any):
    """Validate one function block (dict, number or expression string) outside a larger model.

    Raises
    ------
    pydantic.ValidationError
        With the offending key and what was expected.
    """
    from pydantic import TypeAdapter

    return TypeAdapter(TimeFunction).validate_python(spec)
