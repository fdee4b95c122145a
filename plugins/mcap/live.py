"""The ``live`` observer: the run served live over the Foxglove WebSocket protocol.

A Foxglove-family viewer (Foxglove, Lichtblick) connects to ``ws://127.0.0.1:8765`` and sees
the same channels as in ``run.mcap`` (the same JSON messages and schemas: every signal,
``/tf``, ``/aero/particles``, ``/aero/lifting_lines_N``; ``vortexhub.adapters.mcap_codec``),
stamped with the simulation time, while the run goes. The server is the ``foxglove-sdk``
package's (imported at setup only); it binds to the loopback interface unless ``host`` says
otherwise, and stops at finalize.

```yaml
plugins:
  live:
    use: vortexhub.plugins.mcap.live:LiveView
    enabled: false                 # --set plugins.live.enabled=true to watch a run
    config: {host: 127.0.0.1, port: 8765, wait_for_client: 0.0, pace: 0.0}
```

``wait_for_client`` [s] holds the first tick until a client subscribes (or the time is up, then
the run goes on unwatched); ``pace`` >= 0 slows the run to at most ``pace`` times real time
(0: as fast as it computes).
"""

from __future__ import annotations

import json
import threading
import time
from typing import Any

import numpy as np
from pydantic import Field

from vortexhub.adapters import mcap_codec as codec
from vortexhub.core.bus.plugin import Observer, PluginSpec, Role, SetupContext, Snapshot
from vortexhub.core.bus.status import Status
from vortexhub.core.config.base import StrictModel
from vortexhub.plugins.mcap.foxglove import SCHEMAS
from vortexhub.plugins.mcap.lines import VehicleLines
from vortexhub.plugins.mcap.pose import PoseSource

__all__ = ["LiveConfig", "LiveView"]


class LiveConfig(StrictModel):
    """``config:`` of the ``live`` observer (see the module docstring)."""

    host: str = Field("127.0.0.1", description="interface to bind (loopback by default)")
    port: int = Field(8765, ge=0, le=65535, description="TCP port (0: any free one)")
    wait_for_client: float = Field(0.0, ge=0, le=600,
                                   description="[s] hold tick 0 until a client subscribes")
    pace: float = Field(0.0, ge=0, description="at most this many times real time (0: off)")


class LiveView(Observer):
    """Serve every signal, the vehicle and the particle field live to Foxglove viewers."""

    Config = LiveConfig

    def __init__(self, name: str = "live", config: Any = None):
        super().__init__(name, config)
        self.server = None
        self.port: int | None = None
        self._subscribed = threading.Event()

    def spec(self) -> PluginSpec:
        return PluginSpec(role=Role.OBSERVER, observe_all=True,
                          doc="live view over the Foxglove WebSocket protocol (foxglove-sdk)")

    def setup(self, ctx: SetupContext) -> None:
        import foxglove

        cfg = self.config
        self._ctx = foxglove.Context()
        try:
            self.server = foxglove.start_server(name=f"vortexhub {ctx.case}", host=cfg.host,
                                                port=cfg.port, context=self._ctx,
                                                capabilities=[foxglove.Capability.Time],
                                                server_listener=_listener(self._subscribed))
        except RuntimeError as exc:
            raise ValueError(f"plugin '{self.name}' (live): cannot serve on {cfg.host}:"
                             f"{cfg.port} ({exc}); give another config.port (0: any free "
                             "one)") from None
        self.port = self.server.port
        ctx.log.info("live view: ws://%s:%d (Foxglove: open connection)", cfg.host, self.port)
        status_names = {int(s): s.name for s in Status}
        self._signals = []
        for sig in ctx.signals.values():
            if np.dtype(sig.dtype).kind not in "biuf":
                continue
            if sig.name == codec.PARTICLES:
                name, schema, kind = "foxglove.PointCloud", SCHEMAS["foxglove.PointCloud"], "p"
            elif sig.name == codec.LIFTING_LINES:
                name, schema, kind = "foxglove.SceneUpdate", SCHEMAS["foxglove.SceneUpdate"], "l"
            else:
                name = codec.schema_name(sig.name, sig.shape, sig.frame, sig.dtype)
                schema = codec.json_schema(sig.name, sig.shape, sig.frame, sig.dtype)
                kind = "j"
            ch = self._channel(codec.topic_of(sig.name), name, schema)
            enc = (codec.make_serializer(sig.name, sig.shape, sig.dtype, sig.frame,
                                         status_names) if kind == "j" else None)
            self._signals.append((sig.name, ch, kind, enc))
        self._pose = PoseSource(ctx.signals)
        self._tf = (self._channel("/tf", "foxglove.FrameTransform",
                                  SCHEMAS["foxglove.FrameTransform"])
                    if self._pose.available else None)
        self._lines = VehicleLines() if self._pose.available else None
        self._last_lines = None
        self._wall0 = None

    def _channel(self, topic: str, schema_name: str, schema: dict):
        import foxglove

        return foxglove.Channel(topic, context=self._ctx, message_encoding="json",
                                schema=foxglove.Schema(name=schema_name, encoding="jsonschema",
                                                       data=json.dumps(schema).encode()))

    def initialize(self, t_ns: int) -> None:
        if self.config.wait_for_client > 0:
            self._subscribed.wait(self.config.wait_for_client)

    def observe(self, snap: Snapshot) -> None:
        t, values = snap.t_ns, snap.values
        if self.config.pace > 0:
            if self._wall0 is None:
                self._wall0 = time.monotonic() - t / 1e9 / self.config.pace
            ahead = self._wall0 + t / 1e9 / self.config.pace - time.monotonic()
            if ahead > 0:
                time.sleep(min(ahead, 1.0))
        pose = self._pose.pose(values, t) if self._tf is not None else None
        for name, ch, kind, enc in self._signals:
            v = values.get(name)
            if v is None:
                continue
            if kind == "j":
                ch.log(enc(v), log_time=t)
            elif kind == "p":
                ch.log(json.dumps(codec.point_cloud(t, v)).encode(), log_time=t)
            elif pose is not None:  # lines: in the vehicle frame, only when they move
                msg = self._lines.update(t, v, *pose)
                if msg is not None:
                    ch.log(json.dumps(msg).encode(), log_time=t)
            elif self._last_lines is None or not np.array_equal(v, self._last_lines):
                self._last_lines = np.array(v)
                ch.log(json.dumps(codec.scene_lines(t, v)).encode(), log_time=t)
        if pose is not None:
            self._tf.log(json.dumps(codec.frame_transform(t, *pose)).encode(), log_time=t)
        if self.server is not None:
            self.server.broadcast_time(t)

    def finalize(self, reason: str) -> None:
        if self.server is not None:
            self.server.stop()
            self.server = None


def _listener(event: threading.Event):
    """A foxglove-sdk ``ServerListener`` that sets ``event`` when a client subscribes."""
    from foxglove.websocket import ServerListener

    class Listener(ServerListener):
        def on_subscribe(self, client, channel) -> None:  # noqa: ARG002 - the SDK's signature
            event.set()

    return Listener()
