"""Setup-time resources: typed objects one plugin provides and another requires.

Signals carry values that change every tick. Some things a plugin needs are fixed for the
whole run and known before it starts — the vehicle's mass properties that the engine's vehicle
file holds and the flight dynamics need, for instance. Such a thing is a **resource**:

- the provider declares it in ``PluginSpec.provides`` and returns its value from
  :meth:`~vortexhub.core.bus.plugin.Plugin.resources` (pure, called at build, after ``spec``);
- the consumer declares it in ``PluginSpec.requires`` and finds it in ``ctx.resources`` at
  setup, which holds exactly the resources it declared (reading any other name is an error);
- :meth:`~vortexhub.core.bus.scheduler.Bus.build` resolves every requirement before anything
  runs: one provider per name, a value of the declared type, a provider for every required
  (non-optional) resource. ``vortexhub check`` builds the bus, so "check OK" means the
  resources are there.

Resource names follow the signal names' ``group/quantity`` form (``vehicle/mass``); the
shared ones are declared in :mod:`vortexhub.core.signals`.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import Any

__all__ = ["HOST", "DeclaredView", "Resource", "resolve_resources"]


@dataclass(frozen=True)
class Resource:
    """A typed setup-time object that one plugin provides and others may require.

    Parameters
    ----------
    name : str
        Global name, ``group/quantity`` (``vehicle/mass``).
    type : type
        Class every value must be an instance of.
    optional : bool
        For requirements: the consumer copes without it (it is then absent from
        ``ctx.resources``).
    doc : str
        One line saying what the object is.
    """

    name: str
    type: type
    optional: bool = False
    doc: str = ""

    def __post_init__(self) -> None:
        if not self.name or self.name.startswith("/") or self.name.endswith("/"):
            raise ValueError(f"resource name {self.name!r}: expected 'group/quantity'")

    def with_optional(self, optional: bool) -> Resource:
        """The same resource, required (``False``) or optional (``True``)."""
        return Resource(self.name, self.type, optional, self.doc)


class DeclaredView(Mapping[str, Any]):
    """Read-only mapping that holds only what a plugin declared, and says so when asked more.

    Used for ``ctx.resources`` (the plugin's ``requires``) and for the values an observer sees
    in its snapshot (its ``inputs``, unless it declared ``observe_all``). Looking up a name the
    plugin did not declare raises a ``KeyError`` naming the plugin and the name.

    Parameters
    ----------
    plugin : str
        Name of the plugin the view is for.
    kind : str
        What the names are (``"resource"``, ``"signal"``), for the messages.
    declared : iterable of str
        The names the plugin declared.
    values : Mapping
        Values by name; those not declared are left out.
    where : str
        Where the plugin declares them (for the message), e.g. ``"spec().requires"``.
    """

    def __init__(self, plugin: str, kind: str, declared, values: Mapping[str, Any],
                 where: str):
        self._plugin, self._kind, self._where = plugin, kind, where
        self._declared = frozenset(declared)
        self._values = {k: v for k, v in values.items() if k in self._declared}

    def __getitem__(self, name: str) -> Any:
        if name not in self._declared:
            shown = ", ".join(sorted(self._declared)[:8]) or "none"
            raise KeyError(f"plugin '{self._plugin}' reads {self._kind} '{name}', which it did "
                           f"not declare in {self._where} (declared: {shown})")
        if name not in self._values:
            raise KeyError(f"plugin '{self._plugin}': optional {self._kind} '{name}' is not "
                           "provided in this run")
        return self._values[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._values)

    def __len__(self) -> int:
        return len(self._values)

    def __contains__(self, name: object) -> bool:
        return name in self._values

    def __repr__(self) -> str:
        return f"DeclaredView({self._plugin!r}, {self._kind}s={sorted(self._values)})"


HOST = "the run"  # provider name of the resources the front end gives the bus


def resolve_resources(plugins: Mapping[str, Any], specs: Mapping[str, Any],
                      host: Mapping[str, Any] | None = None) -> tuple[dict[str, Any], list[str]]:
    """Collect the provided resources, check their types, match every requirement.

    Parameters
    ----------
    plugins : Mapping[str, Plugin]
        Plugins by name (``resources()`` is called on those whose spec provides something).
    specs : Mapping[str, PluginSpec]
        Their specs.
    host : Mapping[str, Any], optional
        Resources the front end provides (``run/config``: the resolved scenario).

    Returns
    -------
    values : dict
        Resource values by name.
    problems : list of str
        One line per problem: two providers, a value of the wrong type, a required resource
        without a provider, a ``resources()`` that raised.
    """
    problems: list[str] = []
    values: dict[str, Any] = dict(host or {})
    providers: dict[str, str] = {k: HOST for k in values}
    for name, spec in specs.items():
        if not spec.provides:
            continue
        try:
            given = dict(plugins[name].resources())
        except Exception as exc:  # noqa: BLE001 - like spec(): pure, reported as a problem
            problems.append(f"plugin '{name}': resources() raised {type(exc).__name__}: {exc}")
            continue
        for res in spec.provides:
            if res.name in providers:
                problems.append(f"resource '{res.name}' is provided by both plugin "
                                f"'{providers[res.name]}' and plugin '{name}'")
            elif res.name in given:  # a declared resource may be absent in a configuration
                if isinstance(given[res.name], res.type):
                    providers[res.name] = name
                    values[res.name] = given[res.name]
                else:
                    problems.append(f"plugin '{name}': resource '{res.name}' must be a "
                                    f"{res.type.__name__} (got {type(given[res.name]).__name__})")
    for name, spec in specs.items():
        for res in spec.requires:
            if res.name in values and not isinstance(values[res.name], res.type):
                problems.append(f"plugin '{name}' requires resource '{res.name}' as a "
                                f"{res.type.__name__}; plugin '{providers[res.name]}' provides "
                                f"a {type(values[res.name]).__name__}")
            elif res.name not in values and not res.optional:
                problems.append(f"plugin '{name}' requires resource '{res.name}' "
                                f"({res.doc or res.type.__name__}), and no plugin of the "
                                "scenario provides it")
    return values, problems
