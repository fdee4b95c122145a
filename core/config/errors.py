"""Config problems: one precise line per mistake, all reported together.

A problem names the file it came from, the key path inside the scenario (``run.dt``,
``plugins.fdm.config.aircraft``) and what was expected. Pydantic's validation errors are
translated into this form by :func:`problems_from_validation_error`, so a typo in a plugin's own
``config:`` block reads the same as one in ``run:``.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import get_args, get_origin

from pydantic import ValidationError

__all__ = [
    "ConfigError",
    "ConfigProblem",
    "did_you_mean",
    "format_path",
    "problems_from_validation_error",
]


@dataclass(frozen=True)
class ConfigProblem:
    """One mistake in a scenario.

    Parameters
    ----------
    file : str
        Where the offending value came from: a file name, or ``--set KEY=VALUE`` for an override.
    path : str
        Dotted key path inside the scenario (``run.dt``); list items as ``connect[2].to``.
        Empty for a problem with the file as a whole.
    message : str
        What is wrong and what was expected.
    """

    file: str
    path: str
    message: str

    def __str__(self) -> str:
        where = f"{self.path}: " if self.path else ""
        return f"{self.file}: {where}{self.message}"


class ConfigError(Exception):
    """Every problem found in a scenario; ``str()`` gives one line per problem.

    Parameters
    ----------
    problems : sequence of ConfigProblem
        At least one problem, in the order found (file order, then key order).
    """

    def __init__(self, problems: Sequence[ConfigProblem]):
        self.problems = list(problems)
        super().__init__("\n".join(str(p) for p in self.problems))


def did_you_mean(word: str, choices: Iterable[str]) -> str:
    """Return ``" (did you mean 'x'?)"`` for the closest choice, or ``""`` if none is close."""
    match = difflib.get_close_matches(str(word), sorted(set(choices)), n=1, cutoff=0.6)
    return f" (did you mean '{match[0]}'?)" if match else ""


def format_path(parts: Sequence[str | int]) -> str:
    """Join key parts into ``a.b[2].c``."""
    out = ""
    for part in parts:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
    return out


def _short(value: object, limit: int = 60) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


_TYPE_WORDS = {
    "float": "a number",
    "int": "an integer",
    "bool": "true or false",
    "string": "a string",
    "dict": "a mapping (key: value)",
    "list": "a list",
    "tuple": "a list",
    "model": "a mapping (key: value)",
}


def _known_keys(model: type | None, loc: Sequence[str | int]) -> list[str]:
    """Field names (and aliases) of the pydantic model reached by following ``loc``."""
    annotation: object = model
    for part in loc:
        annotation = _step(annotation, part)
        if annotation is None:
            return []
    found = _models(annotation)
    if len(found) != 1:
        return []
    fields = found[0].model_fields
    return list(fields) + [f.alias for f in fields.values() if f.alias]


def _step(annotation: object, part: str | int) -> object:
    """The annotation of ``annotation[part]``: a model field, a list item or a dict value."""
    from pydantic import BaseModel

    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        fields = annotation.model_fields
        field = fields.get(str(part)) or next(
            (f for f in fields.values() if f.alias == part), None)
        return None if field is None else field.annotation
    origin, args = get_origin(annotation), get_args(annotation)
    if origin in (list, tuple, set, frozenset) and args and isinstance(part, int):
        return args[0]
    if origin is dict and len(args) == 2:
        return args[1]
    for arg in args:  # a union (Model | None) or Annotated[...]
        found = _step(arg, part)
        if found is not None:
            return found
    return None


def _models(annotation: object) -> list[type]:
    """The pydantic models an annotation such as ``Model | None`` can be."""
    from pydantic import BaseModel

    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    if get_origin(annotation) in (list, tuple, set, frozenset, dict):
        return []
    return [m for arg in get_args(annotation) for m in _models(arg)]


def _tuple_words(model: type | None, loc: Sequence[str | int]) -> str:
    """``3 numbers`` (or ``a list of 3 lists of 3 numbers``) for the fixed-length tuple field
    reached by ``loc`` in ``model``; ``a list of the right length`` if it cannot be found."""
    annotation: object = model
    for part in loc:
        annotation = _step(annotation, part) if annotation is not None else None
    words = _type_words(annotation, plural=False) if annotation is not None else None
    return words or "a list of the right length"


def _type_words(annotation: object, plural: bool) -> str | None:
    """Words for a float, an int or a fixed-length tuple of them (``3 numbers``)."""
    if annotation is float:
        return "numbers" if plural else "a number"
    if annotation is int:
        return "integers" if plural else "an integer"
    origin, args = get_origin(annotation), get_args(annotation)
    if origin is tuple and args and Ellipsis not in args:
        inner = _type_words(args[0], plural=True) if len(set(args)) == 1 else None
        if inner is None:
            return f"a list of {len(args)} items"
        return f"lists of {len(args)} {inner}" if plural else (
            f"{len(args)} {inner}" if inner in ("numbers", "integers")
            else f"a list of {len(args)} {inner}")
    for arg in args:  # Vec3 | None, Annotated[...]
        if arg is not type(None):
            found = _type_words(arg, plural)
            if found is not None:
                return found
    return None


def describe_error(error: dict, model: type | None = None) -> str:
    """Translate one pydantic error dict into "what was expected" words."""
    kind = error["type"]
    ctx = error.get("ctx") or {}
    got = error.get("input")
    loc = error.get("loc", ())
    if kind == "extra_forbidden":
        known = _known_keys(model, loc[:-1]) if model is not None else []
        return f"unknown key{did_you_mean(str(loc[-1]), known) if loc else ''}"
    if kind == "missing":
        if isinstance(got, list | tuple):  # a fixed-length list (Vec3) given too few items
            return f"expected {_tuple_words(model, loc)} (got {len(got)}: {_short(got)})"
        return "required key is missing"
    if kind == "too_long" and ctx.get("field_type") == "Tuple" and isinstance(got, list | tuple):
        return f"expected {_tuple_words(model, loc)} (got {len(got)}: {_short(got)})"
    if kind == "finite_number":
        return f"expected a finite number (got {_short(got)})"
    if kind == "int_parsing_size":
        return f"expected an integer of at most 64 bits (got {_short(got)})"
    bounds = {"greater_than": ">", "greater_than_equal": ">=", "less_than": "<",
              "less_than_equal": "<="}
    if kind in bounds:
        limit = next(iter(ctx.values()), "?")
        limit = f"{limit:g}" if isinstance(limit, int | float) else limit
        return f"must be {bounds[kind]} {limit} (got {_short(got)})"
    if kind == "literal_error":
        allowed = str(ctx.get("expected", "")).replace(" or ", ", ")
        choices = [c.strip().strip("'\"") for c in allowed.split(",")]
        return f"must be one of {allowed} (got {_short(got)}){did_you_mean(str(got), choices)}"
    if kind.endswith("_type") or kind.endswith("_parsing"):
        base = kind.rsplit("_", 1)[0]
        word = _TYPE_WORDS.get(base, base.replace("_", " "))
        return f"expected {word} (got {_short(got)})"
    if kind == "value_error":
        return str(ctx.get("error", error.get("msg", "invalid value")))
    if kind in ("too_short", "too_long"):
        return f"{error.get('msg', 'wrong length').lower()} (got {_short(got)})"
    return f"{error.get('msg', 'invalid value')} (got {_short(got)})"


def problems_from_validation_error(
    exc: ValidationError,
    file: str,
    prefix: Sequence[str | int] = (),
    model: type | None = None,
    origin_of=None,
    data: object = None,
) -> list[ConfigProblem]:
    """Turn a pydantic ``ValidationError`` into :class:`ConfigProblem` objects.

    Parameters
    ----------
    exc : pydantic.ValidationError
        The error raised by ``Model.model_validate``.
    file : str
        Default file name for every problem.
    prefix : sequence of str or int
        Key path of the validated block inside the scenario (``("plugins", "fdm", "config")``).
    model : type, optional
        The validated model, used to suggest the closest known key for an unknown one.
    origin_of : callable, optional
        ``origin_of(path_parts) -> str | None`` gives a more precise file for a key path
        (an included vehicle file, or a ``--set`` override).
    data : object, optional
        The validated input; with it, the union-member tags pydantic puts in error locations
        (``ring``, ``float``, ``function-after[...]``) are recognised as not being keys.
    """
    problems: list[ConfigProblem] = []
    for error in exc.errors(include_url=False):
        loc = _key_path(error["loc"], data)
        full = [*prefix, *loc]
        where = (origin_of(full) if origin_of else None) or file
        message = describe_error({**error, "loc": tuple(loc)}, model)
        previous = problems[-1] if problems else None
        if previous and previous.path == format_path(full) and _merge_expected(previous.message,
                                                                               message):
            # the members of a union (float | list) each reject the value: say it once
            message = _merge_expected(previous.message, message)
            problems.pop()
        parts = _sub_problems(message)
        if parts:  # a model check that lists several problems, each at its own key
            for sub, text in parts:
                path = [*full, *sub]
                problems.append(ConfigProblem((origin_of(path) if origin_of else None) or where,
                                              format_path(path), text))
            continue
        problems.append(ConfigProblem(where, format_path(full), message))
    return problems


_SUB = re.compile(r"^([A-Za-z_][\w-]*(?:\.[A-Za-z_][\w-]*|\[\d+\])*): (.+)$")


def _sub_problems(message: str) -> list[tuple[list, str]]:
    """``"inputs.bogus: ...\\n    parameters.kq: ..."`` (a validator's list of problems, one
    per line, each at a key path below the model) as ``[(["inputs", "bogus"], "..."), ...]``;
    empty unless every line has that form and there are two or more."""
    lines = [ln.strip() for ln in message.split("\n") if ln.strip()]
    found = [_SUB.match(ln) for ln in lines]
    if len(lines) < 2 or not all(found):
        return []
    return [([int(k[1:-1]) if k.startswith("[") else k
              for k in re.findall(r"[^.\[\]]+|\[\d+\]", m.group(1))], m.group(2))
            for m in found]


def _merge_expected(first: str, second: str) -> str | None:
    """``expected a number (got x)`` + ``expected a list (got x)`` -> ``expected a number or a
    list (got x)``; None if the two are not of that form."""
    if not (first.startswith("expected ") and second.startswith("expected ")):
        return None
    if first == second:  # two missing items of one fixed-length list: said once
        return first
    head1, sep1, got1 = first.rpartition(" (got ")
    head2, sep2, got2 = second.rpartition(" (got ")
    if not (sep1 and sep2 and got1 == got2):
        return None
    second_kind = head2.removeprefix("expected ")
    if f"{second_kind}" in head1.removeprefix("expected ").split(" or "):
        return f"{head1} (got {got1}"  # already said (a union of unions)
    return f"{head1} or {second_kind} (got {got1}"


def _key_path(loc: Sequence, data: object) -> list:
    """The parts of a pydantic error location that are keys or indices of the input."""
    if data is None:
        return [part for part in loc if not _is_union_tag(part)]
    path, node = [], data
    for i, part in enumerate(loc):
        if isinstance(node, dict) and part in node:
            node = node[part]
        elif isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
            node = node[part]
        elif i == len(loc) - 1 and isinstance(node, dict) and not _is_union_tag(part):
            pass  # a missing key of a mapping
        else:
            continue  # a union-member tag, or pydantic's "[key]" marker of a dict key
        path.append(part)
    return path


def _is_union_tag(part: object) -> bool:
    """Pydantic inserts the member type name (``float``, ``function-after[...]``) in union locs."""
    return isinstance(part, str) and (
        part in ("float", "int", "str", "bool", "list", "dict") or "[" in part
    )
