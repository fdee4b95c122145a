"""Typed rotor definitions: blade geometry (a FLOWUnsteady rotor file or inline tables), where the
rotor sits, its sense, its rotor system, and the polar corrections the engine applies.

```yaml
rotors:
  front:
    file: rotors/DJI9443.csv        # FLOWUnsteady rotor file (Rtip, Rhub, B, blade file)
    n_elements: 50                  # elements per blade
    spacing: uniform                # uniform | cosine | tip | linear (spacing_ratio: tip/hub)
    collective_deg: 0.0             # added to the twist [deg]
    sense: CCW                      # CW: angular velocity along +axis_B; CCW: along -axis_B
    position_B: [0.0, 0.0, 0.0]     # hub centre [m]
    axis_B: [-1.0, 0.0, 0.0]        # thrust direction in B (required)
    index_deg: 0.0                  # azimuth of blade 0 at t = 0 [deg]
    system: main                    # its rpm is vehicle/rpm/main [rpm]
    corrections: {rotational: none, compressibility: prandtl_glauert,
                  hub_tip_loss: none}
  inline_rotor:
    r_tip: 0.12
    r_hub: 0.01
    n_blades: 2
    chord: [[0.0, 0.12], [1.0, 0.05]]             # [r/R, c/R]
    twist_deg: [[0.0, 20.0], [1.0, 6.0]]          # [r/R, deg]
    sweep: [[0.0, 0.0], [1.0, 0.0]]               # [r/R, y/R]; optional (0)
    height: [[0.0, 0.0], [1.0, 0.0]]              # [r/R, z/R]; optional (0)
    airfoils: [[0.0, polars/root.csv], [1.0, polars/tip.csv]]   # [position, polar]
    sense: CW
    axis_B: [0, 0, -1]
    system: lift
rotor_systems:
  main: {rpm: 5400}                 # a time function [rev/min], used when no plugin publishes
                                    # vehicle/rpm/main; collective: 2deg (a time function
                                    # [rad]) unless a plugin publishes vehicle/collective/main
```

The airfoil positions (file tables and ``airfoils``) run from 0 at the hub to 1 at the tip,
``(r - Rhub) / (Rtip - Rhub)``, as FLOWUnsteady reads them. ``airfoil`` (one polar for the whole
blade) replaces the table.

``neuralfoil`` computes the section polars instead (:class:`NeuralFoilConfig`): NeuralFoil for
one airfoil at a few radial stations, each at its own Reynolds number, blended to the elements;
it replaces a rotor file's airfoil table and excludes ``airfoil`` and ``airfoils``::

    neuralfoil: {airfoil: naca4412, stations: 6, rho: 1.225, mu: 1.81e-5, n_crit: 9,
                 model_size: large}
 Relative paths are looked up as in
:func:`vortexhub.core.config.airfoil.resolve_data_path`; paths inside a rotor file are relative
to the file that names them. Every file is read when the config is validated, so ``check``
reports a broken rotor file at the ``file`` key, with the file and line.
"""

from __future__ import annotations

import math
import re
from dataclasses import replace
from typing import Literal

import numpy as np
from pydantic import Field, ValidationInfo, field_validator, model_validator

from vortexhub.core.config.airfoil import AirfoilConfig, resolve_data_path
from vortexhub.core.config.base import StrictModel
from vortexhub.core.config.rotor_neuralfoil import (
    SPEED_OF_SOUND_DEFAULT,
    NeuralFoilConfig,
    StationConditions,
    _base_dir,
    constant_rpm,
    read_contour_csv,
)
from vortexhub.core.geometry.airfoil import load_polar_csv
from vortexhub.core.geometry.rotor import (
    RotorGeometry,
    RotorTables,
    check_distribution,
    discretise_rotor,
    read_rotor_csv,
    rotor_tables_from_mapping,
)
from vortexhub.core.kinematics.timefunc import Constant, Ramp, Sine, Step, Table, TimeFunction

__all__ = ["NeuralFoilConfig", "PolarCorrections", "RotorConfig", "RotorSystemConfig",
           "SPEED_OF_SOUND_DEFAULT", "SplineConfig", "StationConditions", "constant_rpm",
           "read_contour_csv"]

Vec3 = tuple[float, float, float]
Rows = list[tuple[float, float]]

_INLINE_KEYS = ("r_tip", "r_hub", "n_blades", "chord", "twist_deg", "sweep", "height",
                "airfoils")
_NAME = re.compile(r"^[A-Za-z0-9_-]+$")


class SplineConfig(StrictModel):
    """Override of the blade file's spline (FLOWUnsteady ``spl_k``, ``spl_s``).

    Parameters
    ----------
    k : int, optional
        Order 1..5 (clamped to ``n_elements``).
    s : float, optional
        FITPACK smoothing, in the data's units (m for chord, sweep, height; deg for twist).
    """

    k: int | None = Field(default=None, ge=1, le=5)
    s: float | None = Field(default=None, ge=0)


class PolarCorrections(StrictModel):
    """Which corrections the engine applies to the section polars (functions of
    :mod:`vortexhub.core.aero.polars`).

    Parameters
    ----------
    rotational : {'none', 'du_selig', 'snel'}
        Rotational (stall delay) correction.
    extrapolation : {'viterna', 'none'}
        Extension of the polars to ±180 deg.
    compressibility : {'none', 'prandtl_glauert'}
    hub_tip_loss : {'none', 'prandtl', 'flowunsteady'}
        Hub/tip loss factor on the section lift. Default ``none``: the engine resolves the
        blades' trailing vorticity (the lattice's trailing legs to the trailing edge, then
        particles), which is what the factor stands for in momentum theory; a factor on top
        counts the loss twice (measured on the DJI 9443 hover, docs/theory_rotor.md).
        ``flowunsteady``: FLOWUnsteady's modified Prandtl factor (its rotor examples use it
        with their smoothed actuator line); ``prandtl``: the plain factor.
    """

    rotational: Literal["none", "du_selig", "snel"] = "none"
    extrapolation: Literal["viterna", "none"] = "viterna"
    compressibility: Literal["none", "prandtl_glauert"] = "prandtl_glauert"
    hub_tip_loss: Literal["none", "prandtl", "flowunsteady"] = "none"


class RotorConfig(StrictModel):
    """One rotor: its blade (``file`` or the inline keys), discretisation, placement and sense.

    Parameters
    ----------
    file : str, optional
        FLOWUnsteady rotor file; excludes the inline keys.
    r_tip, r_hub : float, optional
        Inline: tip and hub radius [m].
    n_blades : int, optional
        Inline: number of blades.
    chord, twist_deg, sweep, height : list of [r/R, value], optional
        Inline distributions: c/R, twist [deg], y/R (LE ahead along the motion), z/R (LE along
        the thrust axis); ``sweep`` and ``height`` default to zero.
    airfoils : list of [position, polar file], optional
        Inline airfoil table, position 0 at the hub, 1 at the tip.
    airfoil : AirfoilConfig, optional
        One polar for the whole blade, replacing any airfoil table.
    neuralfoil : NeuralFoilConfig, optional
        Polars computed with NeuralFoil at the stations' Reynolds numbers, replacing a rotor
        file's airfoil table; excludes ``airfoil`` and ``airfoils``. Needs the rotor system's
        rpm as a positive constant (checked by the vehicle config).
    n_elements : int
        Elements per blade (default 50, FLOWUnsteady's DJI 9443 mid/high-fidelity runs).
    spacing : {'uniform', 'cosine', 'tip', 'linear'}
        See :func:`vortexhub.core.geometry.rotor.rotor_node_fractions`.
    spacing_ratio : float
        Tip over hub element length for ``linear`` (FLOWUnsteady's ``blade_r``; 1/5 in its
        propeller examples).
    collective_deg : float
        Added to the twist [deg].
    spline : SplineConfig, optional
        Override the blade file's ``spl_k`` / ``spl_s``.
    sense : {'CW', 'CCW'}
        Seen from behind (looking along the thrust): ``CW`` angular velocity along ``axis_B``.
    position_B : 3 floats
        Hub centre in the body frame [m].
    axis_B : 3 floats
        Thrust direction in the body frame (normalised by the user of it); required.
    index_deg : float
        Azimuth of blade 0 at t = 0 [deg], measured in the rotation sense.
    system : str
        Rotor system (letters, digits, ``_``, ``-``); its rpm signal is ``vehicle/rpm/<system>``.
    shed_hub : bool
        Shed a trailing vortex from the blade root.
    corrections : PolarCorrections
    """

    file: str | None = None
    r_tip: float | None = Field(default=None, gt=0)
    r_hub: float | None = Field(default=None, ge=0)
    n_blades: int | None = Field(default=None, ge=1)
    chord: Rows | None = None
    twist_deg: Rows | None = None
    sweep: Rows | None = None
    height: Rows | None = None
    airfoils: list[tuple[float, str]] | None = None
    airfoil: AirfoilConfig | None = None
    neuralfoil: NeuralFoilConfig | None = None
    n_elements: int = Field(default=50, ge=4)
    spacing: Literal["uniform", "cosine", "tip", "linear"] = "uniform"
    spacing_ratio: float = Field(default=1.0, gt=0)
    collective_deg: float = Field(default=0.0, gt=-90, lt=90)
    spline: SplineConfig | None = None
    sense: Literal["CW", "CCW"]
    position_B: Vec3 = (0.0, 0.0, 0.0)
    axis_B: Vec3
    index_deg: float = 0.0
    system: str
    shed_hub: bool = False
    corrections: PolarCorrections = Field(default_factory=PolarCorrections)

    @field_validator("file")
    @classmethod
    def _read_file(cls, v: str | None, info: ValidationInfo) -> str | None:
        if v is None:
            return v
        path = str(resolve_data_path(v, _base_dir(info)))
        read_rotor_csv(path)  # every problem named with its file and line
        return path

    @field_validator("chord", "twist_deg", "sweep", "height")
    @classmethod
    def _rows(cls, v: Rows | None, info: ValidationInfo) -> Rows | None:
        if v is None:
            return v
        value = {"chord": "c/R", "twist_deg": "twist (deg)", "sweep": "y/R", "height": "z/R"}
        check_distribution(np.array(v, dtype=float).reshape(-1, 2), "",
                           [f"row {i}" for i in range(len(v))], value[info.field_name],
                           positive=info.field_name == "chord")
        return v

    @field_validator("airfoils")
    @classmethod
    def _polars(cls, v, info: ValidationInfo):
        if v is None:
            return v
        out = []
        for i, (pos, path) in enumerate(v):
            if i and pos <= v[i - 1][0]:
                raise ValueError(f"row {i}: position {pos:g} does not increase (the row before "
                                 f"has {v[i - 1][0]:g})")
            if not 0.0 <= pos <= 1.0:
                raise ValueError(f"row {i}: position {pos:g} is outside [0, 1] (0 at the hub, "
                                 "1 at the tip)")
            try:
                resolved = str(resolve_data_path(path, _base_dir(info)))
                load_polar_csv(resolved)
            except Exception as exc:  # noqa: BLE001 - any reading error is this row's problem
                raise ValueError(f"row {i}: polar {path!r}: {exc}") from None
            out.append((pos, resolved))
        return out

    @field_validator("axis_B")
    @classmethod
    def _axis(cls, v: Vec3) -> Vec3:
        if np.linalg.norm(v) < 1e-12:
            raise ValueError("axis_B must not be the zero vector (it is the thrust direction)")
        return v

    @field_validator("system")
    @classmethod
    def _system(cls, v: str) -> str:
        if not _NAME.match(v):
            raise ValueError(f"rotor system name {v!r}: letters, digits, '_' and '-' only (it "
                             "becomes the signal vehicle/rpm/<system>)")
        return v

    @model_validator(mode="after")
    def _one_source(self):
        given = self.model_fields_set
        inline = [k for k in _INLINE_KEYS if k in given]
        if self.file is not None and inline:
            raise ValueError(f"'file' and the inline blade keys exclude each other: remove "
                             f"{', '.join(repr(k) for k in inline)} (or 'file')")
        if self.file is None:
            missing = [k for k in ("r_tip", "r_hub", "n_blades", "chord", "twist_deg")
                       if getattr(self, k) is None]
            if missing:
                raise ValueError(f"missing {', '.join(repr(k) for k in missing)}: a rotor is a "
                                 "'file' or inline tables ('r_tip', 'r_hub', 'n_blades', "
                                 "'chord', 'twist_deg', ...)")
            if self.r_hub >= self.r_tip:
                raise ValueError(f"r_hub ({self.r_hub:g} m) must be smaller than r_tip "
                                 f"({self.r_tip:g} m)")
        if "spacing_ratio" in given and self.spacing != "linear":
            raise ValueError("'spacing_ratio' applies to spacing: linear only")
        if self.neuralfoil is not None:
            other = [k for k in ("airfoil", "airfoils") if getattr(self, k) is not None]
            if other:
                raise ValueError(f"'neuralfoil' and {other[0]!r} exclude each other: the "
                                 f"polars are computed by NeuralFoil or given, not both "
                                 f"(remove {other[0]!r} or 'neuralfoil')")
        tables = self.tables("rotor")
        if self.airfoil is None and self.neuralfoil is None and not tables.airfoils:
            if self.file:
                raise ValueError(f"no polar: rotor file {tables.source} has no airfoil table "
                                 "(airfoil_files); give 'airfoil' (one polar for the whole "
                                 "blade)")
            raise ValueError("no polar: the inline blade has no 'airfoils' table; give "
                             "'airfoil' (one polar for the whole blade) or 'airfoils'")
        if self.airfoil is not None or self.neuralfoil is not None:
            # not computed now (NeuralFoil is slow): geometry only
            tables = replace(tables, airfoils=())
        self._discretise(tables, "rotor")  # chord <= 0 after extrapolation, polar blending
        return self

    @property
    def sense_sign(self) -> int:
        """``+1`` for ``CW``, ``-1`` for ``CCW``."""
        return 1 if self.sense == "CW" else -1

    def tables(self, name: str) -> RotorTables:
        """The rotor's tables: read from ``file`` or built from the inline keys."""
        if self.file is not None:
            return read_rotor_csv(self.file, name=name)
        inline = {k: getattr(self, k) for k in _INLINE_KEYS if getattr(self, k) is not None}
        return rotor_tables_from_mapping(inline, name=name)

    def _discretise(self, tables: RotorTables, name: str, polar=None) -> RotorGeometry:
        spl = self.spline or SplineConfig()
        return discretise_rotor(tables, self.n_elements, spacing=self.spacing,
                                collective_deg=self.collective_deg, spline_k=spl.k,
                                spline_s=spl.s, name=name, spacing_ratio=self.spacing_ratio,
                                polar=polar)

    def geometry(self, name: str, rpm: float | None = None) -> RotorGeometry:
        """The discretised blade with one polar per element.

        Parameters
        ----------
        name : str
            The rotor's name (its key under ``rotors:``).
        rpm : float, optional
            The rotor system's constant rpm [rev/min]: with ``neuralfoil`` the polars are
            computed at its Reynolds numbers; without it such a geometry has no polars.
        """
        if self.neuralfoil is not None:
            geom = self._discretise(replace(self.tables(name), airfoils=()), name)
            if rpm is None:
                return geom
            return replace(geom, polars=self.neuralfoil.polars(geom, rpm))
        polar = self.airfoil.load() if self.airfoil is not None else None
        return self._discretise(self.tables(name), name, polar)


class RotorSystemConfig(StrictModel):
    """A rotor system: rotors that share one rpm signal ``vehicle/rpm/<name>`` and one
    collective pitch ``vehicle/collective/<name>``.

    Parameters
    ----------
    rpm : TimeFunction, optional
        Rotational speed [rev/min], >= 0, used when no plugin publishes
        ``vehicle/rpm/<name>``; without it a plugin must publish the signal. Constant, table,
        ramp, step and sine functions are checked for negative values here.
    collective : TimeFunction, optional
        Collective pitch [rad] (``"3deg"``), added to every blade's twist (the blade turns
        about its leading edge; positive raises it), used when no plugin publishes
        ``vehicle/collective/<name>``; default 0. It comes on top of each rotor's own static
        ``collective_deg``.
    """

    rpm: TimeFunction | None = None
    collective: TimeFunction | None = None

    @field_validator("rpm")
    @classmethod
    def _not_negative(cls, v):
        low = _range(v)[0]
        if low is not None and low < 0:
            raise ValueError(f"rpm must be >= 0 [rev/min] (the sense is the rotor's), got a "
                             f"minimum of {low:g}")
        return v

    @field_validator("collective")
    @classmethod
    def _within_90_deg(cls, v):
        low, high = _range(v)
        if low is not None and max(abs(low), abs(high)) >= 0.5 * math.pi:
            raise ValueError(f"collective must stay within +-90 deg (+-1.5708 rad), got "
                             f"{low:g} .. {high:g} rad")
        return v


def _range(fn) -> tuple[float | None, float | None]:
    """(min, max) of a constant, table, ramp, step or sine time function; (None, None) for the
    other kinds (checked at run time)."""
    if isinstance(fn, Constant):
        return fn.value_, fn.value_
    if isinstance(fn, Table):
        return min(fn.values), max(fn.values)
    if isinstance(fn, Ramp):
        return min(fn.start, fn.end), max(fn.start, fn.end)
    if isinstance(fn, Step):
        return min(fn.before, fn.after), max(fn.before, fn.after)
    if isinstance(fn, Sine):
        return fn.offset - abs(fn.amplitude), fn.offset + abs(fn.amplitude)
    return None, None
