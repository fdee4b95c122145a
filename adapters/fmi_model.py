"""What an FMU's model description says, in the form the fmu plugin needs (FMI 2.0 and 3.0).

Read with fmpy (``read_model_description``) and reduced to :class:`ModelInfo`: the variables
(type, causality, variability, initial, unit, start, array shape), the output dependencies,
the capability flags, the default experiment and the unit definitions (factor and offset to the
SI base units). :mod:`vortexhub.adapters.fmi` re-exports these names.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

_FMI2_TYPES = {"Real": "Real", "Integer": "Integer", "Enumeration": "Integer",
               "Boolean": "Boolean", "String": "String"}
_FMI3_TYPES = {"Float64": "Float64", "Float32": "Float32", "Int8": "Int8", "UInt8": "UInt8",
               "Int16": "Int16", "UInt16": "UInt16", "Int32": "Int32", "UInt32": "UInt32",
               "Int64": "Int64", "UInt64": "UInt64", "Enumeration": "Int64",
               "Boolean": "Boolean", "String": "String", "Binary": "Binary"}
REAL_TYPES = ("Real", "Float64", "Float32")
INTEGER_TYPES = ("Integer", "Enumeration", "Int8", "UInt8", "Int16", "UInt16", "Int32",
                 "UInt32", "Int64", "UInt64")
BUS_TYPES = (*REAL_TYPES, *INTEGER_TYPES, "Boolean")
"""FMI types that can meet the bus (String, Binary and Clock cannot)."""

# exponent order of fmpy's BaseUnit
BASE_UNITS = ("kg", "m", "s", "A", "K", "mol", "cd", "rad")


@dataclass(frozen=True)
class UnitDefinition:
    """One ``<Unit>`` of ``<UnitDefinitions>``: ``SI value = factor * value + offset``.

    Attributes
    ----------
    name : str
        The unit's name as variables refer to it.
    factor, offset : float
        Conversion to the SI base units.
    exponents : tuple of int
        Exponents of (kg, m, s, A, K, mol, cd, rad).
    """

    name: str
    factor: float
    offset: float
    exponents: tuple[int, ...]


@dataclass(frozen=True)
class Variable:
    """One model variable of the model description.

    Attributes
    ----------
    name, type, causality, variability : str
        As declared (``type``: ``Real``/``Integer``/``Boolean`` in FMI 2, ``Float64`` ... in 3).
    vr : int
        Value reference.
    unit : str or None
        Declared unit (directly or through its declared type).
    start : str or None
        Declared start value (text, as in the XML; an array's values separated by spaces).
    description : str
        Its description.
    initial : str or None
        ``exact``, ``approx``, ``calculated`` (or None where not declared).
    shape : tuple of int
        ``()`` for a scalar; an FMI 3 array's dimensions (structural parameters resolved to
        their start values).
    """

    name: str
    vr: int
    type: str
    causality: str
    variability: str
    unit: str | None
    start: str | None
    description: str
    initial: str | None = None
    shape: tuple[int, ...] = ()

    @property
    def size(self) -> int:
        """Number of values (1 for a scalar)."""
        n = 1
        for d in self.shape:
            n *= d
        return n

    @property
    def start_settable(self) -> bool:
        """Whether a start value may be set before/at initialisation (as fmpy allows).

        Parameters and inputs, and every other variable with ``initial`` exact or approx
        (states such as a bouncing ball's height); never constants, the independent variable
        or structural parameters (FMI 3 configuration mode, not supported here).
        """
        if self.variability == "constant" or self.causality in ("independent",
                                                                 "structuralParameter"):
            return False
        if self.causality in ("parameter", "input"):
            return True
        return self.initial in ("exact", "approx")


@dataclass(frozen=True)
class ModelInfo:
    """What the model description says, in the form the callers need.

    Attributes
    ----------
    fmi_version : int
        2 or 3.
    model_name, model_identifier, guid : str
        Identity of the model.
    variables : dict
        Name -> :class:`Variable`, in declaration order.
    output_dependencies : dict
        Output name -> names of the variables it depends on at the same instant, or None when
        the model structure does not say (then it depends on every input).
    can_get_set_state, can_serialize_state : bool
        Capability flags of the co-simulation interface.
    default_step : float or None
        ``DefaultExperiment/stepSize`` [s].
    default_tolerance, default_stop : float or None
        ``DefaultExperiment/tolerance`` and ``stopTime`` [s].
    unit_definitions : dict
        Unit name -> :class:`UnitDefinition`.
    """

    fmi_version: int
    model_name: str
    model_identifier: str
    guid: str
    variables: dict[str, Variable]
    output_dependencies: dict[str, list[str] | None]
    can_get_set_state: bool
    can_serialize_state: bool
    default_step: float | None
    default_tolerance: float | None = None
    default_stop: float | None = None
    unit_definitions: dict[str, UnitDefinition] = field(default_factory=dict)

    def names(self, causality: str) -> list[str]:
        """Names of the variables of one causality (``input``, ``output``, ``parameter``)."""
        return [v.name for v in self.variables.values() if v.causality == causality]

    def depends_on_inputs(self, output: str, inputs: set[str] | None = None) -> bool:
        """Whether ``output`` depends at the same instant on an input (of ``inputs``)."""
        deps = self.output_dependencies.get(output)
        if deps is None:
            return True
        known = set(self.names("input")) if inputs is None else inputs
        return any(d in known for d in deps)


def read_model_info(path: str | Path) -> ModelInfo:
    """Read the model description of a ``.fmu`` (or an extracted folder, or the XML itself).

    Raises
    ------
    FileNotFoundError
        If ``path`` does not exist.
    ValueError
        If the FMU is not FMI 2 or 3, or has no co-simulation interface.
    """
    from fmpy import read_model_description

    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"FMU not found: {path}")
    md = read_model_description(str(path), validate=True)
    return model_info(md, str(path))


def _float(text: Any) -> float | None:
    return None if text is None else float(text)


def model_info(md: Any, where: str = "FMU") -> ModelInfo:
    """Convert an fmpy ``ModelDescription`` to :class:`ModelInfo`."""
    major = int(str(md.fmiVersion).split(".")[0])
    if major not in (2, 3):
        raise ValueError(f"{where}: FMI {md.fmiVersion} is not supported (FMI 2.0 or 3.0 only)")
    if md.coSimulation is None:
        offered = [k for k, attr in (("model exchange", "modelExchange"),
                                     ("scheduled execution", "scheduledExecution"))
                   if getattr(md, attr, None) is not None]
        clocks = [v.name for v in md.modelVariables if v.type == "Clock"]
        why = f" (it offers {' and '.join(offered)} only)" if offered else ""
        if clocks:
            why += (f"; its clocks ({', '.join(clocks)}) need a scheduling master, which the "
                    "bus is not")
        raise ValueError(f"{where}: the FMU has no co-simulation interface{why}")
    variables = {}
    for v in md.modelVariables:
        unit = v.unit
        if unit is None and v.declaredType is not None:
            unit = getattr(v.declaredType, "unit", None)
        shape = tuple(int(d) for d in (getattr(v, "shape", None) or ()))
        variables[v.name] = Variable(v.name, int(v.valueReference), v.type, v.causality or "local",
                                     v.variability or "continuous", unit or None,
                                     None if v.start is None else str(v.start),
                                     v.description or "", v.initial, shape)
    deps: dict[str, list[str] | None] = {}
    for unknown in md.outputs:
        deps[unknown.variable.name] = (None if unknown.dependencies is None
                                       else [d.name for d in unknown.dependencies])
    for name, var in variables.items():
        if var.causality == "output" and name not in deps:
            deps[name] = None
    units = {}
    for u in md.unitDefinitions or ():
        base = u.baseUnit
        if base is None:
            continue
        units[u.name] = UnitDefinition(u.name, float(base.factor or 1.0),
                                       float(base.offset or 0.0),
                                       tuple(int(getattr(base, k) or 0) for k in BASE_UNITS))
    cs = md.coSimulation
    de = md.defaultExperiment
    return ModelInfo(major, md.modelName or "", cs.modelIdentifier, md.guid or "", variables, deps,
                     bool(getattr(cs, "canGetAndSetFMUstate", False)),
                     bool(getattr(cs, "canSerializeFMUstate", False)),
                     _float(de.stepSize) if de is not None else None,
                     _float(de.tolerance) if de is not None else None,
                     _float(de.stopTime) if de is not None else None, units)
