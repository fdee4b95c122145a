"""What ``vortexhub serve`` accepts as a scenario from a client (security by default).

A scenario arrives as YAML text (or the name of a packaged scenario). Before it is loaded:

- the request is at most ``max_bytes`` (the service's request limit) and the text is read by
  the same hostile-input-safe reader as a scenario file (UTF-8, no control characters,
  anchors or aliases, nesting and size limits, duplicate keys reported:
  :func:`vortexhub.core.config.yamlio.load_yaml_file`);
- every ``use:`` is the name of an installed plugin: no ``module:Class`` (that would import
  code), and not ``remote`` unless the service allows it (a client could make the service
  connect to any endpoint);
- every ``include:`` and every value of a file-like key (``file``, ``path``, ``fmu``,
  ``folder``, ``dir`` and ``*_file``, ``*_path``, ``*_dir``) is a relative path that stays
  inside the allowed root (default: the packaged configs folder), so nothing outside it is
  read and nothing is uploaded;
- the run folder is the service's (``runs_root``); ``run.name`` is checked by the loader.

:func:`vet` returns the scenario mapping and the problems, each ``<request>: key: what``,
in the format of ``vortexhub check``.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from vortexhub.core.config.errors import ConfigProblem
from vortexhub.core.config.yamlio import load_yaml_file

__all__ = ["DISPLAY", "vet", "vet_mapping"]

DISPLAY = "<request>"
FILE_KEYS = ("file", "path", "fmu", "folder", "dir", "include")
FILE_SUFFIXES = ("_file", "_path", "_dir")


def _walk(node: Any, path: tuple = ()) -> Iterator[tuple[tuple, str, Any]]:
    """(path of the parent, key, value) of every mapping entry, depth first."""
    if isinstance(node, dict):
        for k, v in node.items():
            yield path, str(k), v
            yield from _walk(v, (*path, str(k)))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _walk(v, (*path, i))


def _inside(value: str, root: Path) -> bool:
    p = Path(value)
    if p.is_absolute() or value.startswith("~"):
        return False
    return (root / p).resolve().is_relative_to(root)


def vet_mapping(raw: Any, root: Path, allow_remote: bool = False) -> list[ConfigProblem]:
    """Problems of a parsed scenario under the service's rules (module docstring)."""
    from vortexhub.core.bus.registry import available_plugins

    if not isinstance(raw, dict):
        return [ConfigProblem(DISPLAY, "", "a scenario is a mapping")]
    root = root.resolve()
    installed = set(available_plugins())
    problems = []
    for parent, key, value in _walk(raw):
        where = ".".join(str(p) for p in (*parent, key))
        if key == "use" and len(parent) == 2 and parent[0] == "plugins":
            if not isinstance(value, str) or ":" in value or value not in installed:
                problems.append(ConfigProblem(DISPLAY, where, (
                    f"the service runs installed plugins only "
                    f"({', '.join(sorted(installed))}); got {value!r}")))
            elif value == "remote" and not allow_remote:
                problems.append(ConfigProblem(DISPLAY, where, "remote peers are not allowed "
                                              "by this service (vortexhub serve --allow-remote)"))
        elif key in FILE_KEYS or key.endswith(FILE_SUFFIXES):
            for v in value if isinstance(value, list) else [value]:
                if isinstance(v, str) and not _inside(v, root):
                    problems.append(ConfigProblem(DISPLAY, where, (
                        f"path {v!r} is outside the service's allowed root {root}")))
    return problems


def vet(text: str, root: Path, max_bytes: int,
        allow_remote: bool = False) -> tuple[dict | None, list[ConfigProblem]]:
    """Parse scenario YAML text and apply the service's rules; (mapping or None, problems)."""
    raw = text.encode("utf-8", "surrogatepass")
    if len(raw) > max_bytes:
        return None, [ConfigProblem(DISPLAY, "", f"scenario of {len(raw):,} bytes (the "
                                                 f"service takes at most {max_bytes:,})")]
    fd, name = tempfile.mkstemp(suffix=".yaml", prefix="vortexhub-request-")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(raw)
        data, problems = load_yaml_file(Path(name), DISPLAY)
    finally:
        os.unlink(name)
    if problems or data is None:
        return None, problems or [ConfigProblem(DISPLAY, "", "empty scenario")]
    problems = vet_mapping(data, root, allow_remote)
    return (None if problems else data), problems
