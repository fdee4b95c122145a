"""Plugin discovery: entry points in the group ``vortexhub.plugins``, or ``module:Class``."""

from __future__ import annotations

import difflib
import importlib
from importlib.metadata import EntryPoint, entry_points

from vortexhub.core.bus.plugin import Plugin

GROUP = "vortexhub.plugins"


class PluginNotFound(LookupError):  # noqa: N818 - reads better at the call site
    """No plugin of that name is installed; the message suggests the closest one."""


def available_plugins() -> dict[str, EntryPoint]:
    """Installed plugins by entry-point name (loaded lazily)."""
    return {ep.name: ep for ep in entry_points(group=GROUP)}


def suggest(name: str) -> str:
    """' (did you mean 'x'?)' for the closest installed plugin name, or ''."""
    close = difflib.get_close_matches(name, list(available_plugins()), n=1, cutoff=0.5)
    return f" (did you mean '{close[0]}'?)" if close else ""


def load_plugin_class(use: str) -> type[Plugin]:
    """Resolve a scenario's ``use:`` value to a plugin class.

    Parameters
    ----------
    use : str
        An entry-point name (``jsbsim``) or ``package.module:ClassName``.

    Raises
    ------
    PluginNotFound
        If nothing of that name is installed or importable.
    TypeError
        If the object found is not a ``Plugin`` subclass.
    """
    if ":" in use:
        module_name, _, attr = use.partition(":")
        try:
            obj = getattr(importlib.import_module(module_name), attr)
        except (ImportError, AttributeError) as exc:
            raise PluginNotFound(f"cannot import plugin '{use}': {exc}") from exc
    else:
        eps = available_plugins()
        if use not in eps:
            known = ", ".join(sorted(eps)) or "none"
            raise PluginNotFound(f"unknown plugin '{use}'{suggest(use)}; installed: {known}")
        obj = eps[use].load()
    if not (isinstance(obj, type) and issubclass(obj, Plugin)):
        raise TypeError(f"plugin '{use}' resolves to {obj!r}, which is not a Plugin subclass")
    return obj
