"""Read a run's MCAP log back: numpy arrays per signal, the summary, status and metadata.

>>> from vortexhub.adapters.mcap_recording import open as open_recording
>>> rec = open_recording("runs/swept_wing-20261213T102200Z/run.mcap")  # doctest: +SKIP
>>> cl = rec["aero/CL"]                       # SignalData: cl.t [s], cl.values, cl.unit
>>> rec.summary["CL"], rec.status["status"]   # doctest: +SKIP

Values come back exactly as they were on the bus (frame N/B, SI units, the signal's dtype and
shape); the particle field and the lifting lines are converted back from the viewer frame to N
(lines logged in the vehicle frame are placed with the ``/tf`` pose: to round-off, ~1e-16 of
the coordinates' magnitude).
A file cut short (a killed run) is read up to its last complete chunk (``rec.complete`` is
False and ``rec.recovery_error`` says where it stopped). Reads files through
``vortexhub.adapters.mcap`` and decodes messages with ``vortexhub.adapters.mcap_codec``; it
knows nothing of the bus. ``vortexhub.replay`` (the ``vortexhub replay`` command) and the
``replay`` plugin read through it.
"""

from __future__ import annotations

import fnmatch
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from vortexhub.adapters import mcap_codec as codec
from vortexhub.adapters.mcap import ChannelInfo, McapFile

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
        self._lines_F: tuple[np.ndarray, list[np.ndarray]] | None = None
        self._tf: tuple[np.ndarray, list] | None = None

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
        if layout == "scene_lines" and ch.metadata.get("lines_frame") == codec.VEHICLE_FRAME:
            return self._vehicle_lines(ch)
        decode = {"pointcloud": codec.particles_from_cloud,
                  "scene_lines": codec.segments_from_scene}.get(layout)
        if decode is None:
            raise ReplayError(f"{ch.topic}: a viewer channel, not a bus signal")
        msgs = self.file.read_json(ch.topic).get(ch.topic, [])
        return _signal(ch.metadata, [t for t, _ in msgs], [decode(o) for _, o in msgs])

    def _vehicle_lines(self, ch: ChannelInfo) -> SignalData:
        """Lifting lines logged in the vehicle frame: each message's entities put back
        together (rows from their metadata) and placed in N with the ``/tf`` pose held then."""
        current: dict[str, tuple[int, np.ndarray, np.ndarray]] = {}
        times, sets = [], []
        for t, msg in self.file.read_json(ch.topic).get(ch.topic, []):
            deleted, parts = codec.vehicle_lines_parts(msg)
            for d in deleted:
                current.pop(d, None)
            current.update(parts)
            n = max((p[0] for p in parts.values()), default=len(sets[-1]) if sets else 0)
            full = np.full((n, 2, 3), np.nan)
            for m, rows, seg in current.values():
                if m == n:
                    full[rows] = seg
            times.append(t)
            sets.append(full)
        self._lines_F = (np.asarray(times, dtype=np.int64), sets)
        return _signal(ch.metadata, times, [self._place(t, F) for t, F in zip(times, sets,
                                                                                 strict=True)])

    def _place(self, t_ns: int, seg_F: np.ndarray) -> np.ndarray:
        """Segments in the vehicle frame to N with the ``/tf`` pose held at ``t_ns``."""
        if self._tf is None:
            tf = self.file.read_json("/tf").get("/tf", [])
            self._tf = (np.asarray([t for t, _ in tf], dtype=np.int64),
                        [codec.pose_from_transform(m) for _, m in tf])
        i = int(np.searchsorted(self._tf[0], t_ns, side="right")) - 1
        if i < 0:
            raise ReplayError(f"{self.path}: no /tf at or before {t_ns / 1e9:g} s to place the "
                              "lifting lines (logged in the vehicle frame)")
        return codec.from_vehicle(seg_F, *self._tf[1][i])

    def particles(self, t_s: float) -> tuple[float, np.ndarray]:
        """Particle rows (x, y, z, Gx, Gy, Gz, sigma) in N of the last cloud at or before
        ``t_s`` [s]; returns ``(t_cloud [s], rows)``."""
        return self._held(codec.PARTICLES, t_s)

    def lifting_lines(self, t_s: float) -> tuple[float, np.ndarray]:
        """Bound-vortex segments (n, 2, 3) in N held at ``t_s``; ``(t [s], segments)``.

        Lines logged in the vehicle frame move with the vehicle: the geometry held at ``t_s``
        is placed with the ``/tf`` pose held then, and ``t`` is that pose's time."""
        t_msg, seg = self._held(codec.LIFTING_LINES, t_s)
        if self._lines_F is None:
            return t_msg, seg
        times, sets = self._lines_F
        t_ns = round(t_s * 1e9)
        i = int(np.searchsorted(times, t_ns, side="right")) - 1
        j = int(np.searchsorted(self._tf[0], t_ns, side="right")) - 1
        return float(self._tf[0][j]) / 1e9, self._place(t_ns, sets[i])

    def _held(self, name: str, t_s: float) -> tuple[float, np.ndarray]:
        sig = self.signal(name)
        if len(sig) == 0:
            raise ReplayError(f"{self.path}: '{name}' has no messages")
        i = int(np.searchsorted(sig.t_ns, round(t_s * 1e9), side="right")) - 1
        if i < 0:
            raise ReplayError(f"{name}: first recorded at {sig.t[0]:g} s, asked for {t_s:g} s")
        return float(sig.t[i]), sig.values[i]


def open(path: str | Path, validate_crcs: bool = True,  # noqa: A001
         verify: bool = True) -> Recording:
    """Open a run's MCAP log (complete, or cut short by a killed run).

    Parameters
    ----------
    path : str or Path
        ``run.mcap``, or the run folder holding it.
    validate_crcs : bool
        Check chunk CRCs while reading.
    verify : bool
        Check the file's structure first (:func:`vortexhub.adapters.mcap_verify.verify`:
        every chunk decompressed under its declared size and CRC-checked, the message indexes
        and the summary against the chunks). The chunk size and ratio limits hold either way.

    Raises
    ------
    ReplayError
        Not a file, not MCAP, or malformed (one line saying where).
    """
    p = Path(path)
    if p.is_dir():
        p = p / "run.mcap"
    if not p.is_file():
        raise ReplayError(f"{p}: no such file")
    with p.open("rb") as fh:
        if fh.read(8) != _MCAP_MAGIC:
            raise ReplayError(f"{p}: not an MCAP file (bad magic bytes)")
    from vortexhub.adapters.mcap_verify import McapCorrupt
    from vortexhub.adapters.mcap_verify import verify as check

    try:
        check(p, deep=verify)
    except McapCorrupt as exc:
        raise ReplayError(f"malformed MCAP file: {exc}") from None
    return Recording(p, validate_crcs=validate_crcs and verify)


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
