"""The expression language of time functions: parsed with :mod:`ast`, compiled to closures.

Only a whitelisted tree is accepted (numbers, the names ``t pi e deg rad``, ``+ - * / **``,
unary ``+ -`` and the functions in :data:`FUNCTIONS`); it is compiled into closures and never
passed to ``eval``. An expression is at most :data:`MAX_EXPRESSION_CHARS` characters and
:data:`MAX_EXPRESSION_DEPTH` levels deep (a 100 000-term sum is refused with that message, not
a ``RecursionError``). Evaluation carries the derivative along (forward-mode dual numbers:
every compiled expression returns ``(value, d value / dt)``). Numbers with units
(``"1.4deg"``, ``"2*pi"``) are read by :func:`parse_quantity`.
"""

from __future__ import annotations

import ast
import math
import re
from collections.abc import Callable
from typing import Any

import numpy as np

__all__ = ["CONSTANTS", "DEG", "FUNCTIONS", "MAX_EXPRESSION_CHARS", "MAX_EXPRESSION_DEPTH",
           "ExpressionError", "compile_expression", "parse_quantity"]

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
    return ExpressionError(f"{what} {_shorten(token)}{where} in expression {_shorten(source)}; "
                           f"{_HINTS[hint]}")


def _shorten(text: str, limit: int = 80) -> str:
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
                              f"{MAX_EXPRESSION_CHARS:,}): {_shorten(source, 40)}; use a table "
                              "(type: table) for a long series of points")
    text = _UNIT_SUFFIX.sub(r"(\1*\2)", source.strip())
    if not text:
        raise ExpressionError("empty expression")
    try:
        tree = ast.parse(text, mode="eval")
    except SyntaxError as exc:
        col = f" at column {exc.offset}" if exc.offset else ""
        raise ExpressionError(f"syntax error{col} in expression {_shorten(source)}: "
                              f"{exc.msg}") from None
    depth = _depth(tree.body)
    if depth > MAX_EXPRESSION_DEPTH:
        raise ExpressionError(f"expression nested more than {MAX_EXPRESSION_DEPTH} levels "
                              "deep (each operator and call is a level): "
                              f"{_shorten(source, 40)}")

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
