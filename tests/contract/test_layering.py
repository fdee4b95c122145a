"""One direction of dependency between the rooms, and no module over the size limit.

The rules (stated in the package docstrings of ``core``, ``adapters`` and ``plugins``):

- ``core`` imports no ``vortexhub.plugins``, no ``vortexhub.adapters`` and no top-level module
  (``vortexhub.cli``, ``runner``, ``replay``, ``simulation``, ``from vortexhub import ...``),
  and never ``fmm3dpy`` (a test/benchmark reference);
- an adapter imports no ``vortexhub.core.bus``, no ``vortexhub.plugins`` and no top-level
  module;
- a plugin imports no top-level module.

Every ``import`` and ``from ... import`` of every ``.py`` file is read from its syntax tree,
including imports inside functions (lazy ones) and ``importlib.import_module("...")`` with a
literal name, so a rule cannot be kept by hiding the import in a function.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
ROOMS = {"core": "vortexhub.core", "adapters": "vortexhub.adapters",
         "plugins": "vortexhub.plugins"}
SUBPACKAGES = {"core", "adapters", "plugins", "configs"}  # vortexhub.<these> are not top-level
MAX_LINES = 550


def module_name(path: Path) -> str:
    """Import name of a file under core/, adapters/, plugins/ or vortexhub/."""
    rel = path.relative_to(ROOT).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(["vortexhub", *parts] if parts[0] in ROOMS else parts)


def imported_names(source: str, module: str, is_package: bool = False) -> list[tuple[int, str]]:
    """(line, dotted name) of everything a module imports; ``from vortexhub import x`` gives
    ``vortexhub.x``, relative imports are resolved against ``module``."""
    out = []
    package = module if is_package else module.rpartition(".")[0]
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            out += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")
                anchor = anchor[:len(anchor) - (node.level - 1)]
                base = ".".join(anchor + ([base] if base else []))
            # ``from pkg import x``: x may be a submodule (``from vortexhub.core import bus``)
            out += ([] if base == "vortexhub" or not node.module else [(node.lineno, base)])
            out += [(node.lineno, f"{base}.{a.name}") for a in node.names]
        elif (isinstance(node, ast.Call) and node.args
              and isinstance(node.args[0], ast.Constant) and isinstance(node.args[0].value, str)
              and (getattr(node.func, "attr", None) == "import_module"
                   or getattr(node.func, "id", None) == "import_module")):
            out.append((node.lineno, node.args[0].value))
    return out


def _under(name: str, prefix: str) -> bool:
    return name == prefix or name.startswith(prefix + ".")


def _top_level(name: str) -> bool:
    """A top-level vortexhub module (cli, runner, replay, simulation, __version__ ...)."""
    parts = name.split(".")
    return parts[0] == "vortexhub" and (len(parts) == 1 or parts[1] not in SUBPACKAGES)


def violations(room: str, module: str, source: str, is_package: bool = False) -> list[str]:
    """The layering rules broken by one module of ``room``."""
    bad, seen = [], set()
    for line, name in imported_names(source, module, is_package):
        if room == "core":
            why = ("plugins" if _under(name, "vortexhub.plugins")
                   else "adapters" if _under(name, "vortexhub.adapters")
                   else "a top-level vortexhub module" if _top_level(name)
                   else "fmm3dpy (a test/benchmark reference)" if _under(name, "fmm3dpy")
                   else None)
        elif room == "adapters":
            why = ("the bus" if _under(name, "vortexhub.core.bus")
                   else "plugins" if _under(name, "vortexhub.plugins")
                   else "a top-level vortexhub module" if _top_level(name) else None)
        else:
            why = "a top-level vortexhub module" if _top_level(name) else None
        if why and (line, why) not in seen:
            seen.add((line, why))
            bad.append(f"{module}:{line}: imports {name} ({room} never imports {why})")
    return bad


def _files(*folders: str) -> list[Path]:
    return sorted(p for f in folders for p in (ROOT / f).rglob("*.py")
                  if "__pycache__" not in p.parts)


@pytest.mark.parametrize("room", sorted(ROOMS))
def test_dependencies_point_one_way(room):
    files = _files(room)
    assert files, f"no Python files under {room}/"
    bad = []
    for path in files:
        bad += violations(room, module_name(path), path.read_text(encoding="utf-8"),
                          path.name == "__init__.py")
    assert not bad, "\n".join(bad)


@pytest.mark.parametrize(("room", "source", "caught"), [
    ("core", "from vortexhub.plugins.mcap import logger", True),
    ("core", "def f():\n    import vortexhub.adapters.jsbsim", True),
    ("core", "from vortexhub import __version__", True),
    ("core", "from vortexhub.runner import run", True),
    ("core", "import vortexhub.replay", True),
    ("core", "import importlib\nimportlib.import_module('vortexhub.simulation')", True),
    ("core", "import fmm3dpy", True),
    ("core", "from ...plugins import vtk", True),  # relative, from vortexhub.core.vpm.x
    ("core", "from vortexhub.core.bus import Signal\nfrom . import kernels", False),
    ("adapters", "from vortexhub.core.bus.status import Status", True),
    ("adapters", "from vortexhub.core import bus", True),
    ("adapters", "from vortexhub.plugins.mcap import codec", True),
    ("adapters", "from vortexhub.core.kinematics.frames import dcm_from_euler", False),
    ("plugins", "from vortexhub import __version__", True),
    ("plugins", "def setup():\n    from vortexhub.replay import open", True),
    ("plugins", "from vortexhub.adapters.mcap_recording import open", False),
    ("plugins", "from vortexhub.core.bus import Plugin", False),
])
def test_the_scan_catches_what_it_should(room, source, caught):
    module = {"core": "vortexhub.core.vpm.x", "adapters": "vortexhub.adapters.x",
              "plugins": "vortexhub.plugins.x.y"}[room]
    assert bool(violations(room, module, source)) is caught


def test_no_module_over_the_size_limit():
    counts = {p.relative_to(ROOT).as_posix(): len(p.read_text(encoding="utf-8").splitlines())
              for p in _files("core", "adapters", "plugins", "vortexhub")}
    over = {p: n for p, n in counts.items() if n > MAX_LINES}
    assert not over, f"modules over {MAX_LINES} lines (split them): {over}"
