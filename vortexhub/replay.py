"""``vortexhub replay``: a run's MCAP log summarised and exported as CSV, PNG and VTK files.

>>> import vortexhub.replay
>>> rec = vortexhub.replay.open("runs/swept_wing-20261213T102200Z/run.mcap")  # doctest: +SKIP
>>> cl = rec["aero/CL"]                       # SignalData: cl.t [s], cl.values, cl.unit
>>> vortexhub.replay.export(rec.path, csv=["aero/CL"], plot=["aero/*"])  # doctest: +SKIP

The reading API (:func:`open`, :class:`Recording`, :class:`SignalData`, :class:`ReplayError`)
lives in ``vortexhub.adapters.mcap_recording`` and is re-exported here as the public name; this
module adds the exports and the command built on it.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from vortexhub.adapters.mcap_codec import LIFTING_LINES, PARTICLES
from vortexhub.adapters.mcap_recording import Recording, ReplayError, SignalData, open

__all__ = ["Recording", "ReplayError", "SignalData", "export", "open", "print_overview",
           "replay_command", "write_csv", "write_plot", "write_vtk"]


# ---------------------------------------------------------------------- exports and the command
def _file_stem(name: str) -> str:
    """File name of a signal: ``aero/force_B`` -> ``aero_force_B``."""
    return name.replace("/", "_")


def write_csv(sig: SignalData, path: Path) -> Path:
    """One CSV per signal: ``t [s]`` then one column per component, headed ``name.x [unit]``."""
    if any(s < 0 for s in sig.shape):
        raise ReplayError(f"{sig.name}: variable shape {sig.shape}, not exportable as CSV")
    cols = sig.columns()
    head = ["t [s]"] + [f"{sig.name}{'' if c == 'value' else '.' + c} [{sig.unit}]"
                        for c in cols]
    flat = np.asarray(sig.values).reshape(len(sig), -1)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w") as fh:
        fh.write(",".join(head) + "\n")
        for t, row in zip(sig.t_ns, flat, strict=True):
            fh.write(repr(int(t) / 1e9) + "," + ",".join(repr(v.item()) for v in row) + "\n")
    return path


def write_plot(sig: SignalData, path: Path) -> Path:
    """PNG of a signal against time, units on both axes, one line per component."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if any(s < 0 for s in sig.shape):
        raise ReplayError(f"{sig.name}: variable shape {sig.shape}, not plottable over time")
    flat = np.asarray(sig.values, dtype=float).reshape(len(sig), -1)
    fig, ax = plt.subplots(figsize=(7, 4), dpi=110)
    cols = sig.columns()
    for j, c in enumerate(cols):
        ax.plot(sig.t, flat[:, j], label=None if c == "value" else c,
                drawstyle="steps-post" if np.dtype(sig.dtype).kind in "biu" else "default")
    frame = f", frame {sig.frame}" if sig.frame else ""
    ax.set_xlabel("t [s]")
    ax.set_ylabel(f"{sig.name} [{sig.unit}]")
    ax.set_title(f"{sig.name}{frame}")
    ax.grid(True, alpha=0.3)
    if len(cols) > 1:
        ax.legend(loc="best", fontsize="small")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return path


def write_vtk(rec: Recording, t_s: float, folder: Path) -> list[Path]:
    """Particle field and lifting lines held at ``t_s``, frame N, as ``.vtu`` files.

    Same arrays as the ``vtk`` plugin (``gamma``, ``gamma_norm``, ``sigma``; field ``time``
    = the time of the record used), through ``vortexhub.adapters.vtk``.
    """
    from vortexhub.adapters.vtk import write_points, write_segments

    written = []
    tag = f"{t_s:.6f}".replace(".", "p")
    if PARTICLES in rec and rec.info(PARTICLES).count:
        t_p, rows = rec.particles(t_s)
        rows = np.asarray(rows, dtype=float).reshape(-1, 7)
        gamma = rows[:, 3:6]
        written.append(write_points(
            folder / f"particles_t{tag}", rows[:, :3],
            {"gamma": gamma, "gamma_norm": np.linalg.norm(gamma, axis=1), "sigma": rows[:, 6]},
            field_data={"time": t_p}))
    if LIFTING_LINES in rec and rec.info(LIFTING_LINES).count:
        t_l, seg = rec.lifting_lines(t_s)
        written.append(write_segments(folder / f"lifting_lines_t{tag}",
                                      np.asarray(seg, dtype=float).reshape(-1, 2, 3),
                                      field_data={"time": t_l}))
    if not written:
        raise ReplayError(f"{rec.path}: no particle field or lifting lines recorded")
    return written


def _shape_text(meta: dict) -> str:
    if "shape" not in meta:
        return ""
    shape = json.loads(meta["shape"])
    return "x".join("n" if s < 0 else str(s) for s in shape) if shape else "scalar"


def print_overview(rec: Recording, console: Any) -> None:
    """The run's status, figures and channel list (counts, rates, units, frames)."""
    from rich.table import Table

    status, run = rec.status, rec.run
    state = status.get("status", "unknown (no final status: the run did not finish)")
    console.print(f"[bold]{rec.path}[/bold]  case {run.get('case') or '-'}  status "
                  f"[bold]{state}[/bold]" + ("" if rec.complete else
                                             f"  [red]truncated[/red] ({rec.recovery_error})"))
    if status.get("reason"):
        console.print(f"reason: {status['reason']}  (last tick {status.get('last_tick')}, "
                      f"t = {status.get('t_last_s')} s)")
    for ev in status.get("events", []) if isinstance(status.get("events"), list) else []:
        console.print(f"  {ev['plugin']}: {ev['status']} at tick {ev['tick']} "
                      f"(t = {ev['t_s']:g} s)")
    summary = rec.summary
    if summary:
        # a runner's summary.json: its figures, then the scalar facts (not config or plugins)
        figures = summary.get("figures") if isinstance(summary.get("figures"), dict) else {}
        facts = {k: v for k, v in summary.items()
                 if k != "figures" and not isinstance(v, dict | list)}
        table = Table(title="summary", show_header=False)
        for k, v in {**figures, **facts}.items():
            table.add_row(str(k), f"{v:.6g}" if isinstance(v, float) else str(v))
        console.print(table)
    table = Table(title="channels")
    for col in ("topic", "unit", "frame", "shape", "schema", "msgs", "rate [Hz]"):
        table.add_column(col, justify="right" if col in ("msgs", "rate [Hz]") else "left",
                         no_wrap=col == "topic", overflow="ellipsis")
    for ch in sorted(rec.channels, key=lambda c: c.topic):
        m = ch.metadata
        table.add_row(ch.topic, m.get("unit", ""), m.get("frame", ""), _shape_text(m),
                      ch.schema_name.rsplit(".", 1)[-1], str(ch.count), f"{rec.rate_hz(ch):.4g}")
    console.print(table)


def export(path: str | Path, csv: list[str] | None = None, plot: list[str] | None = None,
           vtk: list[float] | None = None, start: float | None = None,
           end: float | None = None, out: Path | None = None,
           console: Any = None, verify: bool = True) -> dict[str, list[Path]]:
    """Print the summary and channels of a log, then export what is asked.

    Parameters
    ----------
    path : str or Path
        ``run.mcap`` or its run folder.
    csv, plot : list of str
        Signal names or globs (entries may be comma-separated): one CSV / PNG each, named
        after the signal with ``/`` replaced by ``_`` (``aero/CL`` -> ``aero_CL.csv``).
    vtk : list of float
        Times [s] at which to write the particle field and lifting lines (held values, N).
    start, end : float, optional
        Time slice [s] for CSV and plots.
    out : Path, optional
        Output folder (default: the folder of the MCAP file); CSVs go to ``out/csv``, PNGs to
        ``out/plots``, VTK files to ``out/vtk``.
    console : rich.console.Console, optional
        Where to print (default: a new console).
    verify : bool
        Check the file's structure, CRCs and indexes first (:func:`open`).

    Returns
    -------
    dict
        ``{"csv": [...], "plots": [...], "vtk": [...]}`` paths written.

    Raises
    ------
    ReplayError
        Unknown signals (all of them) or a bad time range, before anything is written.
    """
    if console is None:
        from rich.console import Console

        console = Console()
    rec = open(path, verify=verify)
    if start is not None and end is not None and end < start:
        raise ReplayError(f"--end {end} s is before --start {start} s")
    csv_names = rec.match(csv or [], fixed_only=True)
    plot_names = rec.match(plot or [], fixed_only=True)
    if vtk:
        geo = [rec.info(n) for n in (PARTICLES, LIFTING_LINES) if n in rec]
        if not geo or all(c.count == 0 for c in geo):
            raise ReplayError(f"--vtk: {rec.path} holds no particle field or lifting lines")
        first = min(c.start_ns for c in geo if c.count) / 1e9
        early = [t for t in vtk if t < first]
        if early:
            raise ReplayError(f"--vtk: times {early} s are before the first recorded "
                              f"geometry ({first:g} s)")
    out = Path(out) if out is not None else rec.path.parent
    print_overview(rec, console)
    written: dict[str, list[Path]] = {"csv": [], "plots": [], "vtk": []}
    for name in csv_names:
        p = write_csv(rec.signal(name, start, end), out / "csv" / f"{_file_stem(name)}.csv")
        written["csv"].append(p)
    for name in plot_names:
        p = write_plot(rec.signal(name, start, end), out / "plots" / f"{_file_stem(name)}.png")
        written["plots"].append(p)
    for t in vtk or []:
        written["vtk"] += write_vtk(rec, float(t), out / "vtk")
    for kind, paths in written.items():
        for p in paths:
            console.print(f"wrote {kind}: {p}")
    return written


def replay_command(path: str | Path, csv: list[str] | None = None,
                   plot: list[str] | None = None, vtk: list[float] | None = None,
                   start: float | None = None, end: float | None = None,
                   out: Path | None = None, console: Any = None, verify: bool = True) -> int:
    """``vortexhub replay FILE``: :func:`export`, with errors printed; returns the exit code.

    Returns
    -------
    int
        0 when everything asked was written; 2 for a bad request (unknown signal, time
        outside the log) or a file that is not a readable run log (not MCAP, malformed,
        over a limit, records that are not what the logger writes), with one line saying why
        and no traceback.
    """
    if console is None:
        from rich.console import Console

        console = Console()
    try:
        export(path, csv=csv, plot=plot, vtk=vtk, start=start, end=end, out=out,
               console=console, verify=verify)
    except ReplayError as exc:
        console.print(f"[red]replay:[/red] {_one_line(str(exc))}", highlight=False, soft_wrap=True)
        return 2
    except (MemoryError, RecursionError, Exception) as exc:  # noqa: BLE001 - a crafted file
        why = _one_line(f"{path}: cannot read this log: {type(exc).__name__}: {exc}")
        console.print(f"[red]replay:[/red] {why}", highlight=False, soft_wrap=True)
        return 2
    return 0


def _one_line(text: str, limit: int = 400) -> str:
    """``text`` on one line, without control characters or console markup, at most
    ``limit`` characters."""
    from rich.markup import escape

    flat = "".join(c if c.isprintable() else repr(c)[1:-1] for c in " ".join(text.split()))
    return escape(flat if len(flat) <= limit else flat[:limit - 3] + "...")
