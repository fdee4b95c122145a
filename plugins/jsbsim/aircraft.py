"""``config.aircraft`` of the ``jsbsim`` plugin: fly an existing JSBSim aircraft folder.

```yaml
plugins:
  fdm:
    use: jsbsim
    config:
      aircraft:
        folder: jsbsim/aircraft/sgs233   # relative to the scenario's folder (or absolute)
        reference: CG                    # the body reference point: CG (at load), AERORP,
                                         # VRP, EYEPOINT, or [x, y, z] structural [in]
        aero: false                      # switch its aerodynamics off: the engine's loads are
                                         # the aerodynamics (true: they add to its own)
```

The aircraft's mass, CG, inertia, ground contacts and propulsion are its own (``mass:`` and
``vehicle:`` are refused beside it); the bus loads (``aero/force_B``, ``aero/moment_B`` and the
extras) act at the reference point, which the engine's vehicle geometry must share. The copy
JSBSim flies, with the loads added, stays in ``<run>/jsbsim/<plugin>/``. Adapter:
``vortexhub.adapters.jsbsim_aircraft.prepare_aircraft``.
"""

from __future__ import annotations

from pathlib import Path

from pydantic import ValidationInfo, field_validator

from vortexhub.adapters.jsbsim_aircraft import ExistingAircraft
from vortexhub.core.config.base import StrictModel

__all__ = ["AircraftSettings"]


class AircraftSettings(StrictModel):
    """An existing JSBSim aircraft (see the module docstring).

    Parameters
    ----------
    folder : str
        The aircraft folder holding ``<name>.xml`` (relative to the scenario's folder).
    name : str or None
        Model name (file stem); default: the folder's name.
    reference : str or (3,) float
        Body reference point: ``CG``, ``AERORP``, ``VRP``, ``EYEPOINT`` or structural [in].
    aero : bool
        Keep the aircraft's own aerodynamics.
    """

    folder: str
    name: str | None = None
    reference: str | tuple[float, float, float] = "CG"
    aero: bool = True

    @field_validator("folder")
    @classmethod
    def _folder(cls, folder: str, info: ValidationInfo) -> str:
        path = Path(folder)
        base = (info.context or {}).get("base_dir")
        if not path.is_absolute() and base is not None:
            path = Path(base) / path
        if not path.is_dir():
            raise ValueError(f"no such aircraft folder '{folder}' (looked for {path})")
        return str(path)

    @field_validator("reference")
    @classmethod
    def _reference(cls, ref):
        if isinstance(ref, str) and ref.upper() not in ("CG", "AERORP", "VRP", "EYEPOINT"):
            raise ValueError(f"reference {ref!r}: expected CG, AERORP, VRP, EYEPOINT or a "
                             "structural point [x, y, z] in inches")
        return ref

    def source(self) -> ExistingAircraft:
        """The adapter's description of the aircraft."""
        stem = self.name or Path(self.folder).name
        if not (Path(self.folder) / f"{stem}.xml").is_file():
            raise ValueError(f"aircraft folder {self.folder}: no {stem}.xml")
        return ExistingAircraft(self.folder, self.reference, self.aero, self.name)
