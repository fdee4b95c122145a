"""The one base of every config model: :class:`StrictModel` (and its frozen variant).

Every model of a scenario block, of the engine's settings and of a plugin's ``Config`` derives
from :class:`StrictModel`, so that all of them read and fail alike:

- unknown keys are errors (``extra="forbid"``), reported by
  :func:`vortexhub.core.config.errors.problems_from_validation_error` as
  ``unknown key (did you mean 'x'?)``;
- every float is finite (``allow_inf_nan=False``): ``.nan``, ``.inf`` and ``-.inf`` are refused
  in every ``float`` field, also inside tuples, lists and mappings (``v_N: [.nan, 0, 0]``
  -> ``engine.state.v_N[0]: expected a finite number (got nan)``). A field that means
  "unbounded" says so with ``None``, never with ``inf``; a model that really needs a
  non-finite float must set ``allow_inf_nan=True`` on that field and document it;
- a value assigned after construction is validated again (``validate_assignment=True``);
- a field with an alias (``from`` of a connection, ``value`` of a constant time function) may
  also be given by its Python name (``populate_by_name=True``).

:class:`FrozenStrictModel` adds ``frozen=True`` for values that are shared and must not change
once built (the time functions of ``vortexhub.core.kinematics.timefunc``, which cache compiled
closures); assigning to one raises.

:func:`check_finite` applies the same rule by hand to a value typed ``Any`` (a connection's
start value).
"""

from __future__ import annotations

import math
from typing import Any

from pydantic import BaseModel, ConfigDict

__all__ = ["FrozenStrictModel", "StrictModel", "check_finite"]


def check_finite(value: Any, what: str = "value") -> Any:
    """Raise ``ValueError`` if ``value`` is, or holds (lists, tuples, mappings), a non-finite
    float; return ``value`` unchanged otherwise."""
    stack = [(value, "")]
    while stack:
        item, where = stack.pop()
        if isinstance(item, float) and not math.isfinite(item):
            raise ValueError(f"expected finite numbers (got {item} at {what}{where})")
        if isinstance(item, list | tuple):
            stack.extend((v, f"{where}[{i}]") for i, v in enumerate(item))
        elif isinstance(item, dict):
            stack.extend((v, f"{where}.{k}") for k, v in item.items())
    return value


class StrictModel(BaseModel):
    """Base of every config model: unknown keys are errors, floats finite, values re-checked
    on change."""

    model_config = ConfigDict(extra="forbid", validate_assignment=True, populate_by_name=True,
                              allow_inf_nan=False)


class FrozenStrictModel(StrictModel):
    """A :class:`StrictModel` whose instances are immutable (and hashable)."""

    model_config = ConfigDict(frozen=True)
