"""``vortexhub plot-maneuver SCENARIO``: the prescribed schedules as one PNG, before a long run.

The scenario is read as ``vortexhub check`` reads it (the same loader, the same ``--set``
overrides, every problem reported at once, exit 2). Nothing is run: every function of every
``prescribed`` plugin is evaluated on ``[0, t_end]`` (``t_end`` = steps x dt of the scenario)
and drawn, one panel per kind:

- velocity ``v_N`` [m/s] (N, E, D; a ``position_N`` maneuver's exact derivative) of the
  point the functions move (``pivot_B``);
- attitude: roll, pitch, yaw [deg];
- tilt angles ``vehicle/tilt/<system>`` [deg];
- rotor speeds [rev/min]: the plugin's ``rpm.<system>`` and, for every rotor system of the
  engine's vehicle that no plugin publishes, the system's own ``rpm`` (dashed);
- collective pitch [deg]: the plugin's ``collective.<system>`` and the rotor systems'
  ``collective`` where no plugin publishes it (dashed);
- the plugin's extra ``signals`` in their units.

Rows of a ``schedule`` table are marked by points on their curves and by vertical lines (the
phase boundaries). Kinds with nothing to draw are left out.

:func:`maneuver_curves` gives the curves as data (what a test checks); :func:`plot_maneuver` is
the typer command the CLI registers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated

import numpy as np
import typer

__all__ = ["Curve", "Panel", "maneuver_curves", "plot_maneuver", "write_png"]

_DEG = 180.0 / math.pi


@dataclass
class Curve:
    """One drawn function.

    Attributes
    ----------
    label : str
        Legend text (the key it came from).
    values : numpy.ndarray
        On the panel's time grid, in the panel's unit.
    rows : tuple of (list, list) or None
        Times [s] and values of the schedule rows on this curve.
    dashed : bool
        A default of the vehicle (not published by a plugin).
    """

    label: str
    values: np.ndarray
    rows: tuple[list[float], list[float]] | None = None
    dashed: bool = False


@dataclass
class Panel:
    """One axis: a kind of quantity in one unit."""

    title: str
    unit: str
    curves: list[Curve] = field(default_factory=list)


def _scaled(fn, t, scale: float, derivative: bool = False) -> np.ndarray:
    vals = fn.derivative(t) if derivative else fn.value(t)
    return scale * np.broadcast_to(np.asarray(vals, dtype=float), t.shape).copy()


def maneuver_curves(scenario, n: int = 801):
    """The curves of a loaded scenario's prescribed plugins and rotor systems.

    Parameters
    ----------
    scenario : vortexhub.core.config.Scenario
        From :func:`vortexhub.load_scenario`.
    n : int
        Points on ``[0, t_end]``.

    Returns
    -------
    t : numpy.ndarray
        The time grid [s].
    panels : list of Panel
        Non-empty panels, in the order of the module docstring.
    phases : list of float
        The schedule rows' times [s] (all plugins).
    """
    from vortexhub.plugins.prescribed.maneuver import PrescribedManeuver

    run = scenario.run
    t_end = run.n_steps * run.dt
    t = np.linspace(0.0, t_end, max(int(n), 2))
    panels = {k: Panel(*v) for k, v in {
        "velocity": ("velocity v_N", "m/s"), "attitude": ("attitude", "deg"),
        "tilt": ("tilt", "deg"), "rpm": ("rotor speed", "rev/min"),
        "collective": ("collective pitch", "deg"), "signals": ("other signals", "")}.items()}
    phases: list[float] = []
    published = {"rpm": set(), "collective": set()}
    entries = [e for e in scenario.plugins.values()
               if isinstance(e.cls, type) and issubclass(e.cls, PrescribedManeuver)]
    for entry in entries:
        cfg = entry.config
        fn = cfg.functions
        prefix = f"{entry.name}: " if len(entries) > 1 else ""
        sched = cfg.schedule
        cols = set(fn.scheduled)
        if sched is not None:
            phases += sched.times

        def rows(col: str, scale: float, sched=sched, cols=cols):
            if col not in cols:
                return None
            return sched.times, [scale * v for v in sched.column(col)]

        for key in ("velocity_N", "position_N"):
            vec = getattr(fn, key)
            if vec is None:
                continue
            for i, (f, axis) in enumerate(zip(vec, "NED", strict=True)):
                col = f"{key}.{i}"
                panels["velocity"].curves.append(Curve(
                    f"{prefix}v_{axis}" + (" (d/dt position_N)" if key == "position_N" else ""),
                    _scaled(f, t, 1.0, derivative=key == "position_N"),
                    rows(col, 1.0) if key == "velocity_N" else None))
        def label(key: str, cfg=cfg, prefix=prefix) -> str:
            renamed = cfg.publish_as.get(key)
            return f"{prefix}{key}" + (f" -> {renamed}" if renamed else "")

        for k in ("roll", "pitch", "yaw"):
            if not cfg.state and k not in cfg.publish_as:
                continue  # free flight: the FDM's attitude, not a schedule
            panels["attitude"].curves.append(Curve(label(k), _scaled(getattr(fn, k), t, _DEG),
                                                   rows(k, _DEG)))
        for group, scale in (("tilt", _DEG), ("rpm", 1.0), ("collective", _DEG)):
            for name, f in getattr(fn, group).items():
                panels[group].curves.append(Curve(label(f"{group}.{name}"),
                                                  _scaled(f, t, scale),
                                                  rows(f"{group}.{name}", scale)))
                if group in published:
                    published[group].add(name)
        for name, sig in cfg.signals.items():
            panels["signals"].curves.append(Curve(f"{prefix}{name} [{sig.unit}]",
                                                  _scaled(sig.function, t, 1.0)))
    _rotor_defaults(scenario, t, panels, published)
    return t, [p for p in panels.values() if p.curves], sorted(set(phases))


def _rotor_defaults(scenario, t, panels, published) -> None:
    """The engine's rotor systems' own rpm and collective where no plugin publishes them."""
    engine = scenario.plugins.get("aero")
    vehicle = getattr(getattr(engine, "config", None), "vehicle", None)
    if vehicle is None:
        return
    for name, system in vehicle.rotor_systems.items():
        for group, scale in (("rpm", 1.0), ("collective", _DEG)):
            f = getattr(system, group, None)
            if f is None or name in published[group]:
                continue
            if group == "collective" and not np.any(_scaled(f, t, 1.0)):
                continue  # a zero collective says nothing
            panels[group].curves.append(Curve(f"rotor_systems.{name}.{group}",
                                              _scaled(f, t, scale), dashed=True))


def write_png(path: Path, title: str, t: np.ndarray, panels: list, phases: list) -> Path:
    """Draw the panels (one axis each, shared time axis) into ``path`` (PNG)."""
    from vortexhub.plugins.monitors.plotting import new_figure

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig = new_figure((8.0, 2.1 * max(len(panels), 1) + 0.8))
    axes = fig.subplots(max(len(panels), 1), 1, sharex=True, squeeze=False)[:, 0]
    for ax, panel in zip(axes, panels, strict=False):
        for c in panel.curves:
            line, = ax.plot(t, c.values, "--" if c.dashed else "-", lw=1.4, label=c.label)
            if c.rows is not None:
                ax.plot(*c.rows, "o", ms=3.5, color=line.get_color())
        for tp in phases:
            ax.axvline(tp, color="0.6", lw=0.8, ls=":", zorder=0)
        ax.set_ylabel(f"{panel.title} [{panel.unit}]" if panel.unit else panel.title)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="best", ncol=2)
    if not panels:
        axes[0].text(0.5, 0.5, "no prescribed functions or rotor systems", ha="center",
                     transform=axes[0].transAxes)
    axes[-1].set_xlabel("t [s]")
    axes[-1].set_xlim(float(t[0]), float(t[-1]))
    fig.suptitle(title)
    fig.savefig(path, dpi=110)
    return path


def plot_maneuver(
        config: Annotated[str, typer.Argument(
            help="Scenario YAML file, or the name of a packaged scenario.")],
        out: Annotated[Path | None, typer.Option(
            "--out", "-o", help="PNG file (default ./<case>_maneuver.png).")] = None,
        set_: Annotated[list[str] | None, typer.Option(
            "--set", "-s", metavar="KEY=VALUE",
            help="Override a config key before validation (repeatable), as for check.")]
        = None,
        points: Annotated[int, typer.Option(
            "--points", min=2, help="Samples on [0, t_end].")] = 801,
) -> None:
    """Plot the prescribed maneuver (velocity, attitude, tilt, rpm, collective vs time) to a
    PNG without running it; prints the path."""
    from vortexhub.core.config import ConfigError
    from vortexhub.runner import check as check_scenario

    try:
        scenario = check_scenario(config, set_ or [])
    except ConfigError as exc:
        n = len(exc.problems)
        typer.echo(f"{n} problem{'s' if n != 1 else ''} found; nothing was plotted:", err=True)
        for problem in exc.problems:
            typer.echo(f"  {problem}", err=True)
        raise typer.Exit(2) from None
    t, panels, phases = maneuver_curves(scenario, points)
    path = out if out is not None else Path(f"{scenario.case}_maneuver.png")
    run = scenario.run
    write_png(path, f"{scenario.case}: prescribed maneuver, {run.n_steps} steps of "
                    f"{run.dt:g} s", t, panels, phases)
    typer.echo(str(path))
