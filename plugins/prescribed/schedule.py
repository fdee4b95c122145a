"""Schedules by phases: one table of rows in YAML, expanded into the prescribed functions.

A maneuver such as a tilt-wing transition is a few phases (hover, transition, cruise) with
several quantities changing together; writing one time function per quantity spreads the
phase times over many keys. A schedule keeps them in one table::

    schedule:
      columns: [t, tilt.main, tilt.tandem, rpm.main, collective.main, velocity_N.0, pitch]
      rows:
        - [0.0, 90deg, 90deg, 900, 0deg,  0.0, 0deg]    # hover
        - [0.5, 90deg, 90deg, 900, 0deg,  0.0, 0deg]    # end of the hover hold
        - [3.5,  0deg,  0deg, 700, 20deg, 15.0, 0deg]   # end of the transition: cruise
      interpolation: smooth                             # or linear (default)

Columns: ``t`` first [s], strictly increasing down the rows; then any of the targets

- ``velocity_N.0`` ``velocity_N.1`` ``velocity_N.2`` [m/s] (N, E, D components) or
  ``position_N.0`` ... [m] (not both kinds); the components not in the table are 0;
- ``roll``, ``pitch``, ``yaw`` [rad];
- ``tilt.<system>`` [rad] (``vehicle/tilt/<system>``), ``rpm.<system>`` [rev/min, >= 0]
  (``vehicle/rpm/<system>``), ``collective.<system>`` [rad] (``vehicle/collective/<system>``).

Each cell is a number or a quantity (``"90deg"``), in the target's unit. Every column becomes a
``{type: table, t: <t column>, values: <its column>, interpolation: ...}`` time function
(:class:`vortexhub.core.kinematics.timefunc.Table`): the values at the rows exactly; in between
``linear`` (straight lines, rate jumps at the rows) or ``smooth`` (the C1 smoothstep blend of
each pair of rows: rate zero at every row, bounded second derivative, so a velocity column
gives finite accelerations); before the first and after the last row the end values hold.

A target given both by the table and by its own key (``tilt: {main: ...}`` and a column
``tilt.main``; ``velocity_N: [...]`` and a column ``velocity_N.0``) is refused, as are an
unknown target, a repeated column, a row of the wrong length, a time that does not increase and
a negative rpm; each message names the column or the row.
"""

from __future__ import annotations

import re
from typing import Literal

from pydantic import Field, model_validator

from vortexhub.core.config.base import StrictModel
from vortexhub.core.kinematics.timefunc import Quantity, Table

__all__ = ["SCALAR_TARGETS", "SYSTEM_TARGETS", "VECTOR_TARGETS", "ScheduleConfig",
           "split_target"]

#: Vector targets: key -> number of components (``velocity_N.0`` ... ``velocity_N.2``).
VECTOR_TARGETS = {"velocity_N": 3, "position_N": 3}
#: Scalar targets: the Euler angles [rad].
SCALAR_TARGETS = ("roll", "pitch", "yaw")
#: Per-system targets: ``<kind>.<system>``.
SYSTEM_TARGETS = ("tilt", "rpm", "collective")

_SYSTEM = re.compile(r"^[A-Za-z_][A-Za-z0-9_\-]*$")
_UNITS = {"velocity_N": "m/s", "position_N": "m", "roll": "rad", "pitch": "rad", "yaw": "rad",
          "tilt": "rad", "rpm": "rev/min", "collective": "rad"}
_EXPECTED = ("expected one of velocity_N.0|1|2, position_N.0|1|2, roll, pitch, yaw, "
             "tilt.<system>, rpm.<system>, collective.<system>")


def split_target(column: str) -> tuple[str, str | int | None]:
    """``(key, member)`` of a schedule column: ``("velocity_N", 0)``, ``("tilt", "main")``,
    ``("pitch", None)``.

    Raises
    ------
    ValueError
        For a column that names no target, with the list of targets.
    """
    head, dot, tail = column.partition(".")
    if head in SCALAR_TARGETS and not dot:
        return head, None
    if head in VECTOR_TARGETS and dot and tail.isdigit() and int(tail) < VECTOR_TARGETS[head]:
        return head, int(tail)
    if head in SYSTEM_TARGETS and dot and _SYSTEM.match(tail):
        return head, tail
    raise ValueError(f"unknown target {column!r}: {_EXPECTED}")


def unit_of(column: str) -> str:
    """The unit of a schedule column [what its cells are in]."""
    return "s" if column == "t" else _UNITS[split_target(column)[0]]


class ScheduleConfig(StrictModel):
    """``schedule:`` block of the ``prescribed`` plugin (see the module docstring).

    Parameters
    ----------
    columns : list of str
        ``t`` first, then the targets.
    rows : list of list of float
        One row per phase boundary: the time [s] and a value per target (quantities such as
        ``"90deg"`` accepted).
    interpolation : {'linear', 'smooth'}
        Between rows: straight lines, or the C1 smoothstep blend (zero rate at every row).
    """

    columns: list[str] = Field(min_length=2)
    rows: list[list[Quantity]] = Field(min_length=1)
    interpolation: Literal["linear", "smooth"] = "linear"

    @model_validator(mode="after")
    def _check(self):
        cols = self.columns
        if cols[0] != "t":
            raise ValueError(f"columns[0] must be 't' (the time of each row [s]), got "
                             f"{cols[0]!r}")
        seen: dict[str, int] = {}
        kinds = set()
        for j, col in enumerate(cols[1:], start=1):
            if col == "t":
                raise ValueError(f"columns[{j}]: 't' is the first column only")
            try:
                key, _ = split_target(col)
            except ValueError as exc:
                raise ValueError(f"columns[{j}]: {exc}") from None
            if col in seen:
                raise ValueError(f"columns[{j}]: {col!r} is also columns[{seen[col]}] (one "
                                 "column per target)")
            seen[col] = j
            if key in VECTOR_TARGETS:
                kinds.add(key)
        if len(kinds) > 1:
            raise ValueError("columns: velocity_N.* and position_N.* exclude each other (the "
                             "vehicle follows either a velocity or a position)")
        n = len(cols)
        for i, row in enumerate(self.rows):
            if len(row) != n:
                raise ValueError(f"rows[{i}]: {len(row)} values for {n} columns "
                                 f"({', '.join(cols)})")
            if i and not row[0] > self.rows[i - 1][0]:
                raise ValueError(f"rows[{i}]: t = {row[0]:g} s does not increase (rows[{i - 1}] "
                                 f"has t = {self.rows[i - 1][0]:g} s); the rows are in time "
                                 "order, one per phase boundary")
            for j, col in enumerate(cols):
                if col.startswith("rpm.") and row[j] < 0.0:
                    raise ValueError(f"rows[{i}], column {col!r}: {row[j]:g} rev/min is "
                                     "negative; a rotor speed is >= 0 (the rotation sense is "
                                     "the rotor's, CW/CCW)")
        return self

    @property
    def times(self) -> list[float]:
        """The ``t`` column [s]."""
        return [float(row[0]) for row in self.rows]

    def column(self, name: str) -> list[float]:
        """The values of one column, in its unit (:func:`unit_of`)."""
        j = self.columns.index(name)
        return [float(row[j]) for row in self.rows]

    def functions(self) -> dict[str, Table]:
        """Every target column as its table function, by column name."""
        t = self.times
        return {col: Table(type="table", t=t, values=self.column(col),
                           interpolation=self.interpolation)
                for col in self.columns[1:]}
