"""Units of model descriptions against the bus: FMU unit definitions, conversions, checks.

FMI tools write ``N.m``, ``m/s2``, ``kg.m2``; the bus writes ``N*m``, ``m/s^2``, ``kg*m^2``.
Parsing and algebraic comparison are the bus's own (:mod:`vortexhub.core.units`, re-exported
here); this module adds the FMU's ``<UnitDefinitions>`` (factor, offset) and the conversions
between an FMU variable and its bus signal.
"""

from __future__ import annotations

import math

from vortexhub.core.units import UnitParseError, bus_style, parse, same

__all__ = ["UnitParseError", "bus_style", "compare", "conversion", "from_definition", "parse",
           "same"]


def from_definition(definition) -> tuple[float, float, tuple[int, ...]] | None:
    """(factor, offset, exponents of kg, m, s, A, K, rad) of an FMU ``<Unit>`` definition.

    ``definition`` is a :class:`vortexhub.adapters.fmi_model.UnitDefinition` (SI value =
    factor * value + offset); None if it uses mol or cd, which the bus units do not.
    """
    kg, m, s, a, k, mol, cd, rad = definition.exponents
    if mol or cd:
        return None
    return definition.factor, definition.offset, (kg, m, s, a, k, rad)


def _fmu_side(unit: str, fmu_def) -> tuple[float, float, tuple[int, ...]]:
    """(factor, offset, exponents) of an FMU unit: its definition, else its symbols.

    Where both exist and differ only in the angle exponent (a tool that writes angles
    without ``rad`` in the base unit), the symbols' dimension wins, so a ``rad`` input stays
    an angle.
    """
    try:
        parsed = parse(unit)
    except UnitParseError:
        if fmu_def is None:
            raise
        return fmu_def
    if fmu_def is None:
        return parsed[0], 0.0, parsed[1]
    if fmu_def[2][:5] != parsed[1][:5]:
        return fmu_def
    return fmu_def[0], fmu_def[1], parsed[1]


def conversion(fmu_unit: str, bus_unit: str, to_fmu: bool,
               definition=None) -> tuple[float, float]:
    """(scale, offset) from ``bus_unit`` to ``fmu_unit`` (``to_fmu``) or back.

    Input: ``fmu = scale * bus + offset``; output: ``bus = scale * fmu + offset``. The FMU
    side uses its unit definition (factor and offset to SI) where given, else the symbols.

    Raises
    ------
    UnitParseError
        If a unit cannot be read.
    ValueError
        If the dimensions differ.
    """
    f_bus, d_bus = parse(bus_unit)
    f_fmu, o_fmu, d_fmu = _fmu_side(fmu_unit, from_definition(definition)
                                    if definition is not None else None)
    if d_fmu != d_bus:
        raise ValueError(f"units are incompatible: FMU '{fmu_unit}', bus '{bus_unit}'")
    if to_fmu:
        return f_bus / f_fmu, -o_fmu / f_fmu
    return f_fmu / f_bus, o_fmu / f_bus


def compare(fmu_unit: str, bus_unit: str, scaled: bool, to_fmu: bool = True,
            definition=None) -> str | None:
    """Why ``fmu_unit`` and ``bus_unit`` do not match (None if they do).

    Parameters
    ----------
    fmu_unit, bus_unit : str
        The FMU variable's declared unit and the bus signal's unit.
    scaled : bool
        Whether the mapping gives an explicit scale or offset (then a pure factor is accepted).
    to_fmu : bool
        Direction of the mapping (input: ``fmu = scale bus + offset``; output:
        ``bus = scale fmu + offset``), for the suggested scale and offset.
    definition : UnitDefinition, optional
        The FMU's own definition of ``fmu_unit`` (``<UnitDefinitions>``): its factor, offset
        and base-unit exponents are used instead of parsing the symbol.
    """
    fmu_def = from_definition(definition) if definition is not None else None
    try:
        f_bus, d_bus = parse(bus_unit)
        f_fmu, o_fmu, d_fmu = _fmu_side(fmu_unit, fmu_def)
    except UnitParseError:
        if bus_style(fmu_unit) == bus_style(bus_unit) or scaled:
            return None
        return f"units differ: FMU '{fmu_unit}', bus '{bus_unit}' (give scale/offset if meant)"
    if d_fmu != d_bus:
        return f"units are incompatible: FMU '{fmu_unit}', bus '{bus_unit}'"
    ratio = f_bus / f_fmu if to_fmu else f_fmu / f_bus
    offset = -o_fmu / f_fmu if to_fmu else o_fmu / f_bus
    if not scaled and (not math.isclose(ratio, 1.0, rel_tol=1e-12) or offset != 0.0):
        give = f"scale: {ratio:.12g}" + (f", offset: {offset:.12g}" if offset else "")
        return (f"units differ by a factor: FMU '{fmu_unit}', bus '{bus_unit}' "
                f"(give {give})")
    return None
