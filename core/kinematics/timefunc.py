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

The expression language is parsed with :mod:`ast` and only a whitelisted tree is accepted
(numbers, the names ``t pi e deg rad``, ``+ - * / **``, unary ``+ -`` and the functions in
:data:`FUNCTIONS`); it is compiled into closures and never passed to ``eval``. An expression
is at most :data:`MAX_EXPRESSION_CHARS` characters and :data:`MAX_EXPRESSION_DEPTH` levels
deep (a 100 000-term sum is refused with that message, not a ``RecursionError``). Evaluation
carries the derivative along (forward-mode dual numbers), so :meth:`derivative` is exact for
every kind.

Every function offers ``value(t)``, ``derivative(t)`` [unit/s] and ``integral(t0, t1)``
[unit*s]; ``t`` [s] may be a float or an array. Integrals are analytic for all kinds except
``expr``, which uses 5-point Gauss-Legendre quadrature on ``n`` equal sub-intervals (exact for
polynomials up to degree 9; pass a larger ``n`` for long intervals or kinks).
"""

from __future__ import annotations

import ast
import math
import re
from collections.abc import Callable
from typing import Annotated, Any, Literal, Union

import numpy as np
from pydantic import BeforeValidator, ConfigDict, Field, PrivateAttr, model_validator

from vortexhub.core.config.base import FrozenStrictModel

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

DEG = math.pi / 180.0
#: Longest expression [characters], deepest tree (the compiled closures recurse that deep).
MAX_EXPRESSION_CHARS = 2000
MAX_EXPRESSION_DEPTH = 200
CONSTANTS = {"pi": math.pi, "e": math.e, "deg": DEG, "rad": 1.0}


class ExpressionError(ValueError):
    """An expression that is not in the whitelisted language (names the offending token)."""


# ---------------------------------------------------------------------- dual-number primitives
# each primitive maps ((v, dv), ...) -> (v, dv); v and dv are floats or arrays


def _d1(f, df):
    return lambda a: (f(a[0]), df(a[0]) * a[1])


def _atan2(y, x):
    r2 = x[0] ** 2 + y[0] ** 2
    return np.arctan2(y[0], x[0]), (x[0] * y[1] - y[0] * x[1]) / r2


def _min(*args):
    v, d = args[0]
    for a in args[1:]:
        take = a[0] < v
        v, d = np.where(take, a[0], v), np.where(take, a[1], d)
    return v, d


def _max(*args):
    v, d = args[0]
    for a in args[1:]:
        take = a[0] > v
        v, d = np.where(take, a[0], v), np.where(take, a[1], d)
    return v, d


def _clip(x, lo, hi):
    return _min(_max(x, lo), hi)


FUNCTIONS: dict[str, tuple[Callable, int | None]] = {
    # name: (dual implementation, number of arguments or None for 2 or more)
    "sin": (_d1(np.sin, np.cos), 1),
    "cos": (_d1(np.cos, lambda v: -np.sin(v)), 1),
    "tan": (_d1(np.tan, lambda v: 1.0 / np.cos(v) ** 2), 1),
    "asin": (_d1(np.arcsin, lambda v: 1.0 / np.sqrt(1.0 - v * v)), 1),
    "acos": (_d1(np.arccos, lambda v: -1.0 / np.sqrt(1.0 - v * v)), 1),
    "atan": (_d1(np.arctan, lambda v: 1.0 / (1.0 + v * v)), 1),
    "atan2": (_atan2, 2),
    "sinh": (_d1(np.sinh, np.cosh), 1),
    "cosh": (_d1(np.cosh, np.sinh), 1),
    "tanh": (_d1(np.tanh, lambda v: 1.0 - np.tanh(v) ** 2), 1),
    "exp": (_d1(np.exp, np.exp), 1),
    "log": (_d1(np.log, lambda v: 1.0 / v), 1),
    "sqrt": (_d1(np.sqrt, lambda v: 0.5 / np.sqrt(v)), 1),
    "abs": (_d1(np.abs, np.sign), 1),
    "sign": (_d1(np.sign, lambda v: 0.0 * v), 1),
    "step": (_d1(lambda v: np.where(v >= 0.0, 1.0, 0.0), lambda v: 0.0 * v), 1),
    "min": (_min, None),
    "max": (_max, None),
    "clip": (_clip, 3),
}

_BINOPS = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.Pow: "**"}
# 1.4deg, 2.5e-3rad, 90 deg -> (1.4*deg)
_UNIT_SUFFIX = re.compile(r"(?<![\w.])(\d+\.?\d*(?:[eE][+-]?\d+)?|\.\d+(?:[eE][+-]?\d+)?)\s*"
                          r"(deg|rad)\b")


_OP_SYMBOLS = {ast.Mod: "%", ast.FloorDiv: "//", ast.MatMult: "@", ast.BitAnd: "&",
               ast.BitOr: "|", ast.BitXor: "^", ast.LShift: "<<", ast.RShift: ">>",
               ast.Invert: "~", ast.Not: "not"}
_HINTS = {
    "name": "allowed names: " + ", ".join(["t", *CONSTANTS]),
    "function": "allowed functions: " + ", ".join(FUNCTIONS),
    "operator": "allowed operators: + - * / ** and unary -",
    "construct": "the language has numbers, names, + - * / **, unary - and function calls",
}


def _bad(source: str, node: ast.AST, what: str, hint: str, token: str | None = None,
         col: int | None = None) -> ExpressionError:
    if col is None:
        col = getattr(node, "col_offset", None)
    if token is None:
        token = ast.get_source_segment(source, node) or type(node).__name__
    where = f" at column {col + 1}" if col is not None else ""
    return ExpressionError(f"{what} {_clip(token)}{where} in expression {_clip(source)}; "
                           f"{_HINTS[hint]}")


def _clip(text: str, limit: int = 80) -> str:
    """``repr(text)``, cut to its first ``limit`` characters (with ``...``) if longer."""
    return repr(text) if len(text) <= limit else repr(text[:limit]) + "..."


def _op_token(source: str, node: ast.AST) -> tuple[str, int | None]:
    """The operator's symbol and its column (searched between the operands)."""
    sym = _OP_SYMBOLS.get(type(node.op), type(node.op).__name__)
    lo = getattr(getattr(node, "left", None), "end_col_offset", node.col_offset)
    hi = getattr(getattr(node, "right", None), "col_offset", None)
    i = source.find(sym, lo, hi)
    return sym, (i if i >= 0 else node.col_offset)


def compile_expression(source: str, allow_t: bool = True) -> Callable:
    """Compile a whitelisted expression of ``t`` into ``f(t) -> (value, d value / dt)``.

    Parameters
    ----------
    source : str
        E.g. ``"4.2*deg + 1.4*deg*sin(157*t)"``; ``1.4deg`` is read as ``1.4*deg``.
    allow_t : bool
        ``False`` for constant expressions (a number field), where ``t`` is an error.

    Raises
    ------
    ExpressionError
        On a syntax error or any construct outside the language, naming the token and column.
    """
    if not isinstance(source, str):
        raise ExpressionError(f"an expression must be a string, got {type(source).__name__}")
    if len(source) > MAX_EXPRESSION_CHARS:
        raise ExpressionError(f"expression of {len(source):,} characters (at most "
                              f"{MAX_EXPRESSION_CHARS:,}): {_clip(source, 40)}; use a table "
                              "(type: table) for a long series of points")
    text = _UNIT_SUFFIX.sub(r"(\1*\2)", source.strip())
    if not text:
        raise ExpressionError("empty expression")
    try:
        tree = ast.parse(text, mode="eval")
    except SyntaxError as exc:
        col = f" at column {exc.offset}" if exc.offset else ""
        raise ExpressionError(f"syntax error{col} in expression {_clip(source)}: "
                              f"{exc.msg}") from None
    depth = _depth(tree.body)
    if depth > MAX_EXPRESSION_DEPTH:
        raise ExpressionError(f"expression nested more than {MAX_EXPRESSION_DEPTH} levels "
                              "deep (each operator and call is a level): "
                              f"{_clip(source, 40)}")

    def build(node: ast.AST) -> Callable:
        if isinstance(node, ast.Constant):
            if isinstance(node.value, bool) or not isinstance(node.value, int | float):
                raise _bad(text, node, "literal not allowed:", "construct")
            c = np.float64(node.value)  # numpy semantics: 1/0 -> inf, not an exception
            return lambda t: (c, 0.0)
        if isinstance(node, ast.Name):
            if node.id == "t":
                if not allow_t:
                    raise _bad(text, node, "time is not allowed in a constant:", "construct")
                return lambda t: (t, np.ones_like(t) if isinstance(t, np.ndarray) else 1.0)
            if node.id in CONSTANTS:
                c = np.float64(CONSTANTS[node.id])
                return lambda t: (c, 0.0)
            raise _bad(text, node, "unknown name", "name")
        if isinstance(node, ast.UnaryOp):
            if not isinstance(node.op, ast.USub | ast.UAdd):
                sym, col = _op_token(text, node)
                raise _bad(text, node, "operator not allowed:", "operator", sym, col)
            f = build(node.operand)
            if isinstance(node.op, ast.UAdd):
                return f
            return lambda t: tuple(-x for x in f(t))
        if isinstance(node, ast.BinOp):
            if type(node.op) not in _BINOPS:
                sym, col = _op_token(text, node)
                raise _bad(text, node, "operator not allowed:", "operator", sym, col)
            a, b = build(node.left), build(node.right)
            return _binop(node.op, a, b, _uses_t(node.right))
        if isinstance(node, ast.Call):
            if not isinstance(node.func, ast.Name) or node.func.id not in FUNCTIONS:
                raise _bad(text, node.func, "unknown function", "function")
            if node.keywords:
                raise _bad(text, node.keywords[0], "keyword argument not allowed:", "construct")
            impl, nargs = FUNCTIONS[node.func.id]
            n = len(node.args)
            if (nargs is None and n < 2) or (nargs is not None and n != nargs):
                need = "at least 2" if nargs is None else str(nargs)
                raise _bad(text, node, f"{node.func.id}() takes {need} argument(s), got {n}:",
                           "function")
            args = [build(a) for a in node.args]
            return lambda t: impl(*(g(t) for g in args))
        raise _bad(text, node, "construct not allowed:", "construct")

    return build(tree.body)


def _depth(root: ast.AST) -> int:
    """Depth of an expression tree (iterative: a deep tree is measured, not recursed into)."""
    deepest, stack = 0, [(root, 1)]
    while stack:
        node, depth = stack.pop()
        deepest = max(deepest, depth)
        if deepest > MAX_EXPRESSION_DEPTH:
            return deepest
        stack.extend((child, depth + 1) for child in ast.iter_child_nodes(node)
                     if not isinstance(child, ast.expr_context | ast.operator | ast.unaryop))
    return deepest


def _uses_t(node: ast.AST) -> bool:
    return any(isinstance(n, ast.Name) and n.id == "t" for n in ast.walk(node))


def _binop(op: ast.operator, a: Callable, b: Callable, b_uses_t: bool) -> Callable:
    if isinstance(op, ast.Add):
        return lambda t: _add(a(t), b(t))
    if isinstance(op, ast.Sub):
        return lambda t: _add(a(t), tuple(-x for x in b(t)))
    if isinstance(op, ast.Mult):
        def mul(t):
            (u, du), (v, dv) = a(t), b(t)
            return u * v, du * v + u * dv
        return mul
    if isinstance(op, ast.Div):
        def div(t):
            (u, du), (v, dv) = a(t), b(t)
            return u / v, (du * v - u * dv) / (v * v)
        return div

    def power(t):
        (u, du), (v, dv) = a(t), b(t)
        val = u**v
        if not b_uses_t:  # power rule; also valid for negative bases
            return val, v * u ** (v - 1.0) * du
        return val, val * (dv * np.log(u) + v * du / u)
    return power


def _add(x, y):
    return x[0] + y[0], x[1] + y[1]


def parse_quantity(value: Any) -> Any:
    """Turn ``"1.4deg"``/``"2*pi"`` into a float; numbers pass through; others are left to
    pydantic (which then reports the type error)."""
    if isinstance(value, str):
        with np.errstate(all="ignore"):
            v, _ = compile_expression(value, allow_t=False)(0.0)
        if not np.isfinite(v):
            raise ExpressionError(f"expression {value!r} evaluates to {float(v)}")
        return float(v)
    return value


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
