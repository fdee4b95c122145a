"""What the config loader needs from plugin discovery: installed names, classes, roles.

Classes are loaded through :func:`vortexhub.core.bus.registry.load_plugin_class` (entry points
in the group ``vortexhub.plugins``, or ``module:Class``), which raises; here
:func:`try_load_plugin_class` turns any failure into one readable message instead, so that it
can be reported with the other config problems.

What a ``use: module:Class`` may import (:func:`use_problem`, checked before anything is
imported): the module of an installed plugin (its entry point's module, e.g.
``vortexhub.plugins.mcap.logger:McapLogger``), a module in the scenario's own folder (a file
``<module>.py`` or a package folder next to the scenario: importing it runs its code, as
``make`` runs a Makefile), or a module the calling Python program has already imported
(importing it again runs nothing). Anything else, the standard library and site-packages
modules that are not registered plugins included (``use: this:s``), is refused unimported.
"""

from __future__ import annotations

import importlib.util
import sys
from importlib.machinery import PathFinder
from pathlib import Path

from vortexhub.core.bus import Observer, registry

__all__ = ["installed_plugins", "is_observer", "try_load_plugin_class", "use_problem"]


def installed_plugins() -> dict[str, str]:
    """Installed plugins: ``{name: "module:Class"}`` from the entry points, sorted by name."""
    return {name: ep.value for name, ep in sorted(registry.available_plugins().items())}


def _origin(spec) -> str:
    """Where a module spec comes from (its file, or its package folder)."""
    if spec.origin not in (None, "namespace", "built-in", "frozen"):
        return str(Path(spec.origin).resolve())
    locations = list(spec.submodule_search_locations or [])
    return str(Path(locations[0]).resolve()) if locations else str(spec.origin)


def use_problem(use: str, base_dir: str | Path | None = None) -> str | None:
    """Why ``use: module:Class`` may not be imported, or ``None`` (see the module docstring).

    Nothing is imported to decide (a top-level module is only looked up), so a refused
    module's code never runs. An installed plugin name (no ``:``) is always allowed.

    Parameters
    ----------
    use : str
        The ``use:`` value.
    base_dir : path, optional
        The scenario's folder.
    """
    if ":" not in use:
        return None
    module, _, attr = use.partition(":")
    if not module or not attr or ":" in attr:
        return f"expected an installed plugin name or module:Class (got {use!r})"
    if any(ep.module == module for ep in registry.available_plugins().values()):
        return None  # the module of a registered plugin
    if module in sys.modules:
        return None  # already imported by the calling program: importing runs nothing
    top = module.split(".")[0]
    folder = Path(base_dir).resolve() if base_dir is not None else None
    local = PathFinder.find_spec(top, [str(folder)]) if folder is not None else None
    if local is not None:
        try:
            found = importlib.util.find_spec(top)  # a top-level name: looked up, not run
        except (ImportError, ValueError):
            found = None
        if found is not None and _origin(found) != _origin(local):
            return (f"module '{top}' in the scenario's folder is hidden by '{_origin(found)}' "
                    f"(an installed or standard module of the same name); rename "
                    f"'{_origin(local)}'")
        return None
    where = f" ({folder})" if folder is not None else ""
    return (f"cannot import '{module}': use: takes an installed plugin name "
            f"({', '.join(installed_plugins()) or 'none'}) or module:Class with the module in "
            f"the scenario's folder{where}; other modules (standard library, site-packages) "
            "are not imported")


def try_load_plugin_class(use: str,
                          base_dir: str | Path | None = None) -> tuple[type | None, str]:
    """Load the class named by ``use``; return ``(cls, "")`` or ``(None, why)``.

    Parameters
    ----------
    use : str
        Entry-point name or ``module:Class``.
    base_dir : path, optional
        The scenario's folder, where a ``module:Class``'s module may live
        (:func:`use_problem`).
    """
    why = use_problem(use, base_dir)
    if why is not None:
        return None, why
    try:
        return registry.load_plugin_class(use), ""
    except (registry.PluginNotFound, TypeError) as exc:
        return None, str(exc)
    except Exception as exc:  # noqa: BLE001 - a plugin that fails to import is reported
        return None, f"cannot load plugin '{use}': {type(exc).__name__}: {exc}"


def is_observer(cls: type) -> bool:
    """True if ``cls`` is an ``Observer`` (disabled on error by default)."""
    return isinstance(cls, type) and issubclass(cls, Observer)
