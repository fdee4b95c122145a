"""The ``config:`` block of the fmu plugin, and its check against the model description.

```yaml
plugins:
  ctrl:
    use: fmu
    period: 2                       # the FMU's step is period * run.dt
    config:
      fmu: pid                      # a .fmu path (relative to the scenario) or a shipped name
      fmi_version: 3                # shipped FMUs: the FMI 2 or 3 variant; with a path: checked
      inputs:                       # FMU input <- bus signal
        measurement: {signal: vehicle/euler, index: 1, unit: rad}
        setpoint: ctrl/pitch_target # shorthand for {signal: ctrl/pitch_target}
        # or a time function, also published as a bus signal:
        # setpoint: {function: {type: step, t_step: 1.0, after: 5deg}, signal: ctrl/pitch_target}
        enable: {signal: ctrl/engage, threshold: 0.5}    # a Boolean input from a float signal
      outputs:                      # FMU output -> bus signal
        u: {signal: vehicle/tilt/elevator, unit: rad, scale: -1.0}
        # y: {signal: plant/y, unit: ft, convert: true, feedthrough: false}
      parameters: {kp: 2.0, ki: 0.5}
      start_values: {u_start: 0.1}  # any variable whose start may be set (states, arrays too)
      step: 0.02                    # optional: checked against period * dt
      tolerance: 1.0e-8             # optional: passed to the FMU's experiment
      step_response: {setpoint: setpoint, measurement: measurement}   # optional summary figures
      report: [u]                   # optional: final value, extremes, overshoot of mapped variables
```

Conversions: an input gets ``fmu = scale * bus + offset``, an output gives
``bus = scale * fmu + offset``. Where the model description declares a unit, the bus unit
(``unit:``, default: the FMU's unit written in bus style) must have the same dimension, and the
same scale unless ``scale``/``offset`` is given (or ``convert: true`` computes them, from the
FMU's unit definitions where it has them). An FMI 3 array variable maps to a whole bus signal of
its shape. :mod:`vortexhub.plugins.fmu.checks` holds the checks beyond names and units.

:func:`check_config` reads the model description (for a shipped FMU, its template: no compiler
needed) and lists every problem at once, with the FMU's actual names suggested; the pydantic
model calls it after validation, so ``vortexhub check`` reports them with the other problems.
"""

from __future__ import annotations

import difflib
import io
import zipfile
from pathlib import Path
from typing import Any, Literal

from pydantic import Field, PrivateAttr, ValidationInfo, model_validator

from vortexhub.adapters.fmi_model import REAL_TYPES, ModelInfo, model_info
from vortexhub.core.config.base import StrictModel
from vortexhub.core.kinematics.timefunc import TimeFunction
from vortexhub.plugins.fmu import checks, units
from vortexhub.plugins.fmu.build import SHIPPED, model_description_text

# Shapes of the shared vector signals (docs/design.md section 3), used when ``index`` is given
# without ``shape``.
KNOWN_SHAPES: dict[str, tuple[int, ...]] = {
    "vehicle/position_N": (3,), "vehicle/q_NB": (4,), "vehicle/euler": (3,),
    "vehicle/v_N": (3,), "vehicle/omega_B": (3,), "aero/force_B": (3,), "aero/moment_B": (3,),
}


StartValue = bool | int | float | list[bool | int | float]


class SignalMap(StrictModel):
    """How one FMU variable meets one bus signal (or one component of it).

    An input may instead follow a time function (``function:``, see
    :mod:`vortexhub.core.kinematics.timefunc`); with ``signal:`` as well, the function's value
    is also published on the bus under that name (a set point shown in the log).
    """

    signal: str | None = Field(None, description="bus signal name")
    function: TimeFunction | None = Field(None, description="inputs: a function of time")
    index: int | None = Field(None, ge=0, description="component of a vector signal")
    shape: tuple[int, ...] | None = Field(None, description="shape of the bus signal")
    unit: str | None = Field(None, description="bus unit (default: the FMU's, bus style)")
    scale: float = 1.0
    offset: float = 0.0
    start: float | None = Field(None, description="outputs: start value on the bus")
    optional: bool = Field(False, description="inputs: may stay unconnected")
    threshold: float | None = Field(None, description="Boolean inputs: true where the bus value "
                                    "> threshold (without it, only a bool signal may feed one)")
    convert: bool = Field(False, description="convert between the FMU's unit and unit: "
                          "(factor and offset from the FMU's unit definitions or the symbols)")
    feedthrough: bool | None = Field(None, description="outputs: override the model structure "
                                     "(whether the output depends on the inputs at the same "
                                     "instant)")

    @model_validator(mode="before")
    @classmethod
    def _shorthand(cls, data: Any) -> Any:
        return {"signal": data} if isinstance(data, str) else data

    @model_validator(mode="after")
    def _source(self) -> SignalMap:
        if self.signal is None and self.function is None:
            raise ValueError("give signal: (a bus signal) or, for an input, function:")
        if self.function is not None and self.index is not None:
            raise ValueError("a function: input is a scalar; index: does not apply")
        return self

    @property
    def scaled(self) -> bool:
        """Whether an explicit conversion is asked."""
        return self.scale != 1.0 or self.offset != 0.0

    def bus_shape(self) -> tuple[int, ...]:
        """Shape of the bus signal."""
        if self.shape is not None:
            return tuple(self.shape)
        if self.index is None:
            return ()
        return KNOWN_SHAPES.get(self.signal, ())


class StepResponseConfig(StrictModel):
    """Report step-response figures of two mapped FMU inputs in ``summary.json``."""

    setpoint: str = Field(description="FMU input holding the set point")
    measurement: str = Field(description="FMU input holding the measured value")
    t_step: float | None = Field(None, ge=0, description="time of the step [s] (default: "
                                 "the last change of the set point)")


class FMUConfig(StrictModel):
    """Config of one FMU on the bus (see the module docstring for an example)."""

    fmu: str = Field(description="path of a .fmu, or a shipped FMU: " + ", ".join(SHIPPED))
    fmi_version: Literal[2, 3] | None = Field(
        None, description="shipped FMUs: which FMI version (default 2); beside a .fmu path it "
        "must be the file's version")
    inputs: dict[str, SignalMap] = Field(default_factory=dict)
    outputs: dict[str, SignalMap] = Field(default_factory=dict)
    parameters: dict[str, StartValue] = Field(default_factory=dict, description="start values "
                                              "of parameters (or of any variable with a start)")
    start_values: dict[str, StartValue] = Field(
        default_factory=dict, description="start values of any variable whose start may be set "
        "(states such as h, x0 included; an array as a list, row-major), as fmpy's start_values")
    step: float | None = Field(None, gt=0, description="FMU communication step [s]")
    tolerance: float | None = Field(None, gt=0, description="relative tolerance")
    instance_name: str | None = None
    logging_on: bool = Field(True, description="ask the FMU for its debug messages")
    step_response: StepResponseConfig | None = None
    report: list[str] = Field(default_factory=list, description="mapped FMU variables whose "
                              "response (final, extremes, overshoot, settling) goes to summary")

    _path: Path | None = PrivateAttr(None)
    _info: ModelInfo | None = PrivateAttr(None)
    _conversions: dict = PrivateAttr(default_factory=dict)

    @model_validator(mode="after")
    def _check(self, info: ValidationInfo) -> FMUConfig:
        context = (info.context or {}) if info is not None else {}
        base = context.get("base_dir")
        if self.fmu not in SHIPPED:
            path = Path(self.fmu).expanduser()
            self._path = path if path.is_absolute() or base is None else Path(base) / path
        problems = check_config(self, context.get("run_dt"), context.get("plugin_period"))
        if problems:
            raise ValueError("\n    ".join(problems))
        return self

    @property
    def shipped_version(self) -> int:
        """The FMI version of a shipped FMU to build (``fmi_version``, default 2)."""
        return self.fmi_version or 2

    def scale_offset(self, key: str, name: str) -> tuple[float, float]:
        """(scale, offset) of ``inputs``/``outputs`` entry ``name``: given, or from ``convert``."""
        hit = self._conversions.get((key, name))
        if hit is not None:
            return hit
        entry = getattr(self, key)[name]
        return entry.scale, entry.offset

    def all_start_values(self) -> dict[str, Any]:
        """``parameters`` and ``start_values`` together (a name in both: ``start_values``)."""
        return {**self.parameters, **self.start_values}

    @property
    def path(self) -> Path | None:
        """Resolved ``.fmu`` path (None for a shipped FMU, built at setup)."""
        if self._path is None and self.fmu not in SHIPPED:
            self._path = Path(self.fmu).expanduser()
        return self._path

    def model_info(self) -> ModelInfo:
        """The model description (cached); shipped FMUs from their template."""
        if self._info is None:
            from fmpy import read_model_description

            if self.fmu in SHIPPED:
                buf = io.BytesIO()
                with zipfile.ZipFile(buf, "w") as zf:
                    zf.writestr("modelDescription.xml",
                                model_description_text(self.fmu, self.shipped_version))
                buf.seek(0)
                md = read_model_description(buf, validate=True)
            else:
                md = read_model_description(str(self.path), validate=True)
            self._info = model_info(md, self.fmu)
        return self._info


def _convert(cfg: FMUConfig, info: ModelInfo, key: str, name: str, entry: SignalMap,
             to_fmu: bool) -> str | None:
    """Compute the ``convert: true`` conversion of one entry; why not, if it cannot be."""
    var = info.variables[name]
    if entry.scaled:
        return "convert: computes scale and offset; give one or the other"
    if not entry.unit or not var.unit:
        return ("convert: needs unit: here and a declared unit on the FMU variable "
                f"('{name}' has {var.unit or 'none'})")
    try:
        cfg._conversions[(key, name)] = units.conversion(
            var.unit, entry.unit, to_fmu, info.unit_definitions.get(var.unit))
    except ValueError as exc:
        return str(exc)
    return None


def _suggest(name: str, choices: list[str]) -> str:
    close = difflib.get_close_matches(name, choices, n=1, cutoff=0.5)
    return f" (did you mean '{close[0]}'?)" if close else ""


def _unknown(kind: str, name: str, choices: list[str]) -> str:
    listed = ", ".join(choices) if choices else "none"
    return f"the FMU has no {kind} '{name}'{_suggest(name, choices)}; its {kind}s: {listed}"


def check_config(cfg: FMUConfig, dt: float | None = None,
                 period: int | None = None) -> list[str]:
    """Every problem of ``cfg`` against the FMU's model description, one line each.

    Checks: the file exists and is an FMI 2/3 co-simulation FMU (``fmi_version``, if given with
    a path, must be its version) with the shared library of this platform; every mapped name is
    an input, output or parameter of the FMU (closest names suggested) of a type the bus
    carries; units agree; start values are settable and fit type and shape; no bus signal
    (component) is written twice; vector components are inside the shape; with the run's ``dt``
    and the plugin's ``period``, the step (and the FMU's default step) against ``period * dt``.
    """
    if cfg.fmu not in SHIPPED:
        path = cfg.path
        if path is None or not path.is_file():
            return [f"fmu: file not found: {path} (or give a shipped FMU: {', '.join(SHIPPED)})"]
    try:
        info = cfg.model_info()
    except Exception as exc:  # noqa: BLE001 - any unreadable FMU is one config problem
        return [f"fmu: cannot read the model description of {cfg.fmu}: {exc}"]
    problems: list[str] = checks.version(cfg, info, SHIPPED)
    if cfg.fmu not in SHIPPED:  # a shipped FMU is built for this platform at setup
        problems += checks.binary(cfg.path, info)
    inputs, outputs = info.names("input"), info.names("output")
    for key, entries, allowed, kind, to_fmu in (("inputs", cfg.inputs, inputs, "input", True),
                                                ("outputs", cfg.outputs, outputs, "output",
                                                 False)):
        for name, entry in entries.items():
            if key == "outputs" and entry.function is not None:
                problems.append(f"outputs.{name}: function: applies to inputs only")
            if name not in allowed:
                problems.append(f"{key}.{name}: {_unknown(kind, name, allowed)}")
                continue
            var = info.variables[name]
            why = checks.mapping(key, entry, var)
            if why:
                problems.append(f"{key}.{name}: {why}")
                continue
            if var.type not in REAL_TYPES and (entry.scaled or entry.unit or entry.convert):
                problems.append(f"{key}.{name}: scale/offset/unit apply to real variables only "
                                f"('{name}' is {var.type})")
            elif entry.convert:
                why = _convert(cfg, info, key, name, entry, to_fmu)
                if why:
                    problems.append(f"{key}.{name}: {why}")
            elif var.unit and entry.unit:
                why = units.compare(var.unit, entry.unit, entry.scaled, to_fmu,
                                    info.unit_definitions.get(var.unit))
                if why:
                    problems.append(f"{key}.{name}: {why}")
            shape = entry.bus_shape()
            if entry.index is not None and len(shape) != 1:
                problems.append(f"{key}.{name}: index {entry.index} needs a vector signal: "
                                f"give shape: [n] for '{entry.signal}'")
            elif entry.index is not None and entry.index >= shape[0]:
                problems.append(f"{key}.{name}: index {entry.index} is outside the shape "
                                f"{shape} of '{entry.signal}'")
    if cfg.step_response is not None:
        for key in ("setpoint", "measurement"):
            name = getattr(cfg.step_response, key)
            if name not in cfg.inputs:
                problems.append(f"step_response.{key}: '{name}' is not a mapped input"
                                f"{_suggest(name, list(cfg.inputs))}; mapped inputs: "
                                f"{', '.join(cfg.inputs) or 'none'}")
            elif name in info.variables and info.variables[name].shape:
                problems.append(f"step_response.{key}: '{name}' is an array; give a scalar "
                                "input")
    mapped = [*cfg.inputs, *cfg.outputs]
    for name in cfg.report:
        if name not in mapped:
            problems.append(f"report: '{name}' is not a mapped input or output"
                            f"{_suggest(name, mapped)}; mapped: {', '.join(mapped) or 'none'}")
        elif name in info.variables and info.variables[name].shape:
            problems.append(f"report: '{name}' is an array; report: takes scalar variables")
    written: dict[tuple[str, int | None], str] = {}
    published = [(n, e) for n, e in cfg.inputs.items() if e.function is not None and e.signal]
    for name, entry in [*cfg.outputs.items(), *published]:
        slot = (entry.signal, entry.index)
        if slot in written or (entry.signal, None) in written or \
                (entry.index is None and any(s == entry.signal for s, _ in written)):
            other = written.get(slot) or next(v for (s, _), v in written.items()
                                              if s == entry.signal)
            problems.append(f"outputs.{name}: bus signal '{entry.signal}' is already written "
                            f"by FMU output '{other}'")
        written[slot] = name
    problems += checks.start_values(cfg, info, _unknown)
    problems += checks.step(cfg, info, dt, period)
    return problems
