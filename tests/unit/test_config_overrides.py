"""``--set`` overrides, ``include:`` files and packaged-scenario lookup."""

from __future__ import annotations

from importlib.metadata import EntryPoint
from textwrap import dedent

import pytest
from pydantic import BaseModel, ConfigDict, Field, ValidationInfo, field_validator

from vortexhub.core.bus import Plugin, PluginSpec, Signal, registry
from vortexhub.core.config import ConfigError, find_scenario, load_scenario, packaged_scenarios
from vortexhub.core.config import loader as loader_module
from vortexhub.core.config.overrides import parse_override
from vortexhub.core.config.yamlio import load_yaml_file


class GeometryConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")
    span: float = Field(1.0, gt=0)
    chord: float = Field(0.1, gt=0)
    table: str | None = None
    table_path: str | None = None

    @field_validator("table_path")
    @classmethod
    def _resolve(cls, value, info: ValidationInfo):
        return None if value is None else str(info.context["base_dir"] / value)


class Shape(Plugin):
    """Geometry holder for tests."""

    Config = GeometryConfig

    def spec(self):
        return PluginSpec(outputs=[Signal("test/span", "m")], feedthrough=False)


@pytest.fixture(autouse=True)
def installed(monkeypatch):
    eps = {"shape": EntryPoint("shape", f"{__name__}:Shape", registry.GROUP)}
    monkeypatch.setattr(registry, "available_plugins", lambda: dict(eps))


BASE = """\
    case: wing
    run: {dt: 0.01, steps: 10}
    plugins:
      geo: {use: shape, config: {span: 2.0}}
    connect:
      - {from: test/span, to: test/other, delay: 0}
    """


def write(folder, name, text):
    path = folder / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(dedent(text))
    return path


def problems_of(path, overrides=()):
    with pytest.raises(ConfigError) as info:
        load_scenario(path, overrides)
    return [str(p) for p in info.value.problems]


def test_parse_override():
    assert parse_override("run.dt=1e-3") == (("run", "dt"), 1e-3)
    assert parse_override("connect[0].start=[1, 2]") == (("connect", 0, "start"), [1, 2])
    assert parse_override("plugins.geo.config={span: 3}") == (
        ("plugins", "geo", "config"), {"span": 3})
    assert parse_override("case=a=b") == (("case",), "a=b")
    with pytest.raises(ValueError, match="expected KEY=VALUE"):
        parse_override("run.dt")


def test_overrides_change_values(tmp_path):
    path = write(tmp_path, "wing.yaml", BASE)
    s = load_scenario(path, ["run.dt=0.002", "plugins.geo.config.chord=0.5", "connect.0.delay=1",
                             "run.name=short"])
    assert s.run.dt == 0.002
    assert s.plugins["geo"].config.chord == 0.5 and s.plugins["geo"].config.span == 2.0
    assert s.connect[0].delay == 1
    assert s.name == "short"
    assert s.resolved()["overrides"] == ["run.dt=0.002", "plugins.geo.config.chord=0.5",
                                         "connect.0.delay=1", "run.name=short"]


def test_duration_override_replaces_the_other_one(tmp_path):
    path = write(tmp_path, "wing.yaml", BASE)
    s = load_scenario(path, ["run.t_end=0.05"])
    assert s.run.steps is None and s.run.n_steps == 5
    assert load_scenario(path, ["run.steps=3"]).run.n_steps == 3


def test_override_problems_are_attributed_to_the_override(tmp_path):
    path = write(tmp_path, "wing.yaml", BASE)
    assert problems_of(path, ["run.dtt=0.1", "plugins.geo.config.span=-1", "run.dt.x=1",
                              "connect.3.delay=1", "nonsense"]) == [
        "--set run.dt.x=1: run.dt: is not a mapping, cannot set a key inside it",
        "--set connect.3.delay=1: connect[3]: no list item 3 (the list has 1)",
        "--set: expected KEY=VALUE, e.g. run.dt=0.001 (got 'nonsense')",
        "--set run.dtt=0.1: run.dtt: unknown key (did you mean 'dt'?)",
        "--set plugins.geo.config.span=-1: plugins.geo.config.span: must be > 0 (got -1)",
    ]


def test_override_creates_missing_mappings(tmp_path):
    path = write(tmp_path, "wing.yaml", BASE)
    s = load_scenario(path, ["plugins.extra.use=shape", "plugins.extra.config.span=4"])
    assert s.plugins["extra"].config.span == 4.0


def test_include_merges_under_local_keys_and_reports_the_included_file(tmp_path):
    write(tmp_path, "vehicles/wing.yaml", """\
        span: 5.0
        chord: 0.2
        chrod: 0.3
        table_path: polar.csv
        """)
    path = write(tmp_path, "cases/wing.yaml", """\
        run: {dt: 0.01, steps: 10}
        plugins:
          geo:
            use: shape
            config: {include: ../vehicles/wing.yaml, chord: -0.5}
        """)
    assert problems_of(path) == [
        "wing.yaml: plugins.geo.config.chord: must be > 0 (got -0.5)",
        "../vehicles/wing.yaml: plugins.geo.config.chrod: unknown key (did you mean 'chord'?)",
    ]
    (tmp_path / "vehicles/wing.yaml").write_text("span: 5.0\nchord: 0.2\ntable_path: polar.csv\n")
    s = load_scenario(path, ["plugins.geo.config.chord=0.25"])
    assert s.plugins["geo"].config.span == 5.0  # from the included file
    assert s.plugins["geo"].config.chord == 0.25
    # a validator resolves a relative path against the scenario's folder (pydantic context)
    assert s.plugins["geo"].config.table_path == str((tmp_path / "cases" / "polar.csv").resolve())


def test_unknown_key_in_included_file(tmp_path):
    write(tmp_path, "veh.yaml", "spn: 5.0\n")
    path = write(tmp_path, "s.yaml", """\
        run: {dt: 0.01, steps: 10}
        plugins: {geo: {use: shape, config: {include: veh.yaml}}}
        """)
    assert problems_of(path) == [
        "veh.yaml: plugins.geo.config.spn: unknown key (did you mean 'span'?)"]


def test_nested_includes_and_cycles(tmp_path):
    write(tmp_path, "a.yaml", "include: b.yaml\nspan: 1.5\n")
    write(tmp_path, "b.yaml", "include: a.yaml\nchord: 0.4\n")
    path = write(tmp_path, "s.yaml", """\
        run: {dt: 0.01, steps: 10}
        plugins: {geo: {use: shape, config: {include: [a.yaml, missing.yaml]}}}
        """)
    assert problems_of(path) == [
        "b.yaml: plugins.geo.config.include: include cycle through 'a.yaml'",
        f"s.yaml: plugins.geo.config.include: no such file 'missing.yaml' "
        f"(looked for {(tmp_path / 'missing.yaml').resolve()})",
    ]


def test_packaged_scenario_lookup(tmp_path, monkeypatch):
    packaged = tmp_path / "pkg"
    write(packaged, "demo_case.yaml", BASE)
    monkeypatch.setattr(loader_module, "configs_root", lambda: packaged)
    monkeypatch.chdir(tmp_path)
    assert packaged_scenarios() == {"demo_case": packaged / "demo_case.yaml"}
    assert find_scenario("demo_case") == packaged / "demo_case.yaml"
    assert find_scenario("demo_case.yaml") == packaged / "demo_case.yaml"
    assert load_scenario("demo_case").case == "wing"
    with pytest.raises(ConfigError) as info:
        find_scenario("demo_cse")
    assert str(info.value) == ("demo_cse: no such file or packaged scenario (did you mean "
                               "'demo_case'?); packaged scenarios: demo_case")
    local = write(tmp_path, "demo_case.yaml", BASE.replace("case: wing", "case: local"))
    assert find_scenario("demo_case.yaml") == local.relative_to(tmp_path)  # a file wins


def test_every_packaged_scenario_reads_cleanly():
    """Shipped scenarios parse without duplicate keys and name their run (the full check with
    the real plugins is in tests/integration/test_cli_installed.py)."""
    for name, path in packaged_scenarios().items():
        data, problems = load_yaml_file(path, path.name)
        assert problems == [], name
        assert isinstance(data, dict) and "run" in data, name


class EngineConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")
    n_span: int = Field(20, ge=2)


class Engine(Plugin):
    """Test stand-in for the aero engine."""

    Config = EngineConfig

    def spec(self):
        return PluginSpec(outputs=[Signal("aero/CL")], feedthrough=False)


@pytest.fixture
def engine_installed(monkeypatch):
    eps = {"engine": EntryPoint("engine", f"{__name__}:Engine", registry.GROUP)}
    monkeypatch.setattr(registry, "available_plugins", lambda: dict(eps))


def test_engine_block_becomes_plugin_aero(tmp_path, engine_installed):
    path = write(tmp_path, "e.yaml", """\
        run: {dt: 0.01, steps: 10}
        engine: {n_span: 40}
        plugins:
          aero: {period: 2}
        """)
    s = load_scenario(path)
    aero = s.plugins["aero"]
    assert aero.use == "engine" and aero.cls is Engine and aero.period == 2
    assert aero.config == EngineConfig(n_span=40) and s.engine is aero.config
    assert s.resolved()["engine"] == {"n_span": 40}
    assert s.resolved()["plugins"]["aero"] == {"use": "engine", "period": 2, "on_error": "abort",
                                               "deadline_s": 3600.0, "isolate": "none",
                                               "nonfinite": "warn", "memory_gb": None,
                                               "enabled": True}
    assert problems_of(path, ["engine.n_span=1", "plugins.aero.on_error=skip",
                              "plugins.aero.config={}"]) == [
        "e.yaml: plugins.aero: 'aero' is the plugin made from the engine block; only period, "
        "on_error, deadline_s, isolate, nonfinite and enabled may be set here (rename this "
        "plugin otherwise)",
        "--set engine.n_span=1: engine.n_span: must be >= 2 (got 1)",
    ]
    assert problems_of(path, ["plugins.aero.on_error=skip"]) == [
        "--set plugins.aero.on_error=skip: plugins.aero.on_error: must be one of 'abort', "
        "'disable', 'ignore' (got 'skip')"]
