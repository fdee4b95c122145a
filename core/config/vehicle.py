"""Typed vehicle definitions: lifting surfaces, airfoil polars, tilting systems, references.

```yaml
vehicle:
  name: weber_wing
  surfaces:
    wing:
      span: 2.489            # [m] tip to tip (symmetric) or root to tip
      chord: 0.4978          # root chord [m]
      taper: 1.0
      sweep_deg: 45.0        # of the leading edge (sweep_ref: leading_edge | quarter_chord)
      n_span: 100            # elements across the span
      spacing: uniform       # uniform | cosine | geometric (expansion_ratio: root/tip)
      n_chord: 1             # 1 = lifting line
      airfoil: {polar: vehicles/airfoils/xf-rae101-il-1000000.csv, drag: pressure}
  tilting:
    canard: {surfaces: [canard], hinge_point_B: [0.0, 0, 0], hinge_axis_B: [0, 1, 0]}
  reference: {area: 1.239, chord: 0.4978, span: 2.489, point_B: [0, 0, 0]}
```

Relative polar paths are looked up in the scenario's folder (the validation context's
``base_dir``), the working directory, then the packaged configs folder (``vortexhub/configs``),
and stored resolved.
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import Field, ValidationInfo, field_validator, model_validator

from vortexhub.core.config.base import StrictModel
from vortexhub.core.config.mass import MassProperties
from vortexhub.core.geometry.airfoil import Polar, load_polar_csv, neuralfoil_polar
from vortexhub.core.geometry.wing import WingGeometry, mesh_wing
from vortexhub.core.kinematics.systems import TiltingSystem
from vortexhub.core.kinematics.vehicle import Reference, Surface, Vehicle, check_tilting

__all__ = ["AirfoilConfig", "ReferenceConfig", "SurfaceConfig", "TiltConfig", "VehicleConfig",
           "build_vehicle", "resolve_data_path"]

Vec3 = tuple[float, float, float]


def resolve_data_path(path: str, base_dir: str | Path | None = None) -> Path:
    """A data file: absolute, or relative to ``base_dir``, the working directory or the
    packaged configs.

    Raises
    ------
    ValueError
        Listing the places looked in.
    """
    p = Path(path)
    if p.is_absolute():
        if p.is_file():
            return p
        raise ValueError(f"file not found: {p}")
    tried = ([Path(base_dir) / p] if base_dir is not None else []) + [Path.cwd() / p]
    try:
        from importlib import resources

        tried.append(Path(str(resources.files("vortexhub.configs"))) / p)
    except (ModuleNotFoundError, TypeError):
        pass
    for cand in tried:
        if cand.is_file():
            return cand
    raise ValueError(f"file {path!r} not found (looked in: {', '.join(str(t) for t in tried)})")


class AirfoilConfig(StrictModel):
    """Section polar for the parasitic drag: a CSV file or NeuralFoil for a named airfoil.

    Parameters
    ----------
    polar : str, optional
        CSV polar (airfoiltools/XFOIL export or ``alpha,cl,cd,cm``).
    drag : {'total', 'pressure'}
        ``pressure`` uses XFOIL's ``Cdp`` (no skin friction).
    neuralfoil : str, optional
        NACA 4-digit name (``naca0012``) evaluated with NeuralFoil at ``reynolds``.
    reynolds : float, optional
        Chord Reynolds number for NeuralFoil [1].
    """

    polar: str | None = None
    drag: Literal["total", "pressure"] = "total"
    neuralfoil: str | None = None
    reynolds: float | None = Field(default=None, gt=0)

    @field_validator("polar")
    @classmethod
    def _resolve(cls, v: str | None, info: ValidationInfo) -> str | None:
        if v is None:
            return v
        base = (info.context or {}).get("base_dir") if info.context else None
        return str(resolve_data_path(v, base))

    @model_validator(mode="after")
    def _one_source(self):
        if (self.polar is None) == (self.neuralfoil is None):
            raise ValueError("give exactly one of 'polar' (a CSV file) and 'neuralfoil' "
                             "(an airfoil name)")
        if self.neuralfoil is not None and self.reynolds is None:
            raise ValueError("'neuralfoil' needs 'reynolds'")
        return self

    def load(self) -> Polar:
        """Read or compute the polar."""
        if self.polar is not None:
            return load_polar_csv(resolve_data_path(self.polar), drag=self.drag)
        return neuralfoil_polar(self.neuralfoil, self.reynolds)


class SurfaceConfig(StrictModel):
    """One trapezoidal lifting surface (see :class:`vortexhub.core.geometry.wing.WingGeometry`).

    Lengths [m], angles [deg]; ``position_B`` is the root leading edge in the body frame.
    """

    span: float = Field(gt=0)
    chord: float = Field(gt=0, description="root chord [m]")
    taper: float = Field(default=1.0, gt=0)
    sweep_deg: float = Field(default=0.0, gt=-80, lt=80)
    sweep_ref: Literal["leading_edge", "quarter_chord"] = "leading_edge"
    dihedral_deg: float = Field(default=0.0, gt=-90, lt=90)
    twist_root_deg: float = 0.0
    twist_tip_deg: float = 0.0
    symmetric: bool = True
    n_span: int = Field(default=40, ge=1)
    spacing: Literal["uniform", "cosine", "geometric"] = "uniform"
    expansion_ratio: float = Field(default=1.0, gt=0)
    n_chord: int = Field(default=1, ge=1)
    chord_spacing: Literal["uniform", "cosine"] = "uniform"
    position_B: Vec3 = (0.0, 0.0, 0.0)
    orientation_deg: Vec3 = (0.0, 0.0, 0.0)
    airfoil: AirfoilConfig | None = None
    shed_wake: bool = True

    @field_validator("n_span")
    @classmethod
    def _even(cls, v: int, info: ValidationInfo) -> int:
        # a field check (``symmetric`` is validated before it), so that it is reported
        # together with the other mistakes of the block
        if info.data.get("symmetric", True) and v % 2:
            raise ValueError(f"a symmetric surface needs an even n_span, got {v}")
        return v

    def geometry(self, name: str) -> WingGeometry:
        """The :class:`WingGeometry` of this surface."""
        return WingGeometry(
            name=name, span=self.span, root_chord=self.chord, taper=self.taper,
            sweep_deg=self.sweep_deg, sweep_ref=self.sweep_ref, dihedral_deg=self.dihedral_deg,
            twist_root_deg=self.twist_root_deg, twist_tip_deg=self.twist_tip_deg,
            symmetric=self.symmetric, n_span=self.n_span, spacing=self.spacing,
            expansion_ratio=self.expansion_ratio, n_chord=self.n_chord,
            position_B=self.position_B, orientation_deg=self.orientation_deg)


class TiltConfig(StrictModel):
    """A tilting system: surfaces rotating about a body-fixed hinge by ``vehicle/tilt/<name>``.

    Parameters
    ----------
    surfaces : list of str
    hinge_point_B : tuple of float
        [m]
    hinge_axis_B : tuple of float
        Right-handed rotation axis (``[0, 1, 0]``: positive angles nose up).
    offset_deg : float
        Fixed angle added to the command [deg].
    """

    surfaces: list[str] = Field(min_length=1)
    hinge_point_B: Vec3 = (0.0, 0.0, 0.0)
    hinge_axis_B: Vec3 = (0.0, 1.0, 0.0)
    offset_deg: float = 0.0

    @model_validator(mode="after")
    def _axis(self):
        if np.linalg.norm(self.hinge_axis_B) < 1e-12:
            raise ValueError("hinge_axis_B must not be the zero vector")
        return self


class ReferenceConfig(StrictModel):
    """Reference values of the vehicle coefficients (default: from the first surface)."""

    area: float | None = Field(default=None, gt=0, description="[m^2]")
    chord: float | None = Field(default=None, gt=0, description="[m]")
    span: float | None = Field(default=None, gt=0, description="[m]")
    point_B: Vec3 = (0.0, 0.0, 0.0)


class VehicleConfig(StrictModel):
    """Surfaces, tilting systems and reference values of a vehicle."""

    name: str = "vehicle"
    surfaces: dict[str, SurfaceConfig] = Field(min_length=1)
    tilting: dict[str, TiltConfig] = Field(default_factory=dict)
    reference: ReferenceConfig = Field(default_factory=ReferenceConfig)
    mass: MassProperties | None = None

    @model_validator(mode="after")
    def _systems(self):
        names = sorted(self.surfaces)
        check_tilting(names, {n: sys.surfaces for n, sys in self.tilting.items()})
        for s in names:
            if "/" in s or not s:
                raise ValueError(f"surface name {s!r}: no '/' allowed (it becomes a signal name)")
        return self


def build_vehicle(cfg: VehicleConfig) -> Vehicle:
    """Mesh the surfaces, load their polars and assemble the :class:`Vehicle`."""
    surfaces = []
    for name, sc in cfg.surfaces.items():
        mesh = mesh_wing(sc.geometry(name), chord_spacing=sc.chord_spacing)
        polar = sc.airfoil.load() if sc.airfoil is not None else None
        surfaces.append(Surface(mesh=mesh, polar=polar, shed_wake=sc.shed_wake))
    tilting = [TiltingSystem(name=n, surfaces=tuple(t.surfaces), hinge_point_B=t.hinge_point_B,
                             hinge_axis_B=t.hinge_axis_B,
                             offset_rad=float(np.radians(t.offset_deg)))
               for n, t in cfg.tilting.items()]
    first = surfaces[0].mesh
    r = cfg.reference
    first_cfg = next(iter(cfg.surfaces.values()))
    ref = Reference(area=r.area or first.area, chord=r.chord or first.mac,
                    span=r.span or first_cfg.span, point_B=r.point_B)
    return Vehicle(surfaces=surfaces, tilting=tilting, reference=ref)
