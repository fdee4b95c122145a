"""What the config loader needs from plugin discovery: installed names, classes, roles.

Classes are loaded through :func:`vortexhub.core.bus.registry.load_plugin_class` (entry points
in the group ``vortexhub.plugins``, or ``module:Class``), which raises; here
:func:`try_load_plugin_class` turns any failure into one readable message instead, so that it
can be reported with the other config problems.
"""

from __future__ import annotations

from vortexhub.core.bus import Observer, registry

__all__ = ["installed_plugins", "is_observer", "try_load_plugin_class"]


def installed_plugins() -> dict[str, str]:
    """Installed plugins: ``{name: "module:Class"}`` from the entry points, sorted by name."""
    return {name: ep.value for name, ep in sorted(registry.available_plugins().items())}


def try_load_plugin_class(use: str) -> tuple[type | None, str]:
    """Load the class named by ``use``; return ``(cls, "")`` or ``(None, why)``.

    Parameters
    ----------
    use : str
        Entry-point name or ``module:Class``.
    """
    try:
        return registry.load_plugin_class(use), ""
    except (registry.PluginNotFound, TypeError) as exc:
        return None, str(exc)
    except Exception as exc:  # noqa: BLE001 - a plugin that fails to import is reported
        return None, f"cannot load plugin '{use}': {type(exc).__name__}: {exc}"


def is_observer(cls: type) -> bool:
    """True if ``cls`` is an ``Observer`` (disabled on error by default)."""
    return isinstance(cls, type) and issubclass(cls, Observer)
