"""``vortexhub fmu-info PATH``: what an FMU offers the bus, before writing its ``config:`` block.

Lists the model (FMI version, interfaces, default experiment, capability flags, unit
definitions) and every variable with causality, variability, type, unit, start value and array
shape, and says which variables can be mapped (``inputs:``/``outputs:``) and whose start can
be set (``start_values:``), as the ``fmu`` plugin's check sees them (``docs/fmu.md``).

:func:`fmu_info` is the typer command (the CLI registers it); :func:`describe` and
:func:`format_info` are the parts a test or another front end uses.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Annotated

import typer

from vortexhub.adapters.fmi_model import BUS_TYPES, Variable, model_info

_COLUMNS = ("name", "causality", "variability", "type", "unit", "start", "use")


@dataclass(frozen=True)
class FMUDescription:
    """The model and its variables, as :func:`describe` reads them.

    Attributes
    ----------
    header : list of (str, str)
        Model-level facts (label, value), in print order.
    variables : list of dict
        One row per variable: the keys of ``_COLUMNS``.
    refused : str or None
        Why the ``fmu`` plugin refuses the FMU (no co-simulation interface ...), else None.
    """

    header: list[tuple[str, str]]
    variables: list[dict[str, str]]
    refused: str | None


def _use(var: Variable) -> str:
    if var.type not in BUS_TYPES:
        return f"not on the bus ({var.type})"
    uses = []
    if var.causality in ("input", "output"):
        uses.append(var.causality + "s:")
    if var.start_settable:
        uses.append("start_values:")
    return " ".join(uses) or "-"


def describe(path: str | Path) -> FMUDescription:
    """Read the model description of ``path`` (a ``.fmu``, an extracted folder or the XML).

    Raises
    ------
    FileNotFoundError
        If ``path`` does not exist.
    """
    from fmpy import read_model_description

    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"FMU not found: {path}")
    md = read_model_description(str(path), validate=True)
    refused = None
    try:
        info = model_info(md, path.name)
    except ValueError as exc:
        refused = str(exc)
        info = None
    interfaces = [k for k, attr in (("co-simulation", "coSimulation"),
                                    ("model exchange", "modelExchange"),
                                    ("scheduled execution", "scheduledExecution"))
                  if getattr(md, attr, None) is not None]
    de = md.defaultExperiment
    experiment = ", ".join(f"{k} {getattr(de, a)}" for k, a in (
        ("start", "startTime"), ("stop", "stopTime"), ("step", "stepSize"),
        ("tolerance", "tolerance")) if de is not None and getattr(de, a) is not None)
    header = [("model", md.modelName or ""), ("FMI", str(md.fmiVersion)),
              ("interfaces", ", ".join(interfaces) or "none"),
              ("default experiment", experiment or "none")]
    if info is not None:
        flags = [f for f, on in (("canGetAndSetFMUstate", info.can_get_set_state),
                                 ("canSerializeFMUstate", info.can_serialize_state)) if on]
        header.append(("capabilities", ", ".join(flags) or "none"))
        units = [f"{u.name} = {u.factor:g} SI" + (f" + {u.offset:g}" if u.offset else "")
                 for u in info.unit_definitions.values()]
        header.append(("unit definitions", "; ".join(units) or "none"))
    rows = []
    for v in md.modelVariables:
        var = info.variables[v.name] if info is not None else None
        unit = v.unit or (getattr(v.declaredType, "unit", None) if v.declaredType else None)
        shape = tuple(getattr(v, "shape", None) or ())
        start = "" if v.start is None else str(v.start)
        if shape:
            start = f"[{start}]" if start else ""
        kind = v.type + (f"[{','.join(map(str, shape))}]" if shape else "")
        rows.append({"name": v.name, "causality": v.causality or "local",
                     "variability": v.variability or "continuous", "type": kind,
                     "unit": unit or "", "start": start,
                     "use": _use(var) if var is not None else "-"})
    return FMUDescription(header, rows, refused)


def format_info(path: str | Path, causality: str | None = None) -> str:
    """The text :func:`fmu_info` prints: the header, then one aligned line per variable."""
    desc = describe(path)
    lines = [f"{label}: {value}" for label, value in desc.header]
    if desc.refused:
        lines.append(f"refused by the fmu plugin: {desc.refused}")
    rows = [r for r in desc.variables if causality is None or r["causality"] == causality]
    widths = {c: max([len(c), *(len(r[c]) for r in rows)]) for c in _COLUMNS}
    lines.append("")
    lines.append("  ".join(c.ljust(widths[c]) for c in _COLUMNS).rstrip())
    for r in rows:
        lines.append("  ".join(r[c].ljust(widths[c]) for c in _COLUMNS).rstrip())
    return "\n".join(lines)


def fmu_info(
    path: Annotated[Path, typer.Argument(help="A .fmu file (or an extracted FMU folder).",
                                         exists=True)],
    causality: Annotated[str | None, typer.Option(
        help="Only variables of this causality (input, output, parameter, local ...).")]
        = None,
) -> None:
    """List an FMU's variables: causality, variability, type, unit, start, use on the bus."""
    try:
        text = format_info(path, causality)
    except Exception as exc:  # noqa: BLE001 - an unreadable FMU is one line, exit 2
        typer.echo(f"{path}: cannot read the model description: {exc}", err=True)
        raise typer.Exit(2) from None
    typer.echo(text)
