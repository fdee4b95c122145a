"""``config:`` block of the ``jsbsim`` plugin (validated before the run).

```yaml
plugins:
  fdm:
    use: jsbsim
    config:
      earth: flat                  # flat (non-rotating, clean checks) | wgs84 (JSBSim's Earth)
      # mass properties, first found: inline `mass:`, the `mass:` block of a `vehicle:` file
      # (relative to the scenario's folder; for runs without an engine vehicle), else the
      # engine vehicle's `mass:` block (resource vehicle/mass, resolved by `check`)
      mass: {mass: 2.0, principal: [0.1, 0.2, 0.3]}
      initial:
        altitude: 1000.0           # [m] above sea level
        euler: [0, 2deg, 0]        # roll, pitch, yaw [rad]
        v_B: [15, 0, 0]            # [m/s]; or v_N: [...]; or airspeed + alpha + gamma
        omega_B: [0, 0, 0]         # [rad/s]
      integrators: {rotational_rate: euler, translational_rate: euler,
                    rotational_position: buss2, translational_position: ab2}
      substeps: 1                  # JSBSim frames per bus step (loads held over them)
      extra_forces: [prop/thrust_B]   # more (3,) force inputs in B [N], at the reference point
      extra_moments: []               # more (3,) moment inputs in B [N m]
      constant_force_B: [0, 0, 0]     # [N] added to the inputs (checks)
      constant_moment_B: [0, 0, 0]    # [N m]
      ground: {terminate_altitude: 0.0, contacts: []}
      release_time: 0.0            # [s] until then hold the initial velocity and attitude
      summary_window: 0.0          # [s] average the glide figures over the last ... (0: off)
```
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Literal

import yaml
from pydantic import Field, ValidationInfo, field_validator, model_validator

from vortexhub.adapters.jsbsim import INTEGRATORS, Integrators
from vortexhub.core.config.base import StrictModel
from vortexhub.core.config.mass import MassProperties
from vortexhub.core.kinematics.timefunc import Quantity
from vortexhub.plugins.jsbsim.aircraft import AircraftSettings

__all__ = ["ContactSettings", "GroundSettings", "InitialSettings", "IntegratorSettings",
           "JSBSimConfig"]

_SIGNAL = re.compile(r"^[A-Za-z_][\w\-]*(/[A-Za-z_][\w\-]*)+$")
Integrator = Literal[tuple(INTEGRATORS)]  # type: ignore[valid-type]
Q3 = tuple[Quantity, Quantity, Quantity]


class InitialSettings(StrictModel):
    """Initial conditions; velocity by ``v_B``, ``v_N`` or ``airspeed`` + ``alpha`` + ``gamma``.

    Parameters
    ----------
    altitude : float
        Altitude of the CG above sea level [m], > 0.
    latitude, longitude : float
        Start point [rad] (``wgs84`` only).
    euler : (3,) float
        Roll, pitch, yaw (3-2-1) [rad]. With ``airspeed``, the pitch is ``gamma + alpha`` (wings
        level) and ``euler`` must leave it 0.
    v_B, v_N : (3,) float, optional
        Velocity of the CG relative to the ground, in B or N [m/s].
    airspeed, alpha, gamma : float, optional
        Speed [m/s], angle of attack and flight-path angle [rad] (no wind, no sideslip).
    omega_B : (3,) float
        Body rates [rad/s].
    """

    altitude: Quantity = Field(1000.0, gt=0)
    latitude: Quantity = 0.0
    longitude: Quantity = 0.0
    euler: Q3 = (0.0, 0.0, 0.0)
    v_B: Q3 | None = None
    v_N: Q3 | None = None
    airspeed: Quantity | None = Field(None, ge=0)
    alpha: Quantity | None = None
    gamma: Quantity | None = None
    omega_B: Q3 = (0.0, 0.0, 0.0)

    @model_validator(mode="after")
    def _one_velocity(self) -> InitialSettings:
        wind = [self.airspeed, self.alpha, self.gamma]
        given = [k for k, v in (("v_B", self.v_B), ("v_N", self.v_N)) if v is not None]
        if any(v is not None for v in wind):
            if any(v is None for v in wind):
                raise ValueError("give airspeed, alpha and gamma together")
            given.append("airspeed/alpha/gamma")
            if self.euler[1] != 0.0:
                raise ValueError("with airspeed/alpha/gamma the pitch is gamma + alpha; leave "
                                 "euler[1] at 0")
        if len(given) > 1:
            raise ValueError(f"give one initial velocity, not {' and '.join(given)}")
        return self

    def resolved(self) -> tuple[tuple, tuple | None, tuple | None]:
        """``(euler, v_B, v_N)`` with the airspeed form turned into ``euler`` and ``v_B``."""
        if self.airspeed is None:
            return tuple(self.euler), self.v_B, self.v_N
        a, g, V = float(self.alpha), float(self.gamma), float(self.airspeed)
        euler = (self.euler[0], g + a, self.euler[2])
        return euler, (V * math.cos(a), 0.0, V * math.sin(a)), None


class IntegratorSettings(StrictModel):
    """JSBSim's integrator per state (``none euler trapezoidal ab2 ab3 ab4 ab5``; the rotational
    position also ``buss1 buss2 local_linearization``)."""

    rotational_rate: Integrator = "euler"
    translational_rate: Integrator = "euler"
    rotational_position: Integrator = "buss2"
    translational_position: Integrator = "ab2"

    @model_validator(mode="after")
    def _allowed(self) -> IntegratorSettings:
        Integrators(**self.model_dump()).codes()  # ValueError for a rotational-only method
        return self


class ContactSettings(StrictModel):
    """A ground contact point (JSBSim BOGEY): position in B [m], spring [N/m], damping
    [N s/m]."""

    position_B: Q3
    spring: float = Field(gt=0)
    damping: float = Field(ge=0)
    static_friction: float = Field(0.8, ge=0)
    dynamic_friction: float = Field(0.5, ge=0)


class GroundSettings(StrictModel):
    """Ground handling: stop the run at an altitude, and optional contact points.

    Parameters
    ----------
    terminate_altitude : float or None
        End the run (TERMINATE) when the reference point's altitude falls to this [m];
        ``null`` never stops (then give contacts, or the body falls through the ground).
    contacts : list of ContactSettings
        JSBSim ground reactions.
    """

    terminate_altitude: float | None = 0.0
    contacts: list[ContactSettings] = Field(default_factory=list)


class JSBSimConfig(StrictModel):
    """The ``jsbsim`` plugin's settings (see the module docstring).

    ``release_time`` [s]: until then the bus loads are replaced by the hold loads that cancel
    gravity (force ``-m g`` at the reference point, moment ``cg_B x F`` so that none acts about
    the CG): the vehicle flies its initial velocity and attitude unaccelerated while the
    engine's wake develops, and is released into free flight at ``release_time``.
    """

    earth: Literal["flat", "wgs84"] = "flat"
    mass: MassProperties | None = None
    vehicle: str | None = None
    aircraft: AircraftSettings | None = None  # an existing JSBSim aircraft (aircraft.py)

    @field_validator("aircraft")
    @classmethod
    def _own_mass(cls, value, info: ValidationInfo):
        if value is not None and (info.data.get("mass") or info.data.get("vehicle")):
            raise ValueError("an existing aircraft has its own mass: leave 'mass' and "
                             "'vehicle' out beside 'aircraft'")
        return value

    initial: InitialSettings = Field(default_factory=InitialSettings)
    integrators: IntegratorSettings = Field(default_factory=IntegratorSettings)
    substeps: int = Field(1, ge=1)
    extra_forces: list[str] = Field(default_factory=list)
    extra_moments: list[str] = Field(default_factory=list)
    constant_force_B: Q3 = (0.0, 0.0, 0.0)
    constant_moment_B: Q3 = (0.0, 0.0, 0.0)
    ground: GroundSettings = Field(default_factory=GroundSettings)
    release_time: float = Field(0.0, ge=0)
    summary_window: float = Field(0.0, ge=0)

    @field_validator("extra_forces", "extra_moments")
    @classmethod
    def _signal_names(cls, names: list[str]) -> list[str]:
        for n in names:
            if not _SIGNAL.match(n):
                raise ValueError(f"signal name {n!r}: expected 'group/quantity'")
            if n in ("aero/force_B", "aero/moment_B"):
                raise ValueError(f"{n!r} is already an input of the plugin")
        if len(set(names)) != len(names):
            raise ValueError("a signal is listed twice")
        return names

    @field_validator("vehicle")
    @classmethod
    def _vehicle_file(cls, name: str | None, info: ValidationInfo) -> str | None:
        if name is None:
            return None
        path = Path(name)
        base = (info.context or {}).get("base_dir")
        if not path.is_absolute() and base is not None:
            path = Path(base) / path
        if not path.is_file():
            raise ValueError(f"no such vehicle file '{name}' (looked for {path})")
        return str(path)

    @model_validator(mode="after")
    def _mass_source(self) -> JSBSimConfig:
        if self.mass is not None and self.vehicle is not None:
            raise ValueError("give either 'mass' or 'vehicle' (whose mass block is used), "
                             "not both")
        if self.vehicle is not None:
            object.__setattr__(self, "mass", vehicle_mass(Path(self.vehicle)))
        if self.earth == "flat" and (self.initial.latitude or self.initial.longitude):
            raise ValueError("initial.latitude/longitude apply to earth: wgs84 only")
        return self


def vehicle_mass(path: Path) -> MassProperties:
    """The ``mass:`` block of a vehicle YAML file, validated.

    Raises
    ------
    ValueError
        If the file has no ``mass:`` block or the block is invalid (message names the file).
    """
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    if isinstance(data, dict) and "vehicle" in data and isinstance(data["vehicle"], dict):
        data = data["vehicle"]
    if not isinstance(data, dict) or data.get("mass") is None:
        raise ValueError(f"vehicle file {path} has no 'mass:' block (mass, cg_B, inertia)")
    try:
        return MassProperties.model_validate(data["mass"])
    except ValueError as exc:
        raise ValueError(f"vehicle file {path}, key 'mass': {exc}") from exc
