"""The ``mcap`` observer: every bus signal, the particle field and the vehicle in one MCAP file.

What is written (layouts and the viewer frame: ``vortexhub.adapters.mcap_codec``; channels and
metadata: ``docs/mcap.md``):

- one JSON channel per signal (topic ``/<signal>``; unit, frame, shape, dtype, layout in the
  channel metadata), log and publish times = simulation time [ns];
- ``/bus/health/<plugin>`` every tick, and again at the failing tick if a plugin fails;
- ``/aero/particles`` as ``foxglove.PointCloud`` each time its producer publishes a new field
  (the engine does every ``engine.particles_every`` ticks; a tick whose cloud equals the last
  one logged writes nothing), optionally thinned by an ``every`` glob;
- ``/aero/lifting_lines_N`` as ``foxglove.SceneUpdate``: where there is a ``/tf``, in the
  vehicle frame, frame-locked, the static geometry once and the parts that move in that frame
  (rotor blades) at the ``geometry_every`` ticks where they moved (``lines.py``); without a
  pose, in ``world`` when the segments changed (the entity's lifetime 0 keeps it shown);
  ``/tf`` (world -> vehicle) as ``foxglove.FrameTransform`` every
  ``geometry_every`` ticks, in the z-up viewer frame, from the pose the engine flew
  (``aero/position_N``, ``aero/q_NB``), else the driver's ``vehicle/*`` (``pose.py``);
- metadata ``vortexhub.run`` (clock, case) and ``vortexhub.scenario`` (the resolved config from
  the ``run/config`` resource, also the attachment ``scenario.json``) at setup, so that a killed
  run's log has them; at finalize, from the summary the runner hands over through
  :meth:`McapLogger.on_summary`, ``vortexhub.summary`` (+
  ``summary.json``); and ``vortexhub.status`` (final statuses, reason, health transitions with
  their ticks).

Failure policy: ``finalize`` always closes the file with its summary section, whatever the
run's outcome; chunks of ``chunk_size`` bytes (and every ``flush_every`` ticks, if set, and at
the first tick ``flush_s`` seconds of wall time after the last chunk) go to the OS as soon as
they are complete, so a killed process leaves every complete chunk readable: at most
``flush_s`` of wall time (or ``flush_every`` ticks) is lost to a crash, whatever the rate.
"""

from __future__ import annotations

import fnmatch
import json
import logging
import time
from collections.abc import Mapping
from dataclasses import dataclass
from datetime import UTC, datetime
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field, model_validator

from vortexhub.adapters import mcap_codec as codec
from vortexhub.core.bus.plugin import Observer, PluginSpec, Role, SetupContext, Snapshot
from vortexhub.core.bus.signal import Signal
from vortexhub.core.bus.status import Status
from vortexhub.core.config.base import StrictModel
from vortexhub.core.config.paths import RunPath, resolve_in_run
from vortexhub.core.signals import RUN_CONFIG
from vortexhub.plugins.mcap.foxglove import SCHEMAS
from vortexhub.plugins.mcap.guard import DataGuard
from vortexhub.plugins.mcap.lines import VehicleLines
from vortexhub.plugins.mcap.pose import PoseSource

TF_TOPIC = "/tf"


class McapLogConfig(StrictModel):
    """``plugins.log.config``: what the logger writes and how often.

    Patterns are shell globs on signal names (``aero/*``, ``*/cl_span``); ``*`` spans slashes.
    The particle field is logged whenever its producer publishes a new one (its rate is the
    engine's ``engine.particles_every``); an ``every`` glob that matches ``aero/particles``
    thins that further (a cloud only at ticks that are multiples of it).
    """

    file: RunPath = Field("run.mcap", description="file name, relative to the run folder "
                          "(inside it: no '..', not absolute; never an existing file)")
    include: list[str] = Field(default_factory=lambda: ["*"],
                               description="signals to log (globs)")
    exclude: list[str] = Field(default_factory=list,
                               description="signals not to log (globs, applied after include)")
    every: dict[str, Annotated[int, Field(ge=1)]] = Field(default_factory=dict,
                                  description="glob -> log every N ticks (first match wins)")
    geometry_every: int = Field(1, ge=1, description="ticks between /tf and lifting lines")
    transforms: bool = Field(True, description="write /tf from the engine's flown pose "
                             "(aero/position_N, q_NB), else vehicle/position_N, q_NB")
    compression: Literal["zstd", "lz4", "none"] = "zstd"
    chunk_size: int = Field(64 * 1024, ge=1024, description="uncompressed chunk size [bytes]")
    flush_every: int = Field(0, ge=0, description="also close a chunk every N ticks (0: off)")
    flush_s: float = Field(5.0, ge=0.0, le=3600.0, description="also close a chunk at the first "
                           "tick this long [s of wall time] after the last flush (0: off)")

    @model_validator(mode="before")
    @classmethod
    def _no_particles_every(cls, data: Any) -> Any:
        if isinstance(data, dict) and "particles_every" in data:
            raise ValueError("particles_every is not a logger setting: the logger records each "
                             "particle field the engine publishes, at engine.particles_every; "
                             "to thin the log only, give every: {aero/particles: N}")
        return data


@dataclass
class _Channel:
    name: str
    cid: int
    every: int
    kind: str  # json | health | particles | lines
    encode: Any = None


class McapLogger(Observer):
    """Log every bus signal, the particle field and the vehicle to ``run.mcap``."""

    Config = McapLogConfig

    def __init__(self, name: str = "log", config: Any = None):
        super().__init__(name, config)
        self.path: Path | None = None
        self._w = None
        self._channels: list[_Channel] = []
        self._tf_cid: int | None = None
        self._pose: PoseSource | None = None
        self._summary: dict | None = None
        self._last_tick: int | None = None
        self._last_t_ns = 0
        self._health: dict[str, int] = {}
        self._events: list[dict] = []
        self._ticks_seen = 0
        self._last_cloud: np.ndarray | None = None
        self._last_lines: np.ndarray | None = None
        self._vlines: VehicleLines | None = None
        self._scenario_written = False
        self._guard = DataGuard(logging.getLogger(f"vortexhub.{name}"))
        self._flushed = time.monotonic()

    def spec(self) -> PluginSpec:
        return PluginSpec(role=Role.OBSERVER, observe_all=True,
                          requires=[RUN_CONFIG.with_optional(True)],
                          doc="MCAP log of every signal, the particle field and the vehicle")

    # ------------------------------------------------------------------ setup
    def setup(self, ctx: SetupContext) -> None:
        from vortexhub.adapters.mcap import McapWriter

        cfg = self.config
        if ctx.run_dir is None:
            raise ValueError(f"plugin '{self.name}' (mcap): no run folder to write "
                             f"'{cfg.file}' into")
        path = resolve_in_run(ctx.run_dir, cfg.file)
        path.parent.mkdir(parents=True, exist_ok=True)
        self.path = path
        try:
            self._w = McapWriter(path, chunk_size=cfg.chunk_size, compression=cfg.compression,
                                 exclusive=True)
        except FileExistsError:
            raise ValueError(f"plugin '{self.name}' (mcap): {path} exists already; the logger "
                             "never overwrites a file (give another config.file, or a fresh "
                             "run folder)") from None
        self._write_run_metadata(ctx)
        used: set[str] = set()
        self._pose = PoseSource(ctx.signals)
        if cfg.transforms and self._pose.available:  # lines in the vehicle frame, moved by /tf
            self._vlines = VehicleLines()
        for sig in ctx.signals.values():
            if not self._selected(sig.name, used):
                continue
            self._add_signal_channel(sig, ctx)
        if self._vlines is not None:
            sid = self._w.add_schema("foxglove.FrameTransform", SCHEMAS["foxglove.FrameTransform"])
            self._tf_cid = self._w.add_channel(TF_TOPIC, sid, {
                "layout": "frame_transform", "derived_from": self._pose.origin,
                "view_frame": codec.VIEW_FRAME_DOC,
                "child_frame": "vehicle: FLU, x_F = x_B, y_F = -y_B, z_F = -z_B",
                "every": str(cfg.geometry_every)})
        for pattern in [*cfg.include, *cfg.exclude, *cfg.every]:
            if pattern not in used:
                ctx.log.warning("mcap logger: pattern '%s' matches no signal", pattern)

    def _selected(self, name: str, used: set[str]) -> bool:
        cfg = self.config
        inc = [p for p in cfg.include if fnmatch.fnmatchcase(name, p)]
        exc = [p for p in cfg.exclude if fnmatch.fnmatchcase(name, p)]
        used.update(inc, exc)
        for p in cfg.every:
            if fnmatch.fnmatchcase(name, p):
                used.add(p)
        return bool(inc) and not exc

    def _every(self, name: str) -> int:
        for pattern, n in self.config.every.items():
            if fnmatch.fnmatchcase(name, pattern):
                return int(n)
        if name == codec.PARTICLES:
            return 1  # each new field (see observe)
        if name == codec.LIFTING_LINES:
            return self.config.geometry_every
        return 1

    def _add_signal_channel(self, sig: Signal, ctx: SetupContext) -> None:
        kind_of_dtype = np.dtype(sig.dtype).kind
        if kind_of_dtype not in "biuf":
            ctx.log.warning("mcap logger: signal '%s' has dtype %s, not logged", sig.name,
                            sig.dtype)
            return
        meta = {"signal": sig.name, "unit": sig.unit, "frame": sig.frame or "",
                "shape": json.dumps(list(sig.shape)), "dtype": sig.dtype, "doc": sig.doc,
                "every": str(self._every(sig.name)), "dt_ns": str(ctx.dt_ns)}
        topic = codec.topic_of(sig.name)
        if sig.name == codec.PARTICLES:
            sid = self._w.add_schema("foxglove.PointCloud", SCHEMAS["foxglove.PointCloud"])
            meta.update(layout="pointcloud", view_frame=codec.VIEW_FRAME_DOC,
                        columns="x,y,z,gamma_x,gamma_y,gamma_z,sigma",
                        fields=",".join(codec.PARTICLE_FIELDS))
            kind = "particles"
        elif sig.name == codec.LIFTING_LINES:
            sid = self._w.add_schema("foxglove.SceneUpdate", SCHEMAS["foxglove.SceneUpdate"])
            meta.update(layout="scene_lines", view_frame=codec.VIEW_FRAME_DOC,
                        lines_frame=codec.VIEW_FRAME if self._vlines is None
                        else codec.VEHICLE_FRAME)
            kind = "lines"
        else:
            layout = codec.layout_of(sig.name, sig.shape, sig.frame)
            sid = self._w.add_schema(
                codec.schema_name(sig.name, sig.shape, sig.frame, sig.dtype),
                codec.json_schema(sig.name, sig.shape, sig.frame, sig.dtype))
            meta["layout"] = layout
            if layout == "fields":
                meta["fields"] = ",".join(codec.field_names(sig.name, sig.shape, sig.frame))
            kind = "health" if layout == "health" else "json"
        cid = self._w.add_channel(topic, sid, meta)
        status_names = {int(s): s.name for s in Status}
        self._channels.append(_Channel(sig.name, cid, self._every(sig.name), kind,
                                       codec.make_serializer(sig.name, sig.shape, sig.dtype,
                                                             sig.frame, status_names)))

    def _write_run_metadata(self, ctx: SetupContext) -> None:
        self._w.add_metadata("vortexhub.run", {
            "case": ctx.case, "dt_ns": str(ctx.dt_ns), "steps": str(ctx.steps),
            "vortexhub_version": _version(), "time": "simulation clock [ns] from t = 0",
            "started_utc": datetime.now(UTC).isoformat(timespec="seconds"),
            "view_frame": codec.VIEW_FRAME_DOC})
        if RUN_CONFIG.name in ctx.resources:  # at setup, so that a killed run's log has it
            self._write_scenario(ctx.resources[RUN_CONFIG.name])

    def _write_scenario(self, config: Mapping[str, Any]) -> None:
        """``vortexhub.scenario`` metadata and the ``scenario.json`` attachment (once)."""
        if self._scenario_written:
            return
        scenario = json.dumps(config, default=str, indent=1)
        self._w.add_metadata("vortexhub.scenario", {"json": scenario})
        self._w.add_attachment("scenario.json", scenario.encode())
        self._scenario_written = True

    # ------------------------------------------------------------------ per tick
    def observe(self, snap: Snapshot) -> None:
        w, k, t = self._w, snap.tick, snap.t_ns
        repeat = k == self._last_tick  # the bus re-observes a failing tick: health only
        values = snap.values
        for ch in self._channels:
            if (repeat and ch.kind != "health") or k % ch.every:
                continue
            v = values.get(ch.name)
            if v is None:
                continue
            try:
                self._write_channel(ch, k, t, v, values)
            except OSError:
                raise  # the file cannot be written: not data (the bus fails the run)
            except Exception as exc:  # noqa: BLE001 - bad data never disables the logger
                self._guard.failed(ch.name, k, exc)
        if self._tf_cid is not None and not repeat and k % self.config.geometry_every == 0:
            pose = self._guard.finite_pose(self._pose.origin, k, self._pose.pose(values, t))
            if pose is not None:
                w.write_json(self._tf_cid, t, codec.frame_transform(t, *pose))
        for plugin, st in snap.health.items():
            st = int(st)
            if self._health.get(plugin, 0) != st:
                self._events.append({"plugin": plugin, "status": Status(st).name, "tick": k,
                                     "t_s": t / 1e9})
            self._health[plugin] = st
        self._last_tick, self._last_t_ns = k, t
        if not repeat:
            self._ticks_seen += 1
            now = time.monotonic()
            if (self.config.flush_every and self._ticks_seen % self.config.flush_every == 0) \
                    or (self.config.flush_s and now - self._flushed >= self.config.flush_s):
                w.flush()
                self._flushed = now

    def _write_channel(self, ch: _Channel, k: int, t: int, v: np.ndarray,
                       values: Mapping[str, np.ndarray]) -> None:
        """One channel's message at tick ``k`` (viewer messages without non-finite parts)."""
        w = self._w
        if ch.kind == "particles":
            v = self._guard.finite_rows(ch.name, k, v, 7)
            if _same(v, self._last_cloud):
                return  # the field the engine holds between publications
            self._last_cloud = v
            w.write_json(ch.cid, t, codec.point_cloud(t, v))
        elif ch.kind == "lines" and self._vlines is not None:
            if k % self.config.geometry_every:
                return  # placed by /tf: only at ticks that write one
            v = self._guard.finite_rows(ch.name, k, v, 6)
            pose = self._guard.finite_pose(self._pose.origin, k, self._pose.pose(values, t))
            msg = None if pose is None else self._vlines.update(t, v, *pose)
            if msg is not None:  # static geometry once, the moving parts when they move
                w.write_json(ch.cid, t, msg)
        elif ch.kind == "lines":
            v = self._guard.finite_rows(ch.name, k, v, 6)
            if _same(v, self._last_lines):
                return  # latched: the viewer keeps the entity (lifetime 0) until it moves
            self._last_lines = v
            w.write_json(ch.cid, t, codec.scene_lines(t, v))
        else:
            w.write(ch.cid, t, ch.encode(v))

    # ------------------------------------------------------------------ end of run
    def on_summary(self, summary: Mapping[str, Any]) -> None:
        """Store the run's summary (``summary.json``) to be written at finalize.

        The whole summary becomes ``vortexhub.summary`` and ``summary.json``; its ``config``
        becomes ``vortexhub.scenario`` where no ``run/config`` resource gave it at setup.
        """
        self._summary = dict(summary)

    def finalize(self, reason: str) -> None:
        """Write the summary and final status, then close the file, whatever happened."""
        if self._w is None:
            return
        try:
            worst = max(self._health.values(), default=0)
            told = str((self._summary or {}).get("status", ""))
            if told in Status.__members__:  # the runner's verdict (e.g. FAILED if interrupted)
                worst = max(worst, int(Status[told]))
            if reason.startswith("failed") or reason == "interrupted":
                worst = max(worst, int(Status.FAILED))
            self._w.add_metadata("vortexhub.status", {
                "status": Status(worst).name, "reason": reason,
                "last_tick": "" if self._last_tick is None else str(self._last_tick),
                "t_last_s": repr(self._last_t_ns / 1e9),
                "health": json.dumps({p: Status(s).name for p, s in self._health.items()}),
                "events": json.dumps(self._events),
                **{k: json.dumps(v) for k, v in self._guard.metadata().items()},
                "finalized_utc": datetime.now(UTC).isoformat(timespec="seconds")})
            if self._summary is not None and self._summary.get("config") is not None:
                self._write_scenario(self._summary["config"])
            if self._summary is not None:
                text = json.dumps(self._summary, default=str, indent=1)
                self._w.add_metadata("vortexhub.summary", {
                    str(k): json.dumps(v, default=str) for k, v in self._summary.items()})
                self._w.add_attachment("summary.json", text.encode(),
                                       log_time_ns=self._last_t_ns)
        finally:
            self._w.close()


def _same(v: np.ndarray, last: np.ndarray | None) -> bool:
    """Whether ``v`` is the value logged last: the same object, or an equal array of the same
    shape (the bus hands on copies; the comparison stops at the first difference, O(N) at
    worst, far below the cost of the step that made the value)."""
    return last is not None and (v is last or (v.shape == last.shape
                                               and np.array_equal(v, last)))


def _version() -> str:
    """The installed vortexhub's version (plugins do not import the top-level package)."""
    try:
        return version("vortexhub")
    except PackageNotFoundError:  # pragma: no cover - running from a bare checkout
        return "0.0.0"
