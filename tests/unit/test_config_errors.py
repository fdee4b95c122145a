"""Scenario validation: every mistake reported at once, with file, key path and expectation.

The messages are asserted word for word: users read them, and the CLI prints them verbatim.
"""

from __future__ import annotations

from importlib.metadata import EntryPoint
from textwrap import dedent

import pytest
from pydantic import BaseModel, ConfigDict, Field

from vortexhub.core.bus import Observer, Plugin, PluginSpec, Role, Signal, registry
from vortexhub.core.config import ConfigError, ConfigProblem, load_scenario


class SourceConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")
    amplitude: float = Field(1.0, gt=0)
    mode: str = "constant"


class Source(Plugin):
    """Publishes test/x = amplitude."""

    Config = SourceConfig

    def spec(self):
        return PluginSpec(outputs=[Signal("test/x", "m")], feedthrough=False)

    def get_outputs(self):
        return {"test/x": self.config.amplitude}


class LaxConfig(BaseModel):  # forgets extra="forbid": the loader still rejects unknown keys
    gain: float = 1.0


class Lax(Plugin):
    """A plugin whose Config model allows extra keys."""

    Config = LaxConfig

    def spec(self):
        return PluginSpec(inputs=[Signal("test/x", "m")])


class Watcher(Observer):
    """Watches test/x."""

    def spec(self):
        return PluginSpec(inputs=[Signal("test/x", "m")], role=Role.OBSERVER)


@pytest.fixture
def installed(monkeypatch):
    """Pretend that exactly `prescribed` and `watch` are installed (entry points)."""
    eps = {
        "prescribed": EntryPoint("prescribed", f"{__name__}:Source", registry.GROUP),
        "watch": EntryPoint("watch", f"{__name__}:Watcher", registry.GROUP),
    }
    monkeypatch.setattr(registry, "available_plugins", lambda: dict(eps))
    return eps


def write(tmp_path, text, name="demo.yaml"):
    path = tmp_path / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(dedent(text))
    return path


def problems_of(path, overrides=()):
    with pytest.raises(ConfigError) as info:
        load_scenario(path, overrides)
    return [str(p) for p in info.value.problems]


def test_three_mistakes_reported_together_verbatim(tmp_path, installed):
    path = write(tmp_path, """\
        case: demo
        run: {dt: -0.001, stepz: 10}
        plugins:
          ctrl: {use: prescribd}
        """)
    assert problems_of(path) == [
        "demo.yaml: run.dt: must be > 0 (got -0.001)",
        "demo.yaml: run.stepz: unknown key (did you mean 'steps'?)",
        "demo.yaml: plugins.ctrl.use: unknown plugin 'prescribd' (did you mean 'prescribed'?); "
        "installed: prescribed, watch",
    ]


def test_config_error_str_is_one_line_per_problem():
    err = ConfigError([ConfigProblem("a.yaml", "run.dt", "must be > 0 (got -1)"),
                       ConfigProblem("a.yaml", "", "invalid YAML")])
    assert str(err) == "a.yaml: run.dt: must be > 0 (got -1)\na.yaml: invalid YAML"


def test_problems_inside_plugin_config_blocks(tmp_path, installed):
    path = write(tmp_path, """\
        run: {dt: 0.01, steps: 5}
        plugins:
          src: {use: prescribed, period: 0, on_error: explode, config: {amplitud: 2}}
          lax: {use: "MODULE:Lax", config: {gian: 2, gain: fast}}
          obs: {use: watch, config: {anything: 1}}
        """.replace("MODULE", __name__))
    assert problems_of(path) == [
        "demo.yaml: plugins.src.period: must be >= 1 (got 0)",
        "demo.yaml: plugins.src.on_error: must be one of 'abort', 'disable', 'ignore' "
        "(got 'explode')",
        "demo.yaml: plugins.lax.config.gian: unknown key (did you mean 'gain'?)",
        "demo.yaml: plugins.lax.config.gain: expected a number (got 'fast')",
        "demo.yaml: plugins.obs.config: plugin 'watch' takes no config keys",
    ]


def test_plugin_config_checked_even_when_entry_is_otherwise_valid(tmp_path, installed):
    path = write(tmp_path, """\
        run: {dt: 0.01, steps: 5}
        plugins:
          src: {use: prescribed, config: {amplitud: 2, amplitude: -1}}
        """)
    assert problems_of(path) == [
        "demo.yaml: plugins.src.config.amplitude: must be > 0 (got -1)",
        "demo.yaml: plugins.src.config.amplitud: unknown key (did you mean 'amplitude'?)",
    ]


def test_run_duration_exactly_one(tmp_path, installed):
    both = write(tmp_path, "run: {dt: 0.01, steps: 5, t_end: 1.0}\n", "both.yaml")
    neither = write(tmp_path, "run: {dt: 0.01}\n", "neither.yaml")
    assert problems_of(both) == [
        "both.yaml: run: give exactly one of t_end [s] or steps (got both)"]
    assert problems_of(neither) == [
        "neither.yaml: run: give exactly one of t_end [s] or steps (got neither)"]


def test_missing_run_and_unknown_top_level_key(tmp_path, installed):
    path = write(tmp_path, "case: x\nplugin: {}\n")
    assert problems_of(path) == [
        "demo.yaml: run: required key is missing",
        "demo.yaml: plugin: unknown key (did you mean 'plugins'?)",
    ]


def test_yaml_syntax_error_names_line(tmp_path):
    path = write(tmp_path, "run: {dt: 0.01, steps: 5\nplugins: {}\n")
    (problem,) = problems_of(path)
    assert problem.startswith("demo.yaml: invalid YAML: line 2, column 8: ")


def test_duplicate_key_is_an_error(tmp_path, installed):
    path = write(tmp_path, "run:\n  dt: 0.01\n  steps: 5\n  dt: 0.02\n")
    assert problems_of(path) == [
        "demo.yaml: line 4: key 'dt' appears twice (the last one wins in YAML; remove one)"]


def test_exponent_without_dot_is_a_number(tmp_path, installed):
    path = write(tmp_path, "run: {dt: 1e-3, t_end: 2e-2}\nplugins: {log: {enabled: false}}\n")
    scenario = load_scenario(path)
    assert scenario.run.dt == 1e-3
    assert scenario.run.n_steps == 20


def test_connect_entries_checked(tmp_path, installed):
    path = write(tmp_path, """\
        run: {dt: 0.01, steps: 5}
        connect:
          - {from: a/b, to: c/d, delay: -1}
          - {form: a/b, to: c/d}
          - {from: a/b, to: c/d, start: {x: 1}}
        """)
    assert problems_of(path) == [
        "demo.yaml: connect[0].delay: must be >= 0 (got -1)",
        "demo.yaml: connect[1].from: required key is missing",
        "demo.yaml: connect[1].form: unknown key (did you mean 'from'?)",
        "demo.yaml: connect[2].start: expected a number or a list (got {'x': 1})",
    ]


def test_unknown_scenario_name(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ConfigError) as info:
        load_scenario("no_such_scenario_xyz")
    (problem,) = info.value.problems
    assert problem.file == "no_such_scenario_xyz"
    assert problem.message.startswith("no such file or packaged scenario")


def test_defaults_and_roles(tmp_path, installed):
    path = write(tmp_path, """\
        run: {dt: 0.002, t_end: 0.01}
        plugins:
          src: {use: prescribed}
          obs: {use: watch, period: 2}
          off: {use: nonexistent, enabled: false}
        """)
    s = load_scenario(path)
    assert s.case == "demo" and s.name == "demo"
    assert s.run.n_steps == 5 and s.run.dt_ns == 2_000_000
    assert list(s.plugins) == ["src", "obs"]
    assert s.plugins["src"].on_error == "abort" and s.plugins["src"].role == "participant"
    assert s.plugins["obs"].on_error == "disable" and s.plugins["obs"].role == "observer"
    assert s.plugins["obs"].period == 2
    assert s.plugins["src"].config == SourceConfig()
    assert s.disabled == ["off"]
    resolved = s.resolved()
    assert resolved["plugins"]["src"]["config"] == {"amplitude": 1.0, "mode": "constant"}
    assert resolved["plugins"]["off"] == {"enabled": False}
    assert resolved["run"]["steps"] == 5


class SurfaceConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")
    span: float = 1.0


class NestedConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")
    surfaces: dict[str, SurfaceConfig] = Field(default_factory=dict)
    stations: list[SurfaceConfig] | None = None


class Nested(Plugin):
    """Config with models inside a dict and a list."""

    Config = NestedConfig

    def spec(self):
        return PluginSpec()


def test_hints_inside_dicts_and_lists_of_models(tmp_path, installed):
    path = write(tmp_path, """\
        run: {dt: 0.01, steps: 5}
        plugins:
          n:
            use: MODULE:Nested
            config:
              surfaces: {wing: {spn: 2}}
              stations: [{span: 1}, {sapn: 2}]
        """.replace("MODULE", __name__))
    assert problems_of(path) == [
        "demo.yaml: plugins.n.config.surfaces.wing.spn: unknown key (did you mean 'span'?)",
        "demo.yaml: plugins.n.config.stations[1].sapn: unknown key (did you mean 'span'?)",
    ]
