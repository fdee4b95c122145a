"""Functions of time for prescribed maneuvers, as typed, validated YAML blocks.

Kinds (the ``type`` key selects one; every other key is checked, unknown keys are errors)::

    {type: constant, value: 4.2deg}
    {type: linear, offset: 0.0, slope: 2.0}                    # offset + slope * t
    {type: ramp, t_start: 0.0, t_end: 0.5, start: 0.0, end: 10deg}   # held outside
    {type: sine, amplitude: 1.4deg, frequency: 25.0, phase: 0.0, offset: 4.2deg}
    {type: sine, amplitude: 1.4deg, omega: 157.0}              # frequency [Hz] xor omega [rad/s]
    {type: table, t: [0, 1, 2], values: [0, 5deg, 0]}          # piecewise linear, held outside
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
    """Piecewise-linear through ``(t[i], values[i])``, held constant outside the table."""

    type: Literal["table"]
    t: list[Quantity]
    values: list[Quantity]

    @model_validator(mode="after")
    def _check(self):
        if len(self.t) != len(self.values):
            raise ValueError(f"'t' has {len(self.t)} entries but 'values' has {len(self.values)}")
        if len(self.t) < 1:
            raise ValueError("a table needs at least one point")
        if any(b <= a for a, b in zip(self.t, self.t[1:], strict=False)):
            raise ValueError("'t' must be strictly increasing")
        return self

    def _dual(self, t):
        tt, vv = np.asarray(self.t), np.asarray(self.values)
        val = np.interp(t, tt, vv)
        if len(tt) < 2:
            return val, 0.0 * t
        slopes = np.diff(vv) / np.diff(tt)
        i = np.clip(np.searchsorted(tt, t, side="right") - 1, 0, len(tt) - 2)
        inside = (t >= tt[0]) & (t < tt[-1])
        return val, np.where(inside, slopes[i], 0.0)

    def _antiderivative(self, t):
        tt, vv = np.asarray(self.t), np.asarray(self.values)
        cum = np.concatenate([[0.0], np.cumsum(0.5 * (vv[1:] + vv[:-1]) * np.diff(tt))])
        tc = np.clip(t, tt[0], tt[-1])
        i = np.clip(np.searchsorted(tt, tc, side="right") - 1, 0, max(len(tt) - 2, 0))
        if len(tt) < 2:
            inner = 0.0 * tc
        else:
            inner = cum[i] + 0.5 * (vv[i] + np.interp(tc, tt, vv)) * (tc - tt[i])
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
