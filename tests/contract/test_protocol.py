"""The plugin protocol's rules (core/bus/plugin.py) hold, and a plugin reaching around them is
caught: undeclared resources, undeclared signals in an observer's snapshot, undeclared outputs,
and — statically — any ``ctx.<name>`` a plugin reads that the SetupContext does not define.

Reference: the rules written in the docstring of ``vortexhub.core.bus.plugin``.
"""

import ast
import dataclasses
from pathlib import Path

import numpy as np
import pytest

from vortexhub.core.bus import (
    Bus,
    BusBuildError,
    Observer,
    Plugin,
    PluginSpec,
    Role,
    SetupContext,
    Signal,
    Status,
)
from vortexhub.core.bus.resource import Resource
from vortexhub.core.config.mass import MassProperties

ROOT = Path(__file__).resolve().parents[2]
MASS = Resource("vehicle/mass", MassProperties, doc="mass properties")
OTHER = Resource("vehicle/other", dict, doc="something else")
DT_NS = 10_000_000


class Source(Plugin):
    """Publishes x = tick and provides a mass resource."""

    def __init__(self, name, value=None):
        super().__init__(name)
        self.value = value if value is not None else MassProperties(mass=2.0,
                                                                     principal=(1, 1, 1))
        self.k = 0

    def spec(self):
        return PluginSpec(outputs=[Signal("src/x"), Signal("src/y")], feedthrough=False,
                          provides=[MASS])

    def resources(self):
        return {MASS.name: self.value}

    def get_outputs(self):
        return {"src/x": float(self.k), "src/y": -float(self.k)}

    def do_step(self, t_ns, dt_ns):
        self.k += 1


class Needs(Plugin):
    """Requires the mass resource; optionally reads another, undeclared one at setup."""

    def __init__(self, name, reach=None, optional=False):
        super().__init__(name)
        self.reach, self.optional = reach, optional
        self.mass = None

    def spec(self):
        return PluginSpec(inputs=[Signal("src/x", optional=True)],
                          requires=[MASS.with_optional(self.optional)])

    def setup(self, ctx: SetupContext):
        if MASS.name in ctx.resources:
            self.mass = ctx.resources[MASS.name]
        if self.reach:
            ctx.resources[self.reach]  # noqa: B018 - the reach-around under test


class Watcher(Observer):
    """Declares src/x; reads ``reads`` from the snapshot."""

    def __init__(self, name, reads="src/x", observe_all=False):
        super().__init__(name)
        self.reads, self.all, self.seen = reads, observe_all, []

    def spec(self):
        return PluginSpec(inputs=[Signal("src/x")], role=Role.OBSERVER, observe_all=self.all)

    def observe(self, snap):
        self.seen.append(float(snap.values[self.reads]))


def _run(*plugins, steps=2):
    bus = Bus(list(plugins), DT_NS, steps)
    return bus, bus.run()


def test_a_required_resource_reaches_its_consumer_at_setup():
    src, needs = Source("src"), Needs("needs")
    _, report = _run(src, needs)
    assert report.status == Status.OK
    assert needs.mass is src.value


def test_a_required_resource_without_provider_is_a_build_error():
    with pytest.raises(BusBuildError, match="plugin 'needs' requires resource 'vehicle/mass' "
                                            r"\(mass properties\), and no plugin"):
        Bus([Needs("needs")], DT_NS, 2).build()
    _, report = _run(Needs("needs", optional=True))  # optional: runs without it
    assert report.status == Status.OK


def test_two_providers_and_a_value_of_the_wrong_type_are_build_errors():
    with pytest.raises(BusBuildError) as err:
        Bus([Source("a"), Source("b"), Needs("needs")], DT_NS, 2).build()
    assert "resource 'vehicle/mass' is provided by both plugin 'a' and plugin 'b'" in str(err.value)
    with pytest.raises(BusBuildError, match="resource 'vehicle/mass' must be a MassProperties "
                                            r"\(got dict\)"):
        Bus([Source("a", value={"mass": 1.0}), Needs("needs")], DT_NS, 2).build()


def test_reading_an_undeclared_resource_fails_the_plugin_naming_it():
    _, report = _run(Source("src"), Needs("needs", reach=OTHER.name))
    assert report.status == Status.FAILED
    err = report.errors[0]
    assert err.plugin == "needs" and err.method == "setup"
    assert "reads resource 'vehicle/other', which it did not declare" in str(err)


def test_an_observer_sees_only_its_declared_inputs_unless_observe_all():
    ok = Watcher("ok")
    _, report = _run(Source("src"), ok)
    assert report.status == Status.OK and ok.seen == [0.0, 1.0, 2.0]
    sneaky = Watcher("sneaky", reads="src/y")
    _, report = _run(Source("src"), sneaky)
    assert report.plugins["sneaky"].status == Status.WARNING  # observers: disabled on error
    assert "reads signal 'src/y', which it did not declare" in str(report.errors[0])
    everything = Watcher("all", reads="src/y", observe_all=True)
    _, report = _run(Source("src"), everything)
    assert report.status == Status.OK and everything.seen == [0.0, -1.0, -2.0]


def test_writing_an_undeclared_output_fails_the_plugin():
    class Writes(Source):
        def get_outputs(self):
            return {"src/x": 0.0, "src/z": 1.0}

    _, report = _run(Writes("w"))
    assert report.status == Status.FAILED
    assert "output 'src/z' is not declared in spec()" in str(report.errors[0])


def test_the_setup_context_holds_nothing_but_the_protocols_fields():
    ctx = SetupContext(DT_NS, 3)
    names = {f.name for f in dataclasses.fields(SetupContext)}
    assert names == {"dt_ns", "steps", "run_dir", "signals", "log", "case", "period",
                     "connected", "resources"}
    with pytest.raises(dataclasses.FrozenInstanceError):
        ctx.steps = 4  # type: ignore[misc]


def _ctx_attributes(path: Path) -> set[tuple[str, int]]:
    """``ctx.<name>`` reads in a module (``ctx`` being a setup() argument by convention)."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name)
                and node.value.id == "ctx"):
            found.add((node.attr, node.lineno))
    return found


def test_no_plugin_reads_a_setup_context_field_that_does_not_exist():
    """Static check over every plugin module and the engine: a plugin that reached for the
    scenario dict or a shared bag through ``ctx`` would be named here before it ever ran."""
    fields = {f.name for f in dataclasses.fields(SetupContext)}
    files = sorted((ROOT / "plugins").rglob("*.py")) + sorted((ROOT / "core" / "engine")
                                                               .rglob("*.py"))
    assert files
    wrong = [f"{p.relative_to(ROOT)}:{line}: ctx.{attr}"
             for p in files for attr, line in _ctx_attributes(p) if attr not in fields]
    assert wrong == []


def test_snapshot_values_are_read_only_for_observers():
    class Scribbler(Watcher):
        def observe(self, snap):
            snap.values["src/x"][...] = 5.0

    _, report = _run(Source("src"), Scribbler("s"))
    assert report.plugins["s"].status == Status.WARNING
    assert isinstance(report.errors[0].cause, ValueError)  # read-only array
    assert np.isfinite(report.t_end_s)
