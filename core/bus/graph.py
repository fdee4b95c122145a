"""Wiring of the plugin graph: connections, checks, and ordering over feedthrough edges.

Every problem found is collected and raised together as a ``BusBuildError``, naming the
plugin and the signal at fault.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from vortexhub.core.bus.plugin import PluginSpec, Role
from vortexhub.core.bus.signal import Signal
from vortexhub.core.units import same


@dataclass(frozen=True)
class Connection:
    """An explicit edge from an output to an input.

    Parameters
    ----------
    src : str
        Output signal name.
    dst : str
        Input signal name, or ``plugin:input`` to address one consumer only.
    delay : int
        Delay in base ticks (0 = same instant). A delayed edge breaks a feedthrough cycle.
    start : Any
        Value seen by the consumer during the first ``delay`` ticks (default: the input's start).
    """

    src: str
    dst: str
    delay: int = 0
    start: Any = None

    def matches(self, plugin: str, input_name: str) -> bool:
        """Whether this connection feeds ``input_name`` of ``plugin``."""
        return self.dst in (input_name, f"{plugin}:{input_name}")


@dataclass(frozen=True)
class Edge:
    """A resolved input: which output feeds which input of which plugin."""

    producer: str
    src: Signal
    consumer: str
    dst: Signal
    delay: int = 0
    start: Any = None


@dataclass
class Wiring:
    """The resolved graph: outputs by name, input edges per plugin, execution order."""

    producers: dict[str, str]
    outputs: dict[str, Signal]
    edges: dict[str, list[Edge]]
    order: list[str]


def _units_equal(a: str, b: str) -> bool:
    """Same unit algebraically (``N*m`` is ``m*N``, ``N`` is not ``kN``)."""
    return same(a, b)


def resolve(specs: dict[str, PluginSpec], connections: list[Connection]) -> Wiring:
    """Resolve inputs to outputs, check them, and order the participants.

    Parameters
    ----------
    specs : dict
        Plugin name -> its spec, in declaration order.
    connections : list of Connection
        Explicit edges from the scenario.

    Returns
    -------
    Wiring

    Raises
    ------
    BusBuildError
        With every problem found: duplicate producers, unconnected inputs, unknown connection
        ends, unit or shape mismatches, zero-delay feedthrough cycles (printed).
    """
    from vortexhub.core.bus.status import BusBuildError

    problems: list[str] = []
    producers: dict[str, str] = {}
    outputs: dict[str, Signal] = {}
    for name, spec in specs.items():
        for sig in spec.outputs:
            if sig.name in producers:
                problems.append(f"signal '{sig.name}' is produced by both "
                                f"'{producers[sig.name]}' and '{name}'")
                continue
            producers[sig.name] = name
            outputs[sig.name] = sig

    used = [False] * len(connections)
    edges: dict[str, list[Edge]] = {name: [] for name in specs}
    for name, spec in specs.items():
        for sig in spec.inputs:
            hits = [i for i, c in enumerate(connections) if c.matches(name, sig.name)]
            for i in hits:
                used[i] = True
            if len(hits) > 1:
                problems.append(f"input '{sig.name}' of '{name}' has {len(hits)} connections")
                continue
            conn = connections[hits[0]] if hits else None
            src_name = conn.src if conn else sig.name
            if src_name not in outputs:
                if conn is not None:
                    problems.append(f"connection {conn.src} -> {conn.dst}: no plugin outputs "
                                    f"'{conn.src}'{_hint(conn.src, outputs)}")
                elif not sig.optional:
                    problems.append(f"input '{sig.name}' of '{name}' is not connected: no plugin "
                                    f"outputs it{_hint(sig.name, outputs)}")
                continue
            src = outputs[src_name]
            if not _units_equal(src.unit, sig.unit):
                problems.append(f"unit mismatch: '{src_name}' [{src.unit}] of "
                                f"'{producers[src_name]}' feeds '{sig.name}' [{sig.unit}] of "
                                f"'{name}'")
            if np.dtype(sig.dtype) == np.bool_ and np.dtype(src.dtype) != np.bool_:
                problems.append(f"type mismatch: '{src_name}' ({src.dtype}) of "
                                f"'{producers[src_name]}' feeds the boolean input '{sig.name}' "
                                f"of '{name}' (give a boolean signal, or a threshold where the "
                                "consumer offers one)")
            if not sig.shape_matches(src.shape):
                problems.append(f"shape mismatch: '{src_name}' {src.shape} of "
                                f"'{producers[src_name]}' feeds '{sig.name}' {sig.shape} of "
                                f"'{name}'")
            delay = conn.delay if conn else 0
            if delay < 0:
                problems.append(f"connection {conn.src} -> {conn.dst}: delay must be >= 0")
            edges[name].append(Edge(producers[src_name], src, name, sig, delay,
                                    conn.start if conn else None))
    for i, conn in enumerate(connections):
        if not used[i]:
            inputs = {s.name for spec in specs.values() for s in spec.inputs}
            problems.append(f"connection {conn.src} -> {conn.dst}: no plugin has the input "
                            f"'{conn.dst}'{_hint(conn.dst.split(':')[-1], inputs)}")

    participants = [n for n, s in specs.items() if s.role == Role.PARTICIPANT]
    order, cycle = _topological_order(participants, specs, edges)
    if cycle:
        problems.append("zero-delay feedthrough cycle: " + cycle)
    if problems:
        raise BusBuildError(problems)
    return Wiring(producers, outputs, edges, order)


def _hint(name: str, candidates) -> str:
    import difflib

    close = difflib.get_close_matches(name, list(candidates), n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""


def _dependencies(participants, specs, edges) -> dict[str, list[tuple[str, str]]]:
    """For each participant, the (producer, signal) it must run after."""
    deps: dict[str, list[tuple[str, str]]] = {n: [] for n in participants}
    for name in participants:
        if not specs[name].any_feedthrough:
            continue
        for e in edges[name]:
            if e.delay == 0 and e.producer in deps:
                deps[name].append((e.producer, e.src.name))
    return deps


def _topological_order(participants, specs, edges) -> tuple[list[str], str]:
    """Kahn's algorithm, stable in declaration order; returns (order, printed cycle or '')."""
    deps = _dependencies(participants, specs, edges)
    remaining = {n: {p for p, _ in deps[n]} for n in participants}
    order: list[str] = []
    while True:
        ready = [n for n in participants if n in remaining and not remaining[n]]
        if not ready:
            break
        nxt = ready[0]
        order.append(nxt)
        del remaining[nxt]
        for other in remaining.values():
            other.discard(nxt)
    if not remaining:
        return order, ""
    return order, _find_cycle(remaining, deps)


def _find_cycle(remaining: dict[str, set[str]], deps) -> str:
    """Walk back along unresolved dependencies until a plugin repeats; print that loop."""
    start = next(iter(remaining))
    path = [start]
    while True:
        cur = path[-1]
        prev = next(p for p in sorted(remaining[cur]))
        if prev in path:
            loop = path[path.index(prev):] + [prev]
            break
        path.append(prev)
    loop = loop[::-1]  # producer -> consumer direction
    parts = []
    for a, b in zip(loop, loop[1:], strict=False):
        sig = next(s for p, s in deps[b] if p == a)
        parts.append(f"{a} --{sig}--> ")
    return "".join(parts) + loop[-1]
