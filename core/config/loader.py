"""Load a scenario: find it, read it, include, override, validate everything, report all at once.

``load_scenario(source, overrides)`` runs these phases and raises one :class:`ConfigError` with
every problem found in any of them (a broken phase only stops what depends on it):

1. find the file: a path, else a packaged scenario ``vortexhub/configs/<ref>.yaml`` — or take
   a mapping given from Python (the same keys as the file; ``include:`` and relative file names
   resolve against ``base_dir``, default the working folder);
2. read the YAML (syntax errors, duplicate keys), resolve ``include:`` files;
3. apply ``--set`` overrides;
4. validate the top level (``case``, ``run``, ``connect``, unknown keys);
5. for each plugin (``engine:`` adds ``aero: {use: engine}``; ``log: {use: mcap}`` is added unless
   disabled): validate its entry, load its class (unknown ``use`` -> closest installed name) and
   validate its ``config:`` block with the class's ``Config`` model (``engine:`` with the engine
   plugin's, :class:`vortexhub.core.config.engine.EngineSettings`).

A ``use: module:Class`` may name a module in the scenario's folder (appended to ``sys.path``)
or the module of an installed plugin; nothing else is imported
(:func:`vortexhub.core.config.plugins.use_problem`). The run folder's stem (``run.name``, else
``case``, else the file stem) must be a plain folder name
(:func:`vortexhub.core.config.scenario.folder_stem_problem`).
Plugin ``Config`` models and ``EngineSettings`` are validated with the pydantic context
``{"base_dir": <folder of the scenario file>, "scenario_file": <path>}`` so that a validator can
resolve a relative file name against the scenario's folder.
"""

from __future__ import annotations

import copy
import sys
from collections.abc import Mapping, Sequence
from importlib import resources
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ValidationError

from vortexhub.core.config.errors import (
    ConfigError,
    ConfigProblem,
    did_you_mean,
    format_path,
    problems_from_validation_error,
)
from vortexhub.core.config.model import PluginEntry, Scenario
from vortexhub.core.config.overrides import apply_overrides
from vortexhub.core.config.plugins import installed_plugins, is_observer, try_load_plugin_class
from vortexhub.core.config.scenario import (
    DEADLINES_S,
    MAX_NAME,
    PluginSettings,
    ScenarioSettings,
    folder_stem_problem,
)
from vortexhub.core.config.yamlio import load_yaml_file, resolve_includes

__all__ = ["configs_root", "find_scenario", "load_scenario", "packaged_scenarios"]

ENGINE_PLUGIN = ("aero", "engine")  # plugin name and `use` created by an `engine:` block
DEFAULT_LOGGER = ("log", "mcap")  # plugin name and `use` added unless `log: {enabled: false}`


def configs_root() -> Path:
    """Folder of the packaged scenarios (``importlib.resources.files("vortexhub.configs")``)."""
    return Path(str(resources.files("vortexhub.configs")))


def packaged_scenarios() -> dict[str, Path]:
    """Scenario files shipped in ``vortexhub.configs``: ``{name: path}``, sorted by name."""
    root = configs_root()
    found = {}
    for entry in root.iterdir():
        if entry.name.endswith((".yaml", ".yml")) and entry.is_file():
            found[entry.name.rsplit(".", 1)[0]] = entry
    return dict(sorted(found.items()))


def find_scenario(ref: str | Path) -> Path:
    """Path of a scenario: ``ref`` itself if it is a file, else a packaged scenario of that name.

    Raises
    ------
    ConfigError
        If neither exists (with the closest packaged name).
    """
    path = Path(ref)
    if path.is_file():
        return path
    packaged = packaged_scenarios()
    name = path.name.rsplit(".", 1)[0] if path.suffix in (".yaml", ".yml") else path.name
    if len(path.parts) == 1 and name in packaged:
        return packaged[name]
    choices = ", ".join(packaged) or "none"
    raise ConfigError([ConfigProblem(str(ref), "", f"no such file or packaged scenario"
                                                   f"{did_you_mean(name, packaged)}; packaged "
                                                   f"scenarios: {choices}")])


def _origin_lookup(origins: dict):
    def origin_of(parts: Sequence) -> str | None:
        for n in range(len(parts), 0, -1):
            found = origins.get(tuple(parts[:n]))
            if found is not None:
                return found
        return None

    return origin_of


def _validate_block(model: type[BaseModel], data: Any, prefix: tuple, file: str, origin_of,
                    context: dict) -> tuple[Any, list[ConfigProblem]]:
    """Validate ``data`` with ``model``; also reject unknown top-level keys if it allows extras."""
    problems = []
    if isinstance(data, dict) and model.model_config.get("extra") != "forbid":
        known = set(model.model_fields) | {f.alias for f in model.model_fields.values() if f.alias}
        for key in data:
            if key not in known:
                where = [*prefix, key]
                problems.append(ConfigProblem(origin_of(where) or file, format_path(where),
                                              f"unknown key{did_you_mean(key, known)}"))
    try:
        return model.model_validate(data, context=context), problems
    except ValidationError as exc:
        found = problems_from_validation_error(exc, file, prefix, model, origin_of, data)
        return None, problems + found + _after_pruning(model, data, exc, found, prefix, file,
                                                       origin_of, context)


def _follows(p: ConfigProblem, removed: set[str]) -> bool:
    """Whether ``p`` may only follow from the pruning: at or below a removed entry, or above
    one (its model's check missing the entry)."""
    return any(p.path == r or p.path.startswith((r + ".", r + "[")) or not p.path
               or r.startswith((p.path + ".", p.path + "[")) for r in removed)


def _after_pruning(model: type[BaseModel], data: Any, exc: ValidationError,
                   found: list[ConfigProblem], prefix: tuple, file: str, origin_of,
                   context: dict) -> list[ConfigProblem]:
    """The model-level problems that field errors hid (pydantic runs a model's checks only
    when every field is valid): validate again without the entries that failed (a mapping's
    keys only), and keep the new problems at other keys. All problems at once."""
    if not isinstance(data, dict):
        return []
    pruned, removed = copy.deepcopy(data), set()
    for error in exc.errors(include_url=False):
        loc = [p for p in error["loc"] if isinstance(p, str | int)]
        node = pruned
        for i, part in enumerate(loc):
            if not isinstance(node, dict) or part not in node:
                break
            if i == len(loc) - 1 or not isinstance(node[part], dict | list):
                if i >= 1 or model.model_fields.get(part) is None \
                        or not model.model_fields[part].is_required():
                    del node[part]
                    removed.add(format_path([*prefix, *loc[:i + 1]]))
                break
            node = node[part]
    if not removed:
        return []
    try:
        model.model_validate(pruned, context=context)
    except ValidationError as again:
        seen = {(p.path, p.message) for p in found}
        return [p for p in problems_from_validation_error(again, file, prefix, model,
                                                          origin_of, pruned)
                if (p.path, p.message) not in seen and not _follows(p, removed)]
    return []




_TUNING = {"period", "on_error", "enabled", "deadline_s", "isolate", "nonfinite", "memory_gb"}


def _engine_tuning(raw: dict) -> Any:
    """``plugins.aero`` next to an ``engine:`` block: a dict of period/on_error/enabled/
    deadline_s to apply to the engine plugin, ``None`` if absent, or the raw entry if it says
    more than that."""
    plugins = raw.get("plugins")
    if raw.get("engine") is None or not isinstance(plugins, dict):
        return None
    entry = plugins.get(ENGINE_PLUGIN[0])
    if entry is None:
        return None
    if isinstance(entry, dict) and set(entry) <= _TUNING:
        return dict(entry)
    return ("other", entry)


def _plugin_entries(raw: dict) -> list[tuple[str, Any, tuple]]:
    """(name, raw entry, key path) for every plugin, with the engine and the logger added."""
    entries = []
    engine = raw.get("engine")
    plugins = raw.get("plugins") if isinstance(raw.get("plugins"), dict) else {}
    if engine is not None:
        entries.append((ENGINE_PLUGIN[0], {"use": ENGINE_PLUGIN[1], "config": engine},
                        ("engine",)))
    for name, entry in plugins.items():
        if engine is not None and name == ENGINE_PLUGIN[0]:
            continue  # reported in load_scenario
        entries.append((name, entry, ("plugins", name)))
    log_name, log_use = DEFAULT_LOGGER
    if log_name in plugins and isinstance(plugins[log_name], dict):
        for i, (name, entry, path) in enumerate(entries):
            if name == log_name and "use" not in entry and entry.get("enabled", True) is not False:
                entries[i] = (name, {"use": log_use, **entry}, path)
    elif log_name not in plugins and log_use in installed_plugins():
        entries.append((log_name, {"use": log_use}, ("plugins", log_name)))
    return entries


MAPPING_NAME = "<mapping>"  # how a scenario given as a Python mapping is named in problems


def _read(path: Path, overrides: Sequence[str],
          mapping: Mapping | None = None) -> tuple[dict, dict, list[ConfigProblem]]:
    """Phases 2 and 3: the raw mapping with includes and overrides, its origins, problems."""
    file = path.name
    if mapping is None:
        raw, problems = load_yaml_file(path, file)
    else:
        raw, problems = copy.deepcopy(dict(mapping)), []
    if raw is None and not problems:
        raw = {}  # an empty file: reported as a missing run: by validation
    if raw is not None and not isinstance(raw, dict):
        problems.append(ConfigProblem(file, "", "a scenario must be a mapping (key: value) at "
                                                f"the top level (got {type(raw).__name__})"))
        raw = None
    if raw is None:
        raise ConfigError(problems)
    origins: dict = {}
    raw = resolve_includes(raw, path.resolve(), file, path.parent.resolve(), origins, problems)
    raw, found = apply_overrides(raw, overrides, origins)
    if isinstance(raw.get("plugins"), dict):  # a YAML key `3:` is an int; names are strings
        raw["plugins"] = {str(k): v for k, v in raw["plugins"].items()}
    return raw, origins, problems + found


def load_scenario(source: str | Path | Mapping, overrides: Sequence[str] = (), *,
                  base_dir: str | Path | None = None) -> Scenario:
    """Load, override and validate a scenario; raise :class:`ConfigError` with every problem.

    Parameters
    ----------
    source : str, pathlib.Path or Mapping
        A YAML file, the name of a packaged scenario (``swept_wing``), or a mapping with the
        keys of a scenario file (from Python).
    overrides : sequence of str
        ``KEY=VALUE`` strings (``run.dt=0.001``) applied before validation.
    base_dir : path, optional
        For a mapping: the folder that ``include:``, ``use: module:Class`` and relative file
        names resolve against (default: the working folder). Ignored for a file.

    Returns
    -------
    Scenario
        The validated scenario with each enabled plugin's class and validated config.
    """
    if isinstance(source, Mapping):
        root = Path(base_dir or ".").resolve()
        path = root / MAPPING_NAME
        raw, origins, problems = _read(path, overrides, source)
        stem = "scenario"
    else:
        path = find_scenario(source)
        root = path.parent.resolve()
        raw, origins, problems = _read(path, overrides)
        stem = path.stem
    file = path.name
    origin_of = _origin_lookup(origins)
    context = {"base_dir": root, "scenario_file": path.resolve()}
    if str(root) not in sys.path:  # `use: module:Class` may name a module next to the scenario
        sys.path.append(str(root))

    top, found = _validate_block(ScenarioSettings, raw, (), file, origin_of, context)
    problems += found
    if top is not None and top.run.name is None:  # the case (or the file stem) names the folder
        default = top.case or stem
        why = folder_stem_problem(default)
        if why and top.case is not None:
            problems.append(ConfigProblem(origin_of(("case",)) or file, "case",
                                          f"is the run folder stem when run.name is not "
                                          f"given, and it {why} (or give run.name)"))
        elif why and len(default) > MAX_NAME:
            problems.append(ConfigProblem(file, "", f"the file name is the run folder stem when "
                                                    f"neither run.name nor case is given, and "
                                                    f"it {why} (give run.name)"))
    for i, conn in enumerate(top.connect if top is not None else []):
        if conn.delay > top.run.n_steps:
            where = ("connect", i, "delay")
            problems.append(ConfigProblem(origin_of(where) or file, format_path(where),
                                          f"must be at most the run's {top.run.n_steps} steps "
                                          f"(got {conn.delay}: the input would never see the "
                                          "output)"))
    tuning = _engine_tuning(raw)
    engine_tuning: dict = {}
    if isinstance(tuning, dict):
        where = ("plugins", ENGINE_PLUGIN[0])
        checked, found = _validate_block(PluginSettings, {"use": ENGINE_PLUGIN[1], **tuning},
                                         where, file, origin_of, context)
        problems += found
        if checked is not None:
            engine_tuning = checked.model_dump(include=set(tuning))
    elif tuning is not None:
        where = ("plugins", ENGINE_PLUGIN[0])
        problems.append(ConfigProblem(origin_of(where) or file, format_path(where),
                                      f"'{ENGINE_PLUGIN[0]}' is the plugin made from the engine "
                                      "block; only period, on_error, deadline_s, isolate, "
                                      "nonfinite and enabled may be set here (rename this "
                                      "plugin otherwise)"))

    entries: dict[str, PluginEntry] = {}
    disabled: list[str] = []
    engine_settings = None
    for name, entry_raw, prefix in _plugin_entries(raw):
        is_engine = prefix == ("engine",)
        if is_engine and not isinstance(entry_raw["config"], dict):
            continue  # `engine:` not a mapping: already reported by the top level
        if is_engine:
            settings, found = PluginSettings.model_validate({**entry_raw, **engine_tuning}), []
        else:
            settings, found = _validate_block(PluginSettings, entry_raw, prefix, file,
                                              origin_of, context)
        problems += found
        if settings is None:
            continue
        if not settings.enabled:
            disabled.append(name)
            continue
        use_path = prefix if is_engine else (*prefix, "use")
        cls, message = try_load_plugin_class(settings.use, root)
        if cls is None and is_engine and message.startswith("unknown plugin"):
            message = (f"no aero engine installed: an engine: block needs the plugin "
                       f"'{ENGINE_PLUGIN[1]}' ({message})")
        if cls is None:
            problems.append(ConfigProblem(origin_of(use_path) or file, format_path(use_path),
                                          message))
        config_prefix = prefix if is_engine else (*prefix, "config")
        model = getattr(cls, "Config", None) if cls is not None else None
        config: Any = settings.config
        if isinstance(model, type) and issubclass(model, BaseModel):
            # the run's base step [s] and the plugin's period [ticks] (the scenario's, else
            # PluginSpec's default 1), for checks of a plugin's own step (an FMU's)
            plugin_context = {**context, "run_dt": top.run.dt if top is not None else None,
                              "plugin_period": settings.period or 1}
            config, found = _validate_block(model, settings.config, config_prefix, file,
                                            origin_of, plugin_context)
            problems += found
        elif cls is not None and settings.config:
            problems.append(ConfigProblem(origin_of(config_prefix) or file,
                                          format_path(config_prefix),
                                          f"plugin '{settings.use}' takes no config keys"))
        if is_engine:
            engine_settings = config
        if cls is None or config is None:
            continue
        role = "observer" if is_observer(cls) else "participant"
        on_error = settings.on_error or ("disable" if role == "observer" else "abort")
        entries[name] = PluginEntry(name=name, use=settings.use, cls=cls, config=config,
                                    period=settings.period, on_error=on_error, role=role,
                                    key_path=format_path(prefix),
                                    deadline_s=settings.deadline_s or DEADLINES_S.get(
                                        settings.use, DEADLINES_S["default"]),
                                    isolate=settings.isolate, nonfinite=settings.nonfinite,
                                    memory_gb=settings.memory_gb)
        if settings.isolate == "process" and role == "observer":
            problems.append(ConfigProblem(origin_of((*prefix, "isolate")) or file,
                                          format_path((*prefix, "isolate")),
                                          "isolate: process is for participants; "
                                          f"'{settings.use}' is an observer"))
    if problems or top is None:
        raise ConfigError(list(dict.fromkeys(problems)))  # same problem seen twice: once
    return Scenario(
        case=top.case or stem,
        description=top.description,
        run=top.run,
        engine=engine_settings,
        plugins=entries,
        disabled=disabled,
        connect=list(top.connect),
        file=file,
        path=path.resolve(),
        overrides=list(overrides),
    )
