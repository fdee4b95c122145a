"""``vortexhub replay FILE --serve``: stream a recorded run over the Foxglove WebSocket protocol.

Every channel of the log is advertised with its own schema and message encoding, and the
messages are sent in log-time order, stamped with their log times (the simulation clock),
paced at ``speed`` times real time (0: as fast as possible), so a Foxglove-family viewer shows
a finished run as the ``live`` observer (``vortexhub.plugins.mcap.live``) showed it while it
ran. The server is the ``foxglove-sdk`` package's, bound to 127.0.0.1 unless ``host`` says
otherwise; it stops when the log has been sent.
"""

from __future__ import annotations

import threading
import time
from pathlib import Path
from typing import Any

__all__ = ["serve_recording"]


def serve_recording(path: str | Path, host: str = "127.0.0.1", port: int = 8765,
                    speed: float = 1.0, wait_for_client: float = 0.0, linger: float = 1.0,
                    console: Any = None) -> int:
    """Serve ``path`` (a ``run.mcap``) once; returns the exit code (0, or 2 for a bad file).

    Parameters
    ----------
    host, port : str, int
        Interface and TCP port (0: any free one; the address is printed).
    speed : float
        Playback speed [1] (simulated seconds per wall second; 0: no pacing).
    wait_for_client : float
        [s] wait until a client subscribes before sending (then send anyway).
    linger : float
        [s] keep the server up after the last message, so that clients receive the tail.
    """
    import foxglove
    from foxglove.websocket import ServerListener

    from vortexhub.adapters.mcap_recording import ReplayError
    from vortexhub.adapters.mcap_recording import open as open_recording

    if console is None:
        from rich.console import Console

        console = Console()
    try:
        rec = open_recording(path)
    except ReplayError as exc:
        console.print(f"[red]replay:[/red] {exc}", highlight=False)
        return 2
    subscribed = threading.Event()

    class Listener(ServerListener):
        def on_subscribe(self, client, channel) -> None:  # noqa: ARG002 - the SDK's signature
            subscribed.set()

    ctx = foxglove.Context()
    times = [c.start_ns for c in rec.channels if c.start_ns is not None]
    ends = [c.end_ns for c in rec.channels if c.end_ns is not None]
    server = foxglove.start_server(name=f"vortexhub replay {Path(path).name}", host=host,
                                   port=port, context=ctx, server_listener=Listener(),
                                   capabilities=[foxglove.Capability.Time],
                                   message_backlog_size=1 << 16)
    try:
        channels = {
            c.topic: foxglove.Channel(
                c.topic, context=ctx, message_encoding=c.message_encoding,
                metadata=dict(c.metadata),
                schema=foxglove.Schema(name=c.schema_name, encoding=c.schema_encoding,
                                       data=c.schema_data))
            for c in rec.channels}
        console.print(f"serving {rec.path} on ws://{host}:{server.port} "
                      f"({len(channels)} channels, {min(times, default=0) / 1e9:g} .. "
                      f"{max(ends, default=0) / 1e9:g} s)", highlight=False)
        if wait_for_client > 0:
            subscribed.wait(wait_for_client)
        wall0, t0 = time.monotonic(), min(times, default=0)
        for topic, t_ns, data in rec.file.messages():
            if speed > 0:
                ahead = wall0 + (t_ns - t0) / 1e9 / speed - time.monotonic()
                if ahead > 0:
                    time.sleep(ahead)
            channels[topic].log(bytes(data), log_time=t_ns)
            server.broadcast_time(t_ns)
        time.sleep(linger)
    finally:
        server.stop()
    return 0
