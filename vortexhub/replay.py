"""Read a run's MCAP log back: numpy arrays per signal, summary, metadata; CSV, PNG, VTK export.

>>> import vortexhub.replay
>>> rec = vortexhub.replay.open("runs/swept_wing-20261213T102200Z/run.mcap")  # doctest: +SKIP
>>> cl = rec["aero/CL"]                       # SignalData: cl.t [s], cl.values, cl.unit
>>> rec.summary["CL"], rec.status["status"]   # doctest: +SKIP

Values come back exactly as they were on the bus (frame N/B, SI units, the signal's dtype and
shape); the particle field and the lifting lines are converted back from the viewer frame to N.
A file cut short (a killed run) is read up to its last complete chunk (``rec.complete`` is
False and ``rec.recovery_error`` says where it stopped).
"""

from __future__ import annotations

import fnmatch
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from vortexhub.adapters.mcap import ChannelInfo, McapFile
from vortexhub.plugins.mcap import codec

_SPECIAL = ("pointcloud", "scene_lines", "frame_transform")
_MCAP_MAGIC = b"\x89MCAP0\r\n"


class ReplayError(ValueError):
    """Bad replay request (unknown signal, time outside the log); the message says which."""


@dataclass
class SignalData:
    """One recorded signal.

    Attributes
    ----------
    name, unit, frame, dtype : str
        As declared on the bus (frame "" when none).
    shape : tuple of int
        Declared shape (``-1`` for a variable dimension).
    t_ns : np.ndarray
        Message times [ns] (simulation clock), increasing.
    values : np.ndarray or list of np.ndarray
        ``(n, *shape)`` array for fixed shapes; a list of arrays for variable shapes.
    fields : list of str or None
        Component names in the log (``x, y, z`` ...) for named-vector signals.
    """

    name: str
    unit: str
    frame: str
    shape: tuple[int, ...]
    dtype: str
    t_ns: np.ndarray
    values: Any
    fields: list[str] | None = None

    @property
    def t(self) -> np.ndarray:
        """Message times [s]."""
        return self.t_ns / 1e9

    def __len__(self) -> int:
        return len(self.t_ns)

    def at(self, t_s: float) -> np.ndarray:
        """Value held at time ``t_s`` [s] (zero-order hold: the last message at or before)."""
        i = int(np.searchsorted(self.t_ns, round(t_s * 1e9), side="right")) - 1
        if i < 0:
            raise ReplayError(f"{self.name}: no value at t = {t_s} s (first at {self.t[0]} s)")
        return self.values[i]

    def slice(self, start: float | None = None, end: float | None = None) -> SignalData:
        """Messages with ``start <= t <= end`` [s]."""
        lo = 0 if start is None else int(np.searchsorted(self.t_ns, round(start * 1e9)))
        hi = len(self.t_ns) if end is None else int(
            np.searchsorted(self.t_ns, round(end * 1e9), side="right"))
        return SignalData(self.name, self.unit, self.frame, self.shape, self.dtype,
                          self.t_ns[lo:hi], self.values[lo:hi], self.fields)

    def columns(self) -> list[str]:
        """Column labels of the flattened values (``x``, ``value``, ``[0,2]`` ...)."""
        if self.shape == ():
            return ["value"]
        if self.fields:
            return list(self.fields)
        return ["[" + ",".join(map(str, ix)) + "]" for ix in np.ndindex(*self.shape)]


class Recording:
    """An opened ``run.mcap``; see :func:`open`."""

    def __init__(self, path: str | Path, validate_crcs: bool = True):
        self.file = McapFile(path, validate_crcs=validate_crcs)
        self.path = self.file.path
        self.complete = self.file.complete
        self.recovery_error = self.file.recovery_error
        self.metadata = self.file.metadata()
        self._cache: dict[str, SignalData] = {}
        self._loaded = False

    # ------------------------------------------------------------------ catalogue
    @property
    def channels(self) -> list[ChannelInfo]:
        """Every channel (signals, /tf), with message counts and time spans."""
        return list(self.file.channels.values())

    @property
    def signals(self) -> list[str]:
        """Names of the recorded bus signals."""
        return [c.metadata["signal"] for c in self.channels if "signal" in c.metadata]

    def info(self, name: str) -> ChannelInfo:
        """Channel of a signal name (or of a topic such as ``/tf``)."""
        ch = self.file.channels.get(codec.topic_of(name)) or self.file.channels.get(name)
        if ch is None:
            raise ReplayError(f"{self.path}: no signal '{name}' in the log; recorded: "
                              f"{', '.join(sorted(self.signals))}")
        return ch

    def __contains__(self, name: str) -> bool:
        return codec.topic_of(name) in self.file.channels

    def match(self, patterns: list[str], fixed_only: bool = False) -> list[str]:
        """Signal names matching globs or comma-separated lists; unknown names raise.

        With ``fixed_only``, globs skip variable-shape signals (particles, lifting lines) and
        an explicit variable-shape name raises.
        """
        names, missing, variable = [], [], []
        for item in patterns:
            for pat in filter(None, (p.strip() for p in item.split(","))):
                hits = [s for s in self.signals if fnmatch.fnmatchcase(s, pat)]
                if not hits:
                    missing.append(pat)
                if fixed_only:
                    var = [h for h in hits if -1 in json.loads(self.info(h).metadata["shape"])]
                    if pat in var:
                        variable.append(pat)
                    hits = [h for h in hits if h not in var]
                names += [h for h in hits if h not in names]
        problems = []
        if missing:
            problems.append(f"no recorded signal matches {', '.join(map(repr, missing))}; "
                            f"recorded: {', '.join(sorted(self.signals))}")
        if variable:
            problems.append(f"{', '.join(variable)}: variable shape, not exportable as CSV "
                            f"or PNG (use --vtk for the particle field and lifting lines)")
        if problems:
            raise ReplayError(f"{self.path}: " + "; ".join(problems))
        return names

    @staticmethod
    def rate_hz(ch: ChannelInfo) -> float:
        """Mean message rate [Hz] of a channel (0 with fewer than two messages)."""
        if ch.count < 2 or ch.start_ns is None or ch.end_ns == ch.start_ns:
            return 0.0
        return (ch.count - 1) / ((ch.end_ns - ch.start_ns) / 1e9)

    # ------------------------------------------------------------------ run info
    def _json_meta(self, name: str) -> dict:
        return {k: _maybe_json(v) for k, v in self.metadata.get(name, {}).items()}

    @property
    def summary(self) -> dict:
        """The run's ``summary.json`` (empty if the run never finished)."""
        att = self.file.attachments().get("summary.json")
        return json.loads(att[1]) if att else self._json_meta("vortexhub.summary")

    @property
    def scenario(self) -> dict:
        """The resolved scenario config."""
        text = self.metadata.get("vortexhub.scenario", {}).get("json")
        return json.loads(text) if text else {}

    @property
    def status(self) -> dict:
        """Final status: ``status``, ``reason``, ``last_tick``, ``health``, ``events``."""
        return self._json_meta("vortexhub.status")

    @property
    def run(self) -> dict:
        """Run metadata: case, dt_ns, steps, version."""
        return dict(self.metadata.get("vortexhub.run", {}))

    # ------------------------------------------------------------------ data
    def __getitem__(self, name: str) -> SignalData:
        return self.signal(name)

    def signal(self, name: str, start: float | None = None,
               end: float | None = None) -> SignalData:
        """Arrays of one signal, optionally sliced to ``start <= t <= end`` [s]."""
        ch = self.info(name)
        name = ch.metadata.get("signal", name)
        if name not in self._cache:
            if ch.metadata.get("layout") in _SPECIAL:
                self._cache[name] = self._load_special(ch)
            else:
                self._load_json_signals()
        data = self._cache[name]
        return data if start is None and end is None else data.slice(start, end)

    def _load_json_signals(self) -> None:
        if self._loaded:
            return
        chans = {c.topic: c for c in self.channels
                 if "signal" in c.metadata and c.metadata.get("layout") not in _SPECIAL}
        raw = self.file.read_json(list(chans)) if chans else {}
        for topic, ch in chans.items():
            msgs = raw.get(topic, [])
            m = ch.metadata
            shape, dtype, layout = tuple(json.loads(m["shape"])), m["dtype"], m["layout"]
            fields = m["fields"].split(",") if m.get("fields") else None
            vals = [codec.decode(layout, obj, shape, dtype, fields) for _, obj in msgs]
            self._cache[m["signal"]] = _signal(m, [t for t, _ in msgs], vals)
        self._loaded = True

    def _load_special(self, ch: ChannelInfo) -> SignalData:
        layout = ch.metadata["layout"]
        decode = {"pointcloud": codec.particles_from_cloud,
                  "scene_lines": codec.segments_from_scene}.get(layout)
        if decode is None:
            raise ReplayError(f"{ch.topic}: a viewer channel, not a bus signal")
        msgs = self.file.read_json(ch.topic).get(ch.topic, [])
        return _signal(ch.metadata, [t for t, _ in msgs], [decode(o) for _, o in msgs])

    def particles(self, t_s: float) -> tuple[float, np.ndarray]:
        """Particle rows (x, y, z, Gx, Gy, Gz, sigma) in N of the last cloud at or before
        ``t_s`` [s]; returns ``(t_cloud [s], rows)``."""
        return self._held(codec.PARTICLES, t_s)

    def lifting_lines(self, t_s: float) -> tuple[float, np.ndarray]:
        """Bound-vortex segments (n, 2, 3) in N held at ``t_s``; ``(t [s], segments)``."""
        return self._held(codec.LIFTING_LINES, t_s)

    def _held(self, name: str, t_s: float) -> tuple[float, np.ndarray]:
        sig = self.signal(name)
        if len(sig) == 0:
            raise ReplayError(f"{self.path}: '{name}' has no messages")
        i = int(np.searchsorted(sig.t_ns, round(t_s * 1e9), side="right")) - 1
        if i < 0:
            raise ReplayError(f"{name}: first recorded at {sig.t[0]:g} s, asked for {t_s:g} s")
        return float(sig.t[i]), sig.values[i]


def open(path: str | Path, validate_crcs: bool = True) -> Recording:  # noqa: A001
    """Open a run's MCAP log (complete, or cut short by a killed run).

    Parameters
    ----------
    path : str or Path
        ``run.mcap``, or the run folder holding it.
    validate_crcs : bool
        Check chunk CRCs while reading.
    """
    p = Path(path)
    if p.is_dir():
        p = p / "run.mcap"
    if not p.is_file():
        raise ReplayError(f"{p}: no such file")
    with p.open("rb") as fh:
        if fh.read(8) != _MCAP_MAGIC:
            raise ReplayError(f"{p}: not an MCAP file (bad magic bytes)")
    return Recording(p, validate_crcs=validate_crcs)


def _maybe_json(text: str) -> Any:
    try:
        return json.loads(text)
    except (ValueError, TypeError):
        return text


def _signal(meta: dict, times: list[int], vals: list[np.ndarray]) -> SignalData:
    shape, dtype = tuple(json.loads(meta["shape"])), meta["dtype"]
    t_ns = np.asarray(times, dtype=np.int64)
    if any(s < 0 for s in shape):
        values: Any = vals
    else:
        values = (np.stack(vals).astype(dtype, copy=False) if vals
                  else np.zeros((0, *shape), dtype=dtype))
    fields = meta["fields"].split(",") if meta.get("layout") == "fields" else None
    return SignalData(meta["signal"], meta.get("unit", "1"), meta.get("frame", ""), shape,
                      dtype, t_ns, values, fields)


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
    if codec.PARTICLES in rec and rec.info(codec.PARTICLES).count:
        t_p, rows = rec.particles(t_s)
        rows = np.asarray(rows, dtype=float).reshape(-1, 7)
        gamma = rows[:, 3:6]
        written.append(write_points(
            folder / f"particles_t{tag}", rows[:, :3],
            {"gamma": gamma, "gamma_norm": np.linalg.norm(gamma, axis=1), "sigma": rows[:, 6]},
            field_data={"time": t_p}))
    if codec.LIFTING_LINES in rec and rec.info(codec.LIFTING_LINES).count:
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
           console: Any = None) -> dict[str, list[Path]]:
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
    rec = open(path)
    if start is not None and end is not None and end < start:
        raise ReplayError(f"--end {end} s is before --start {start} s")
    csv_names = rec.match(csv or [], fixed_only=True)
    plot_names = rec.match(plot or [], fixed_only=True)
    if vtk:
        geo = [rec.info(n) for n in (codec.PARTICLES, codec.LIFTING_LINES) if n in rec]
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
                   out: Path | None = None, console: Any = None) -> int:
    """``vortexhub replay FILE``: :func:`export`, with errors printed; returns the exit code.

    Returns
    -------
    int
        0 when everything asked was written; 2 for a bad request (unknown signal, time
        outside the log, not an MCAP file), with the reason printed.
    """
    if console is None:
        from rich.console import Console

        console = Console()
    try:
        export(path, csv=csv, plot=plot, vtk=vtk, start=start, end=end, out=out,
               console=console)
    except ReplayError as exc:
        console.print(f"[red]replay:[/red] {exc}", highlight=False)
        return 2
    return 0
