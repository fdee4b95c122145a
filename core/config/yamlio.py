"""YAML reading for scenarios: duplicate keys reported, YAML 1.2 numbers and booleans, includes.

PyYAML follows YAML 1.1, where ``1e-3`` (no dot) is a string, ``off``/``no`` are booleans and a
repeated key silently replaces the first; all three are traps in a config file, so
:class:`ScenarioLoader` reads ``1e-3`` as a float, only ``true``/``false`` as booleans, and
records every duplicate key with its line.

Hostile input is refused with one problem naming the file (and the line and column where
there is one): bytes that are not UTF-8 (``not UTF-8 text: byte 0xe9 at line 2, column 9``),
control characters, files over :data:`MAX_BYTES`, nesting deeper than :data:`MAX_DEPTH`, more
than :data:`MAX_INCLUDES` includes, and
every anchor and alias (``&a``/``*a``: refused, not expanded, so an alias bomb of a few hundred
bytes costs nothing; ``include:`` shares blocks between files instead).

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

__all__ = ["INCLUDE_KEY", "MAX_BYTES", "MAX_DEPTH", "MAX_INCLUDED_BYTES", "MAX_INCLUDES",
           "ScenarioLoader", "load_yaml_file", "not_utf8", "parse_value", "resolve_includes"]

INCLUDE_KEY = "include"

_FLOAT = re.compile(
    r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
    |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
    |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
    |[-+]?\.(?:inf|Inf|INF)
    |\.(?:nan|NaN|NAN))$""",
    re.X,
)


#: Largest scenario (or included) file [bytes]; PyYAML reads about 1 MB in several seconds.
MAX_BYTES = 1 << 20

#: Most ``include:`` files loaded for one scenario (each time a file is included counts) and
#: most bytes they hold together.
MAX_INCLUDES = 256
MAX_INCLUDED_BYTES = 8 << 20

#: Deepest nesting of mappings and lists a scenario file may have (a real one has about 8).
MAX_DEPTH = 64

_NO_ALIASES = ("anchors (&name) and aliases (*name) are not allowed in a scenario file; use "
               "include: to share a block")


class ScenarioLoader(yaml.SafeLoader):
    """Safe loader that reads ``1e-3`` as a float and records duplicate keys.

    Anchors and aliases are refused where they stand (an alias bomb of a few hundred bytes
    would otherwise expand to gigabytes); so is nesting deeper than :data:`MAX_DEPTH`.
    """

    def __init__(self, stream: Any):
        super().__init__(stream)
        self.duplicates: list[tuple[str, int]] = []
        self._depth = 0

    def compose_node(self, parent: Any, index: Any) -> Any:
        event = self.peek_event()
        if isinstance(event, yaml.AliasEvent) or getattr(event, "anchor", None) is not None:
            raise yaml.composer.ComposerError(None, None, _NO_ALIASES, event.start_mark)
        if isinstance(event, yaml.CollectionStartEvent):
            if self._depth >= MAX_DEPTH:
                raise yaml.composer.ComposerError(
                    None, None, f"nested deeper than {MAX_DEPTH} levels of mappings and lists",
                    event.start_mark)
            self._depth += 1
            try:
                return super().compose_node(parent, index)
            finally:
                self._depth -= 1
        return super().compose_node(parent, index)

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
        raw = path.read_bytes()
    except OSError as exc:
        return None, [ConfigProblem(display, "", f"cannot read file: {exc.strerror or exc}")]
    if len(raw) > MAX_BYTES:
        return None, [ConfigProblem(display, "", f"file of {len(raw):,} bytes; a scenario file "
                                                 f"may hold at most {MAX_BYTES:,} bytes")]
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        return None, [ConfigProblem(display, "", not_utf8(raw, exc))]
    try:
        loader = ScenarioLoader(text)
    except yaml.reader.ReaderError as exc:  # a control character: line and column, not offset
        before = text[: exc.position]
        line, column = before.count("\n") + 1, len(before) - (before.rfind("\n") + 1) + 1
        return None, [ConfigProblem(display, "", f"invalid YAML: line {line}, column {column}: "
                                                 f"control character #x{exc.character:04x} is "
                                                 "not allowed")]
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


def not_utf8(raw: bytes, exc: UnicodeDecodeError) -> str:
    """``not UTF-8 text: byte 0xff at line 3, column 7 (...)`` for a decoding error."""
    before = raw[: exc.start]
    line = before.count(b"\n") + 1
    column = len(before) - (before.rfind(b"\n") + 1) + 1
    return (f"not UTF-8 text: byte 0x{raw[exc.start]:02x} at line {line}, column {column} "
            "(save the file as UTF-8)")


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
    budget: dict | None = None,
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
    budget : dict, optional
        ``{"files", "bytes", "said"}``: what may still be included (default
        :data:`MAX_INCLUDES` files and :data:`MAX_INCLUDED_BYTES` bytes for the whole
        scenario): a file included at many keys counts each time, so an include bomb (two
        includes of a file that includes twice ...) stops at the limit with one problem.
    """
    if budget is None:
        budget = {"files": MAX_INCLUDES, "bytes": MAX_INCLUDED_BYTES, "said": False}
    if isinstance(node, list):
        return [resolve_includes(v, file, display, root, origins, problems, (*path, i), stack,
                                 budget) for i, v in enumerate(node)]
    if not isinstance(node, dict):
        return node
    before = set(origins)
    local = {k: resolve_includes(v, file, display, root, origins, problems, (*path, k), stack,
                                 budget)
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
        budget["files"] -= 1
        budget["bytes"] -= inc.stat().st_size
        if budget["files"] < 0 or budget["bytes"] < 0:
            if not budget["said"]:
                problems.append(ConfigProblem(display, where, f"more than {MAX_INCLUDES} "
                                              f"includes or {MAX_INCLUDED_BYTES:,} included "
                                              "bytes in the scenario (a file included in a "
                                              "block that is itself included many times?)"))
                budget["said"] = True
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
                                (*stack, file.resolve()), budget)
        _mark(data, path, inc_display, origins, overwrite=False)
        base = _deep_merge(base, data)
    origins.pop(path, None)  # the mapping itself belongs to the file that includes
    for key, value in local.items():
        _mark(value, (*path, key), display, origins, overwrite=True, keep=inner)
    return _deep_merge(base, local)
