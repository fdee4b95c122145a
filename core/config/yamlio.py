"""YAML reading for scenarios: duplicate keys reported, YAML 1.2 numbers and booleans, includes.

PyYAML follows YAML 1.1, where ``1e-3`` (no dot) is a string, ``off``/``no`` are booleans and a
repeated key silently replaces the first; all three are traps in a config file, so
:class:`ScenarioLoader` reads ``1e-3`` as a float, only ``true``/``false`` as booleans, and
records every duplicate key with its line.

Includes: a mapping may hold ``include: other.yaml`` (or a list of files). The included file's
mapping is the base and the keys written next to ``include`` override it (deep merge). The path is
relative to the file that holds the ``include``; includes may nest; a cycle is an error.
"""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Any

import yaml

from vortexhub.core.config.errors import ConfigProblem, format_path

__all__ = ["INCLUDE_KEY", "ScenarioLoader", "load_yaml_file", "parse_value", "resolve_includes"]

INCLUDE_KEY = "include"

_FLOAT = re.compile(
    r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
    |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
    |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
    |[-+]?\.(?:inf|Inf|INF)
    |\.(?:nan|NaN|NAN))$""",
    re.X,
)


class ScenarioLoader(yaml.SafeLoader):
    """Safe loader that reads ``1e-3`` as a float and records duplicate keys."""

    def __init__(self, stream: Any):
        super().__init__(stream)
        self.duplicates: list[tuple[str, int]] = []

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict:
        seen: set[Any] = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            if not isinstance(key, str | int | float | bool):
                continue
            if key in seen:
                self.duplicates.append((str(key), key_node.start_mark.line + 1))
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


_BOOL = re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$")

# YAML 1.2 rules for numbers and booleans: the 1.1 float rule needs a dot (1e-3 would be a
# string) and the 1.1 booleans include yes/no/on/off (a plugin named `off` would be False).
_REPLACED = ("tag:yaml.org,2002:float", "tag:yaml.org,2002:bool")
ScenarioLoader.yaml_implicit_resolvers = {
    first: [(tag, rx) for tag, rx in resolvers if tag not in _REPLACED]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
ScenarioLoader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT, list("-+0123456789."))
ScenarioLoader.add_implicit_resolver("tag:yaml.org,2002:bool", _BOOL, list("tTfF"))


def parse_value(text: str) -> Any:
    """Parse one ``--set`` value as YAML (``0.5``, ``[1, 2]``, ``{a: 1}``, ``true``, ``null``)."""
    try:
        return yaml.load(text, Loader=ScenarioLoader) if text.strip() else None
    except yaml.YAMLError:
        return text


def load_yaml_file(path: Path, display: str) -> tuple[Any, list[ConfigProblem]]:
    """Read one YAML file; return its data and the problems found (syntax, duplicate keys).

    Parameters
    ----------
    path : pathlib.Path
        File to read.
    display : str
        Name used for the file in problems.
    """
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        return None, [ConfigProblem(display, "", f"cannot read file: {exc.strerror or exc}")]
    loader = ScenarioLoader(text)
    try:
        data = loader.get_single_data()
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark
        where = f"line {mark.line + 1}, column {mark.column + 1}: " if mark else ""
        return None, [ConfigProblem(display, "", f"invalid YAML: {where}{exc.problem}")]
    except yaml.YAMLError as exc:
        return None, [ConfigProblem(display, "", f"invalid YAML: {exc}")]
    finally:
        loader.dispose()
    problems = [
        ConfigProblem(display, "", f"line {line}: key '{key}' appears twice (the last one wins "
                                   "in YAML; remove one)")
        for key, line in loader.duplicates
    ]
    return data, problems


def _deep_merge(base: Any, over: Any) -> Any:
    if isinstance(base, dict) and isinstance(over, dict):
        merged = dict(base)
        for key, value in over.items():
            merged[key] = _deep_merge(base.get(key), value) if key in base else value
        return merged
    return over


def _mark(node: Any, path: tuple, display: str, origins: dict, overwrite: bool,
          keep: set = frozenset()) -> None:
    if overwrite and path not in keep:
        origins[path] = display
    else:
        origins.setdefault(path, display)
    if isinstance(node, dict):
        for key, value in node.items():
            _mark(value, (*path, key), display, origins, overwrite, keep)
    elif isinstance(node, list):
        for i, value in enumerate(node):
            _mark(value, (*path, i), display, origins, overwrite, keep)


def resolve_includes(
    node: Any,
    file: Path,
    display: str,
    root: Path,
    origins: dict,
    problems: list[ConfigProblem],
    path: tuple = (),
    stack: tuple[Path, ...] = (),
) -> Any:
    """Replace every ``include:`` by the included mapping, merged under the local keys.

    Parameters
    ----------
    node : object
        Parsed YAML of ``file`` (or a part of it, at key path ``path``).
    file : pathlib.Path
        File that holds ``node``; includes are relative to its folder.
    display : str
        Name of ``file`` in problems.
    root : pathlib.Path
        Folder of the scenario file; included files are displayed relative to it.
    origins : dict
        Filled with ``key path tuple -> display name`` for every value that came from an
        included file.
    problems : list of ConfigProblem
        Appended to.
    """
    if isinstance(node, list):
        return [resolve_includes(v, file, display, root, origins, problems, (*path, i), stack)
                for i, v in enumerate(node)]
    if not isinstance(node, dict):
        return node
    before = set(origins)
    local = {k: resolve_includes(v, file, display, root, origins, problems, (*path, k), stack)
             for k, v in node.items() if k != INCLUDE_KEY}
    inner = set(origins) - before  # marks of includes nested inside the local keys
    if INCLUDE_KEY not in node:
        return local
    targets = node[INCLUDE_KEY]
    targets = [targets] if isinstance(targets, str) else targets
    where = format_path([*path, INCLUDE_KEY])
    if not isinstance(targets, list) or not all(isinstance(t, str) for t in targets):
        problems.append(ConfigProblem(display, where, "expected a file name or a list of them "
                                                      f"(got {node[INCLUDE_KEY]!r})"))
        return local
    base: dict = {}
    for target in targets:
        inc = (file.parent / target).resolve()
        inc_display = os.path.relpath(inc, root)
        if inc in stack or inc == file.resolve():
            problems.append(ConfigProblem(display, where, f"include cycle through '{target}'"))
            continue
        if not inc.is_file():
            problems.append(ConfigProblem(display, where, f"no such file '{target}' "
                                                          f"(looked for {inc})"))
            continue
        data, found = load_yaml_file(inc, inc_display)
        problems.extend(found)
        if data is None:
            continue
        if not isinstance(data, dict):
            problems.append(ConfigProblem(inc_display, "", "the file must hold a mapping (key: "
                                                           f"value) to be included at {where}"))
            continue
        data = resolve_includes(data, inc, inc_display, root, origins, problems, path,
                                (*stack, file.resolve()))
        _mark(data, path, inc_display, origins, overwrite=False)
        base = _deep_merge(base, data)
    origins.pop(path, None)  # the mapping itself belongs to the file that includes
    for key, value in local.items():
        _mark(value, (*path, key), display, origins, overwrite=True, keep=inner)
    return _deep_merge(base, local)
