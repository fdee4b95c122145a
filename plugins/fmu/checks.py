"""Checks of the fmu plugin's config against the model description, beyond names and units.

Each function returns the problems it finds, one line each, worded for ``vortexhub check``;
:func:`vortexhub.plugins.fmu.config.check_config` collects them. What the bus cannot carry
(String, Binary, Clock) is refused here, before the run, as are start values the FMU does not
let a master set, a step that is not ``period * run.dt`` and a ``.fmu`` without the shared
library of this platform.
"""

from __future__ import annotations

import difflib
import zipfile
from pathlib import Path
from typing import Any

from vortexhub.adapters.fmi_model import BUS_TYPES, INTEGER_TYPES, REAL_TYPES, ModelInfo, Variable


def version(cfg: Any, info: ModelInfo, shipped: tuple | dict) -> list[str]:
    """``fmi_version`` given beside a ``.fmu`` path must be the FMU's own version."""
    if cfg.fmu in shipped or cfg.fmi_version is None:
        return []
    if cfg.fmi_version == info.fmi_version:
        return []
    return [f"fmi_version: {cfg.fmi_version} but {cfg.fmu} is an FMI {info.fmi_version}.0 FMU "
            "(fmi_version chooses the variant of a shipped FMU; for a .fmu file leave it out "
            "or give the file's version)"]


def binary(path: Path, info: ModelInfo) -> list[str]:
    """A ``.fmu`` must hold the shared library this platform loads: FMI 2
    ``binaries/<platform>/<model>.so`` (``linux64``), FMI 3 ``binaries/<tuple>/<model>.so``
    (``x86_64-linux``), fmpy's names and extension. The problem names the missing member and
    the platforms the FMU has."""
    from fmpy import platform, platform_tuple, sharedLibraryExtension

    folder = platform if info.fmi_version == 2 else platform_tuple
    want = f"binaries/{folder}/{info.model_identifier}{sharedLibraryExtension}"
    try:
        with zipfile.ZipFile(path) as zf:
            names = zf.namelist()
    except (OSError, zipfile.BadZipFile) as exc:
        return [f"fmu: cannot read {path}: {exc}"]
    if want in names:
        return []
    parts = [n.split("/") for n in names if n.startswith("binaries/")]
    has = sorted({p[1] for p in parts if len(p) >= 3 and p[1] and p[2]})
    source = any(n.startswith("sources/") and not n.endswith("/") for n in names)
    return [f"fmu: {path.name} has no binary for this platform ({folder}): {want} is missing; "
            f"its platforms: {', '.join(has) or 'none'}"
            + (f" (it ships sources/: build them for {folder})" if source else "")]


def mapping(key: str, entry: Any, var: Variable) -> str | None:
    """Why ``var`` cannot be mapped as ``entry`` under ``inputs``/``outputs`` (None if it can)."""
    if var.type not in BUS_TYPES:
        return (f"'{var.name}' is a {var.type} variable, which the bus does not carry (Real/"
                "Float, Integer/Int/Enumeration and Boolean only); leave it unmapped")
    if key == "inputs" and entry.feedthrough is not None:
        return "feedthrough: applies to outputs only"
    if entry.threshold is not None and (key == "outputs" or var.type != "Boolean"):
        return f"threshold: applies to Boolean inputs only ('{var.name}' is {var.type})"
    if var.shape:
        if entry.index is not None or entry.function is not None:
            return (f"'{var.name}' is an array of shape {list(var.shape)}: it maps to a whole "
                    "bus signal of that shape (no index:, no function:)")
        if entry.shape is not None and tuple(entry.shape) != var.shape:
            return (f"shape {list(entry.shape)} differs from the shape {list(var.shape)} of the "
                    f"FMU variable '{var.name}'")
    return None


def _why_not_settable(var: Variable) -> str:
    if var.causality == "structuralParameter":
        return (f"'{var.name}' is a structural parameter (set only in FMI 3 configuration "
                "mode, which is not supported: the FMU runs with its declared dimensions)")
    if var.causality == "independent":
        return f"'{var.name}' is the independent variable"
    if var.variability == "constant":
        return f"'{var.name}' is a constant"
    return (f"the start of '{var.name}' cannot be set ({var.causality}, initial = "
            f"{var.initial or 'not declared'}; only parameters, inputs and variables with "
            "initial exact or approx)")


def _type_problem(var: Variable, value: Any) -> str | None:
    kind = var.type
    if kind not in BUS_TYPES:
        return f"{kind} start values are not supported"
    values = value if isinstance(value, list) else [value]
    if var.shape and not isinstance(value, list):
        return (f"'{var.name}' is an array of shape {list(var.shape)}: give a list of "
                f"{var.size} values (row-major)")
    if not var.shape and isinstance(value, list):
        return f"'{var.name}' is a scalar: give one value"
    if len(values) != var.size:
        return (f"'{var.name}' has shape {list(var.shape)}: expected {var.size} values, "
                f"got {len(values)}")
    if kind == "Boolean" and not all(isinstance(v, bool) for v in values):
        return "expected true or false (Boolean)"
    if kind in INTEGER_TYPES and any(isinstance(v, bool) or not isinstance(v, int)
                                     for v in values):
        return f"expected an integer ({kind})"
    if kind in REAL_TYPES and any(isinstance(v, bool) for v in values):
        return f"expected a number ({kind})"
    return None


def start_values(cfg: Any, info: ModelInfo, unknown) -> list[str]:
    """Every name of ``parameters``/``start_values`` is a variable whose start may be set."""
    problems = []
    params = info.names("parameter")
    settable = [v.name for v in info.variables.values() if v.start_settable]
    for key, table in (("parameters", cfg.parameters), ("start_values", cfg.start_values)):
        for name, value in table.items():
            var = info.variables.get(name)
            if var is None:
                if key == "parameters":
                    problems.append(f"{key}.{name}: {unknown('parameter', name, params)}")
                else:
                    close = difflib.get_close_matches(name, settable, n=1, cutoff=0.5)
                    hint = f" (did you mean '{close[0]}'?)" if close else ""
                    problems.append(f"{key}.{name}: the FMU has no variable '{name}'{hint}; "
                                    f"those whose start can be set: "
                                    f"{', '.join(settable) or 'none'}")
                continue
            why = None if var.start_settable else _why_not_settable(var)
            why = why or _type_problem(var, value)
            if why:
                problems.append(f"{key}.{name}: {why}")
    for name in set(cfg.parameters) & set(cfg.start_values):
        problems.append(f"start_values.{name}: also given under parameters; give it once")
    return problems


def step(cfg: Any, info: ModelInfo, dt: float | None, period: int | None) -> list[str]:
    """``step`` against ``period * dt`` (when the validation context gives them); tolerance."""
    problems = []
    if cfg.tolerance is not None and cfg.tolerance >= 1.0:
        problems.append(f"tolerance: {cfg.tolerance:g} is not a relative tolerance (give a "
                        "value below 1, such as 1e-6)")
    if dt is None or period is None or cfg.step is None:
        return problems
    why = step_mismatch(cfg.step, period, round(dt * 1e9))
    if why:
        problems.append(f"step: {why}")
    return problems


def step_mismatch(step_s: float, period: int, dt_ns: int) -> str | None:
    """Why a step of ``step_s`` [s] is not ``period`` ticks of ``dt_ns`` (None if it is)."""
    step_ns = period * dt_ns
    if round(step_s * 1e9) == step_ns:
        return None
    need = step_s * 1e9 / dt_ns
    hint = f"set `period: {round(need)}` on this plugin" if \
        abs(need - round(need)) < 1e-9 and round(need) >= 1 else \
        "choose a step that is a multiple of run.dt"
    return (f"config step = {step_s:g} s but the plugin runs every {period} tick(s) of "
            f"dt = {dt_ns / 1e9:g} s (= {step_ns / 1e9:g} s): {hint}")
