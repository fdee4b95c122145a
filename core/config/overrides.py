"""``--set a.b.c=value`` overrides, applied to the raw scenario before validation.

The value is parsed as YAML (``0.5``, ``true``, ``[1, 2]``, ``{a: 1}``, ``null``). Key parts are
separated by dots; a numeric part indexes a list (``connect.0.delay=1`` or ``connect[0].delay=1``).
Missing mappings on the way are created, so a misspelt key is then reported by validation like
any other unknown key, attributed to the override. Setting ``run.t_end`` drops ``run.steps`` and
vice versa (unless both are set), so a duration can be changed without a second override.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from typing import Any

from vortexhub.core.config.errors import ConfigProblem, format_path
from vortexhub.core.config.yamlio import parse_value

__all__ = ["apply_overrides", "parse_override"]

_DURATION = {("run", "t_end"): ("run", "steps"), ("run", "steps"): ("run", "t_end")}


def parse_override(text: str) -> tuple[tuple[str | int, ...], Any]:
    """Split ``a.b[0].c=value`` into ``(("a", "b", 0, "c"), parsed value)``.

    Raises
    ------
    ValueError
        If there is no ``=`` or the key is empty.
    """
    key, sep, value = text.partition("=")
    key = key.strip()
    if not sep or not key:
        raise ValueError(f"expected KEY=VALUE, e.g. run.dt=0.001 (got {text!r})")
    parts: list[str | int] = []
    for piece in re.sub(r"\[(\d+)\]", r".\1", key).split("."):
        if not piece:
            raise ValueError(f"empty key part in {key!r}")
        parts.append(int(piece) if piece.isdigit() else piece)
    return tuple(parts), parse_value(value)


def _forget(origins: dict, path: tuple) -> None:
    for known in [p for p in origins if p[: len(path)] == path]:
        del origins[known]


def apply_overrides(
    data: dict, overrides: Sequence[str], origins: dict
) -> tuple[dict, list[ConfigProblem]]:
    """Apply every override to ``data`` (in place); return it and the problems found.

    Parameters
    ----------
    data : dict
        Raw scenario mapping (after includes).
    overrides : sequence of str
        ``KEY=VALUE`` strings, applied in order.
    origins : dict
        ``key path -> file`` map; the overridden paths get ``--set KEY=VALUE``.
    """
    problems: list[ConfigProblem] = []
    set_paths = set()
    for text in overrides:
        label = f"--set {text}"
        try:
            path, value = parse_override(text)
        except ValueError as exc:
            problems.append(ConfigProblem("--set", "", str(exc)))
            continue
        node: Any = data
        for depth, part in enumerate(path[:-1]):
            here = format_path(path[: depth + 1])
            if isinstance(node, list):
                if not isinstance(part, int) or part >= len(node):
                    problems.append(ConfigProblem(label, here, f"no list item {part} "
                                                               f"(the list has {len(node)})"))
                    break
                node = node[part]
            elif isinstance(node, dict):
                if not isinstance(node.get(part), dict | list):
                    if part in node and node[part] is not None:
                        problems.append(ConfigProblem(label, here, "is not a mapping, cannot "
                                                                   "set a key inside it"))
                        break
                    node[part] = {}
                node = node[part]
        else:
            last = path[-1]
            if isinstance(node, list):
                if not isinstance(last, int) or last >= len(node):
                    problems.append(ConfigProblem(label, format_path(path),
                                                  f"no list item {last} (the list has "
                                                  f"{len(node)})"))
                    continue
            elif not isinstance(node, dict):
                problems.append(ConfigProblem(label, format_path(path[:-1]), "is not a mapping"))
                continue
            node[last] = value
            set_paths.add(path)
            _forget(origins, path)
            origins[path] = label
    for path, other in _DURATION.items():
        if path in set_paths and other not in set_paths:
            run = data.get("run")
            if isinstance(run, dict) and run.get(other[1]) is not None and \
                    data["run"].get(path[1]) is not None:
                del run[other[1]]
    return data, problems
