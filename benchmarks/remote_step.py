"""Round-trip overhead of a remote participant per tick, against the same plugin in-process.

A bus of two participants, a source and a model, is stepped ``--ticks`` times (no logger, no
run folder: only the bus and the wire are timed), after a discarded warm-up run of a quarter
of the ticks (the first second of a fresh pair of Zenoh sessions is several times slower).
The model runs either in-process or in a second process behind the ``remote`` plugin
(``vortexhub.remote.serve``, Zenoh on loopback tcp/127.0.0.1). Cases:

    scalars       3 scalar inputs, 3 scalar outputs, no feedthrough (one round trip a tick:
                  the outputs of t_k+1 come back with the step of t_k)
    scalars_feed  the same with feedthrough (two round trips a tick: outputs, then step)
    array         a 10000 x 7 float64 array in and out (the particle field's layout), no
                  feedthrough: 2 x 560 kB per tick

Each kind (in-process, remote, raw round trip) runs ``--repeat`` times, interleaved, and the
repetition with the lowest median is shown (the one least disturbed by other jobs on a shared
machine). Printed per case: median and mean wall time per tick in-process and remote [ms], the
added time per tick [ms] (median remote - median local) and, for the array, the payload
throughput
[MB/s] (bytes in + out per tick over the added time), and the median of a raw Zenoh
request/reply of the same size between the same two processes (what the protocol adds on top
of the transport is the difference), and the CPU time per tick of the bus's process, local
and remote (every thread; less dependent on the machine's load than the wall times).
Target (issue 15): <= 1 ms added per tick for scalars. The wall times depend on the load of
the machine (/proc/loadavg is printed).

Run::

    python benchmarks/remote_step.py                 # all cases, 2000 ticks (200 for array)
    python benchmarks/remote_step.py --case scalars --ticks 5000
"""

from __future__ import annotations

import argparse
import os
import platform
import signal
import socket
import statistics
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np

from vortexhub.core.bus import Bus, Plugin, PluginSpec, Signal

N_ROWS = 10_000
CASES = ("scalars", "scalars_feed", "array")


def signals(case: str, side: str) -> list[Signal]:
    if case == "array":
        return [Signal(f"bench/{side}", "1", (N_ROWS, 7))]
    return [Signal(f"bench/{side}{i}") for i in range(3)]


class Source(Plugin):
    """Publishes the model's inputs (constant values)."""

    case = "scalars"

    def spec(self):
        return PluginSpec(outputs=signals(self.case, "in"), feedthrough=False)

    def get_outputs(self):
        if self.case == "array":
            return {"bench/in": np.ones((N_ROWS, 7))}
        return {f"bench/in{i}": float(i) for i in range(3)}


class Model(Plugin):
    """out = in + 1 (every element), with or without feedthrough."""

    case = "scalars"

    def spec(self):
        return PluginSpec(inputs=signals(self.case, "in"), outputs=signals(self.case, "out"),
                          feedthrough=self.case == "scalars_feed")

    def set_inputs(self, inputs):
        self.inputs = inputs

    def get_outputs(self):
        return {k.replace("/in", "/out"): np.asarray(v) + 1.0 for k, v in self.inputs.items()}


def peer_main(case: str, port: int) -> None:
    """The peer process: serve Model(case) (and a raw echo, bench/echo) until SIGTERM."""
    from vortexhub.adapters.zenoh import SessionConfig
    from vortexhub.remote import PeerServer

    Model.case = case
    server = PeerServer(Model("model"), f"bench/{case}",
                        SessionConfig(listen=[f"tcp/127.0.0.1:{port}"])).start()
    server._session.serve("bench/echo", lambda data: data)
    print("ready", flush=True)
    server.serve_forever()


def time_raw(plugin, n: int, size: int) -> list[float]:
    """Raw Zenoh request/reply of ``size`` bytes to the peer's echo [s each], same session."""
    plugin._connect()
    payload = b"x" * size
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        plugin._session.call("bench/echo", payload, 5.0)
        times.append(time.perf_counter() - t0)
    plugin._close()
    return times


def time_bus(plugins: list[Plugin], ticks: int) -> tuple[list[float], float]:
    """Wall time of each bus.step() [s] (the first 10 ticks are warm-up, not returned) and
    this process's CPU time per timed tick [s] (every thread, Zenoh's too)."""
    bus = Bus(plugins, 1_000_000, ticks + 10)
    bus.build()
    bus.start()
    times = []
    for k in range(ticks + 10):
        if k == 10:
            cpu0 = time.process_time()
        t0 = time.perf_counter()
        bus.step()
        if k >= 10:
            times.append(time.perf_counter() - t0)
    cpu = (time.process_time() - cpu0) / ticks
    report = bus.close(time.perf_counter())
    if report.status.name == "FAILED":
        raise RuntimeError(f"benchmark bus failed: {report.reason}")
    return times, cpu


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def best(runs: list) -> tuple:
    """The repetition with the lowest median (the least disturbed by other jobs)."""
    return min(runs, key=lambda r: statistics.median(r[0]))


def run_case(case: str, ticks: int, repeat: int) -> dict:
    Source.case = Model.case = case
    port = free_port()
    proc = subprocess.Popen([sys.executable, str(Path(__file__).resolve()), "--peer", case,
                             "--port", str(port)], stdout=subprocess.PIPE, text=True)
    try:
        line: list[str] = []
        t = threading.Thread(target=lambda: line.append(proc.stdout.readline()), daemon=True)
        t.start()
        t.join(60)
        if not line:
            raise RuntimeError("peer did not start")
        from vortexhub.plugins.remote.plugin import RemotePlugin

        def remote_plugin() -> RemotePlugin:
            return RemotePlugin("model", {"key": f"bench/{case}",
                                          "connect": [f"tcp/127.0.0.1:{port}"]})

        # warm-up runs (discarded): the first second of a fresh pair of sessions is slower
        time_bus([Source("src"), Model("model")], max(ticks // 4, 100))
        time_bus([Source("src"), remote_plugin()], max(ticks // 4, 100))
        locals_, remotes, raws = [], [], []
        size = 150 if case != "array" else 560_200
        for _ in range(repeat):  # interleaved, so that each kind sees the same load
            locals_.append(time_bus([Source("src"), Model("model")], ticks))
            remotes.append(time_bus([Source("src"), remote_plugin()], ticks))
            raws.append((time_raw(RemotePlugin("echo", {"key": f"bench/{case}", "connect": [
                f"tcp/127.0.0.1:{port}"]}), ticks, size), 0.0))
    finally:
        os.kill(proc.pid, signal.SIGTERM)
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            os.kill(proc.pid, signal.SIGKILL)
            proc.wait(10)
    (local, cpu_local), (remote, cpu_remote), (raw, _) = best(locals_), best(remotes), best(raws)
    cpu = {"local": cpu_local, "remote": cpu_remote}
    ms = 1e3
    out = {"case": case, "ticks": ticks,
           "local_median_ms": ms * statistics.median(local),
           "local_mean_ms": ms * statistics.fmean(local),
           "remote_median_ms": ms * statistics.median(remote),
           "remote_mean_ms": ms * statistics.fmean(remote)}
    out["added_ms"] = out["remote_median_ms"] - out["local_median_ms"]
    out["raw_rtt_median_ms"] = ms * statistics.median(raw)
    out["bus_cpu_local_ms"], out["bus_cpu_remote_ms"] = ms * cpu["local"], ms * cpu["remote"]
    if case == "array":
        nbytes = 2 * N_ROWS * 7 * 8
        out["MB_per_s"] = nbytes / 1e6 / (out["added_ms"] / 1e3)
    return out


def cpu_name() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", choices=CASES, action="append")
    ap.add_argument("--ticks", type=int, default=2000)
    ap.add_argument("--repeat", type=int, default=3, help="repetitions; the best is shown")
    ap.add_argument("--peer", choices=CASES, help=argparse.SUPPRESS)
    ap.add_argument("--port", type=int, help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.peer:
        peer_main(a.peer, a.port)
        return
    print(f"CPU: {cpu_name()} ({os.cpu_count()} cores); "
          f"load {Path('/proc/loadavg').read_text().split()[:3]}")
    for case in a.case or CASES:
        r = run_case(case, a.ticks if case != "array" else max(a.ticks // 10, 20), a.repeat)
        extra = f", {r['MB_per_s']:.0f} MB/s" if "MB_per_s" in r else ""
        print(f"{case:13s} {r['ticks']:5d} ticks: local {r['local_median_ms']:.3f} ms "
              f"(mean {r['local_mean_ms']:.3f}), remote {r['remote_median_ms']:.3f} ms "
              f"(mean {r['remote_mean_ms']:.3f}) -> added {r['added_ms']:.3f} ms/tick{extra}; "
              f"raw Zenoh round trip {r['raw_rtt_median_ms']:.3f} ms; bus-side CPU "
              f"{r['bus_cpu_local_ms']:.3f} -> {r['bus_cpu_remote_ms']:.3f} ms/tick",
              flush=True)


if __name__ == "__main__":
    main()
