"""The study file: a base scenario, the parameters to vary, the figures to collect.

```yaml
name: weber_alpha                 # the study folder studies/<name>/ (default: the file's stem)
description: Weber & Brebner swept wing, CL and CD against alpha
scenario: swept_wing              # a packaged scenario's name, or a file relative to this one
set: [run.steps=40]               # --set overrides of every case (optional)
design: grid                      # grid (product, default) | zip | lhs (Latin hypercube)
parameters:                       # column name -> the --set key it drives and its values
  alpha_deg: {key: "engine.state.euler_deg[1]", values: [2.1, 4.2, 6.3, 8.4, 10.5]}
figures: [CL, CD]                 # summary.json figures to collect (default: every number)
repeats: 1                        # each case this many times (repeat_key: set to 0, 1, ...)
timeout_s: 3600                   # a case still running then is stopped and recorded failed
reference:                        # measured data plotted over the figures (optional)
  file: ../data/weber_table4_CL_CD.csv      # relative to this file
  parameter: alpha_deg            # the parameter on the x axis
  x: alpha_deg                    # its column in the file (default: the parameter's name)
  figures: {CL: CL, CD: CD}       # figure -> column
  label: Weber & Brebner (1958), Table 4B
```

A parameter has exactly one of ``values`` (a list), ``range`` (``{start, stop, step}`` or
``{start, stop, num}``, both ends included) or, for ``design: lhs``, ``bounds: [low, high]``
(``lhs`` also needs ``samples`` and ``seed``). Every mistake is reported at once as a
:class:`~vortexhub.core.config.ConfigError` naming the study file and the key.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from vortexhub.core.config import ConfigError, ConfigProblem
from vortexhub.core.config.errors import did_you_mean, problems_from_validation_error
from vortexhub.core.config.loader import configs_root, find_scenario
from vortexhub.core.config.overrides import parse_override
from vortexhub.core.config.scenario import folder_stem_problem
from vortexhub.core.config.yamlio import load_yaml_file

__all__ = ["PACKAGED_STUDIES", "Parameter", "Range", "Reference", "Study", "find_study",
           "load_study", "packaged_studies"]

#: Folder of the packaged studies inside ``vortexhub.configs`` (``configs/studies/``).
PACKAGED_STUDIES = "studies"
MAX_RANGE = 100_000  # most values one range may give


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True, frozen=True)


class Range(_Strict):
    """Evenly spaced values from ``start`` to ``stop`` (included): by ``step`` or ``num``."""

    start: float
    stop: float
    step: float | None = None
    num: int | None = Field(default=None, ge=2)

    @model_validator(mode="after")
    def _one_spacing(self) -> Range:
        if (self.step is None) == (self.num is None):
            raise ValueError("give exactly one of step and num")
        if self.step is not None:
            if self.step == 0 or not math.isfinite(self.step) or \
                    (self.stop - self.start) * self.step < 0:
                raise ValueError(f"step {self.step:g} does not lead from start {self.start:g} "
                                 f"to stop {self.stop:g}")
            if abs((self.stop - self.start) / self.step) > MAX_RANGE:
                raise ValueError(f"gives more than {MAX_RANGE} values")
        return self

    def values(self) -> list[float]:
        """The values, rounded to 12 significant digits (0.3, not 0.30000000000000004)."""
        if self.num is not None:
            n, step = self.num, (self.stop - self.start) / (self.num - 1)
        else:
            step = self.step
            n = int(math.floor((self.stop - self.start) / step + 1e-9)) + 1
        return [float(f"{self.start + i * step:.12g}") for i in range(n)]


class Parameter(_Strict):
    """One varied ``--set`` key (``engine.state.euler_deg[1]``) and where its values come from."""

    key: str = Field(min_length=1)
    values: list[Any] | None = Field(default=None, min_length=1)
    range: Range | None = None
    bounds: list[float] | None = Field(default=None, min_length=2, max_length=2)

    @model_validator(mode="after")
    def _one_source(self) -> Parameter:
        given = [n for n in ("values", "range", "bounds") if getattr(self, n) is not None]
        if len(given) != 1:
            raise ValueError(f"give exactly one of values, range and bounds (got "
                             f"{', '.join(given) or 'none'})")
        if self.bounds is not None and not self.bounds[0] < self.bounds[1]:
            raise ValueError(f"bounds must be [low, high] with low < high (got "
                             f"{list(self.bounds)})")
        try:
            parse_override(f"{self.key}=0")
        except ValueError as exc:
            raise ValueError(f"key: {exc}") from None
        return self

    def grid_values(self) -> list[Any]:
        """The listed values (``values`` or ``range``)."""
        return list(self.values) if self.values is not None else self.range.values()


class Reference(_Strict):
    """Measured data to plot over the figures: a CSV with a header line (``#`` comments)."""

    file: str
    parameter: str
    x: str | None = None
    figures: dict[str, str] = Field(min_length=1)
    label: str = "reference"


class Study(_Strict):
    """A study file's contents (see the module docstring); ``path`` is where it was read."""

    name: str | None = None
    description: str = ""
    scenario: str = Field(min_length=1)
    set: list[str] = Field(default_factory=list)
    design: Literal["grid", "zip", "lhs"] = "grid"
    parameters: dict[str, Parameter] = Field(min_length=1)
    samples: int | None = Field(default=None, ge=1, le=MAX_RANGE)
    seed: int | None = None
    figures: list[str] | None = None
    repeats: int = Field(default=1, ge=1, le=1000)
    repeat_key: str | None = None
    timeout_s: float | None = Field(default=None, gt=0)
    reference: Reference | None = None
    path: Path | None = None

    @model_validator(mode="after")
    def _design(self) -> Study:
        lhs = self.design == "lhs"
        for name, p in self.parameters.items():
            if lhs and p.bounds is None:
                raise ValueError(f"design lhs: parameter {name} needs bounds: [low, high] "
                                 "(not values or range)")
            if not lhs and p.bounds is None:
                continue
            if not lhs:
                raise ValueError(f"parameter {name}: bounds are for design: lhs; give values "
                                 f"or range for design {self.design}")
        if lhs and (self.samples is None or self.seed is None):
            raise ValueError("design lhs needs samples (how many cases) and seed (so the cases "
                             "are the same every time)")
        if not lhs and (self.samples is not None or self.seed is not None):
            raise ValueError(f"samples and seed are for design: lhs (design is {self.design})")
        if self.design == "zip":
            lengths = {n: len(p.grid_values()) for n, p in self.parameters.items()}
            if len(set(lengths.values())) > 1:
                raise ValueError("design zip needs lists of one length (got "
                                 + ", ".join(f"{n}: {k}" for n, k in lengths.items()) + ")")
        keys = [p.key for p in self.parameters.values()]
        if len(set(keys)) != len(keys):
            raise ValueError("two parameters drive the same key")
        if self.reference is not None and self.reference.parameter not in self.parameters:
            raise ValueError(f"reference.parameter {self.reference.parameter!r} is not a "
                             f"parameter{did_you_mean(self.reference.parameter, self.parameters)}")
        return self

    @property
    def folder_name(self) -> str:
        """The study folder's name: ``name``, or the file's stem."""
        return self.name or (self.path.stem if self.path is not None else "study")

    @property
    def base_dir(self) -> Path:
        """The folder relative names in the study resolve against."""
        return self.path.parent if self.path is not None else Path.cwd()


def packaged_studies() -> dict[str, Path]:
    """Studies shipped in ``vortexhub/configs/studies/``: ``{name: path}``, sorted by name."""
    root = configs_root() / PACKAGED_STUDIES
    if not root.is_dir():
        return {}
    return {p.stem: p for p in sorted(root.glob("*.yaml"))}


def find_study(ref: str | Path) -> Path:
    """A study file: ``ref`` if it is a file, else the packaged study of that name.

    ``studies/weber_alpha.yaml``, ``weber_alpha.yaml`` and ``weber_alpha`` all name the packaged
    ``weber_alpha`` when no such file exists, so the command of the README works from any folder.
    """
    path = Path(ref)
    if path.is_file():
        return path
    packaged = packaged_studies()
    name = path.stem if path.suffix in (".yaml", ".yml") else path.name
    if len(path.parts) == 1 or path.parent.name == PACKAGED_STUDIES:
        if name in packaged:
            return packaged[name]
    raise ConfigError([ConfigProblem(str(ref), "", f"no such file or packaged study"
                                                   f"{did_you_mean(name, packaged)}; packaged "
                                                   f"studies: {', '.join(packaged) or 'none'}")])


def _later_checks(study: Study, file: str) -> list[ConfigProblem]:
    """What needs the file system or the other keys: the name, the scenario, the reference."""
    problems = []
    why = folder_stem_problem(study.folder_name)
    if why:
        problems.append(ConfigProblem(file, "name" if study.name else "",
                                      f"is the study folder's name and it {why}"))
    scenario = resolve_scenario(study)
    if isinstance(scenario, ConfigProblem):
        problems.append(scenario)
    for i, text in enumerate([*study.set, *([f"{study.repeat_key}=0"] if study.repeat_key
                                           else [])]):
        try:
            parse_override(text)
        except ValueError as exc:
            problems.append(ConfigProblem(file, f"set[{i}]" if i < len(study.set)
                                          else "repeat_key", str(exc)))
    ref = study.reference
    if ref is not None:
        ref_path = study.base_dir / ref.file
        if not ref_path.is_file():
            problems.append(ConfigProblem(file, "reference.file", f"no such file: {ref_path}"))
        else:
            from vortexhub.study.plots import read_reference

            try:
                cols = read_reference(ref_path)
            except ValueError as exc:
                problems.append(ConfigProblem(file, "reference.file", str(exc)))
            else:
                need = [ref.x or ref.parameter, *ref.figures.values()]
                for col in need:
                    if col not in cols:
                        problems.append(ConfigProblem(
                            file, "reference", f"no column {col!r} in {ref.file}"
                            f"{did_you_mean(col, cols)} (columns: {', '.join(cols)})"))
    if study.figures is not None and ref is not None:
        for fig in ref.figures:
            if fig not in study.figures:
                problems.append(ConfigProblem(file, f"reference.figures.{fig}",
                                              f"is not one of the figures {study.figures}"))
    return problems


def resolve_scenario(study: Study) -> str | ConfigProblem:
    """The base scenario for ``vortexhub run``: an absolute file path, or a packaged name."""
    file = study.path.name if study.path is not None else "study"
    ref = study.scenario
    local = study.base_dir / ref
    if local.is_file():
        return str(local.resolve())
    if "/" in ref or ref.endswith((".yaml", ".yml")):
        if Path(ref).is_absolute() and Path(ref).is_file():
            return ref
        return ConfigProblem(file, "scenario", f"no such scenario file: {local}")
    try:
        find_scenario(ref)
    except ConfigError as exc:
        return ConfigProblem(file, "scenario", exc.problems[0].message)
    return ref


def load_study(ref: str | Path, overrides: Sequence[str] = ()) -> Study:
    """Read and check a study file (or a packaged study's name).

    ``overrides`` (``KEY=VALUE``) are appended to the study's ``set`` (``vortexhub sweep
    --set``).

    Raises
    ------
    ConfigError
        Every problem at once, each naming the file and the key.
    """
    path = find_study(ref)
    file = path.name
    data, problems = load_yaml_file(path, file)
    if problems or data is None:
        raise ConfigError(problems or [ConfigProblem(file, "", "the study file is empty")])
    if not isinstance(data, dict):
        raise ConfigError([ConfigProblem(file, "", "expected a mapping of study keys (scenario, "
                                                   "parameters, ...)")])
    if "path" in data:
        raise ConfigError([ConfigProblem(file, "path", "unknown key")])
    try:
        extra = list(overrides)
        if extra:
            given = data.get("set", [])
            data = {**data, "set": [*(given if isinstance(given, list) else [given]), *extra]}
        study = Study.model_validate({**data, "path": path.resolve()})
    except ValidationError as exc:
        raise ConfigError(problems_from_validation_error(exc, file, (), Study, None, data)
                          ) from None
    problems = _later_checks(study, file)
    if problems:
        raise ConfigError(problems)
    return study
