"""The one base of every config model: :class:`StrictModel` (and its frozen variant).

Every model of a scenario block, of the engine's settings and of a plugin's ``Config`` derives
from :class:`StrictModel`, so that all of them read and fail alike:

- unknown keys are errors (``extra="forbid"``), reported by
  :func:`vortexhub.core.config.errors.problems_from_validation_error` as
  ``unknown key (did you mean 'x'?)``;
- a value assigned after construction is validated again (``validate_assignment=True``);
- a field with an alias (``from`` of a connection, ``value`` of a constant time function) may
  also be given by its Python name (``populate_by_name=True``).

:class:`FrozenStrictModel` adds ``frozen=True`` for values that are shared and must not change
once built (the time functions of ``vortexhub.core.kinematics.timefunc``, which cache compiled
closures); assigning to one raises.
"""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict

__all__ = ["FrozenStrictModel", "StrictModel"]


class StrictModel(BaseModel):
    """Base of every config model: unknown keys are errors, values are re-checked on change."""

    model_config = ConfigDict(extra="forbid", validate_assignment=True, populate_by_name=True)


class FrozenStrictModel(StrictModel):
    """A :class:`StrictModel` whose instances are immutable (and hashable)."""

    model_config = ConfigDict(frozen=True)
