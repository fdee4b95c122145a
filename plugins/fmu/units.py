"""Unit strings of model descriptions and of the bus: parse, compare, write in bus style.

FMI tools write ``N.m``, ``m/s2``, ``kg.m2``; the bus writes ``N*m``, ``m/s^2``, ``kg*m^2``.
A unit is a product of known symbols with integer exponents, optionally divided by more
(``N.m.s/rad``); it parses to a scale factor to SI and exponents of (kg, m, s, A, K, rad).
Angles keep their own dimension (rad) so that a moment [N*m] never silently feeds a
torsional stiffness input [N*m/rad].
"""

from __future__ import annotations

import math
import re

# symbol -> (factor to SI, exponents of kg, m, s, A, K, rad)
_SYMBOLS: dict[str, tuple[float, tuple[int, ...]]] = {
    "1": (1.0, (0, 0, 0, 0, 0, 0)),
    "kg": (1.0, (1, 0, 0, 0, 0, 0)), "g": (1e-3, (1, 0, 0, 0, 0, 0)),
    "m": (1.0, (0, 1, 0, 0, 0, 0)), "mm": (1e-3, (0, 1, 0, 0, 0, 0)),
    "cm": (1e-2, (0, 1, 0, 0, 0, 0)), "km": (1e3, (0, 1, 0, 0, 0, 0)),
    "ft": (0.3048, (0, 1, 0, 0, 0, 0)),
    "s": (1.0, (0, 0, 1, 0, 0, 0)), "ms": (1e-3, (0, 0, 1, 0, 0, 0)),
    "min": (60.0, (0, 0, 1, 0, 0, 0)), "h": (3600.0, (0, 0, 1, 0, 0, 0)),
    "Hz": (1.0, (0, 0, -1, 0, 0, 0)),
    "A": (1.0, (0, 0, 0, 1, 0, 0)), "K": (1.0, (0, 0, 0, 0, 1, 0)),
    "rad": (1.0, (0, 0, 0, 0, 0, 1)), "deg": (math.pi / 180.0, (0, 0, 0, 0, 0, 1)),
    "N": (1.0, (1, 1, -2, 0, 0, 0)), "kN": (1e3, (1, 1, -2, 0, 0, 0)),
    "Pa": (1.0, (1, -1, -2, 0, 0, 0)), "J": (1.0, (1, 2, -2, 0, 0, 0)),
    "W": (1.0, (1, 2, -3, 0, 0, 0)), "V": (1.0, (1, 2, -3, -1, 0, 0)),
}
_FACTOR = re.compile(r"^([A-Za-z]+|1)(?:\^?(-?\d+))?$")


class UnitParseError(ValueError):
    """A unit string that is not a product of known symbols."""


def parse(unit: str) -> tuple[float, tuple[int, ...]]:
    """Scale factor to SI and dimension exponents (kg, m, s, A, K, rad) of ``unit``.

    Raises
    ------
    UnitParseError
        If a symbol is unknown or the syntax is not ``a.b^2/c``.
    """
    text = unit.replace(" ", "")
    if text in ("", "1", "-"):
        return 1.0, _SYMBOLS["1"][1]
    num, _, den = text.partition("/")
    factor, dims = 1.0, [0] * 6
    for part, sign in ((num, 1), (den, -1)):
        if not part and sign == -1:
            continue
        for token in re.split(r"[.*]", part.strip("()")):
            match = _FACTOR.match(token)
            if not match or match.group(1) not in _SYMBOLS:
                raise UnitParseError(f"unknown unit '{unit}' (symbol '{token}')")
            f, d = _SYMBOLS[match.group(1)]
            power = sign * int(match.group(2) or 1)
            factor *= f ** power
            dims = [a + power * b for a, b in zip(dims, d, strict=True)]
    return factor, tuple(dims)


def bus_style(unit: str) -> str:
    """Write an FMI unit the way the bus does: ``N.m`` -> ``N*m``, ``m/s2`` -> ``m/s^2``."""
    text = unit.replace(" ", "").replace(".", "*")
    return re.sub(r"([A-Za-z])(-?\d+)", r"\1^\2", text) or "1"


def same(a: str, b: str) -> bool:
    """Whether two unit strings are the same unit algebraically (``N*m`` == ``m*N``).

    Units this module cannot parse are compared as bus-style strings.
    """
    try:
        fa, da = parse(a)
        fb, db = parse(b)
    except UnitParseError:
        return bus_style(a) == bus_style(b)
    return da == db and math.isclose(fa, fb, rel_tol=1e-12)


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
