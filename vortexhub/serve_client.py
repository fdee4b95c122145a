"""The client of ``vortexhub serve`` (Python class and ``vortexhub client`` commands).

```python
from vortexhub.serve_client import ServiceClient

with ServiceClient(connect=["tcp/127.0.0.1:7447"]) as c:
    print(c.scenarios())                          # {name: description}
    print(c.validate(open("my.yaml").read()))     # {"valid": ..., "problems": [...]}
    run = c.start(scenario="vortex_ring", overrides=["run.steps=20"], paused=True)
    run.step(5); run.resume()
    summary = run.wait(timeout_s=600)             # the run's summary.json contents
```

``vortexhub serve`` starts the service (:mod:`vortexhub.serve`); ``vortexhub client
scenarios|validate|run|status|summary|stop`` drives it from the shell.
"""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Annotated, Any

import typer

from vortexhub.adapters.zenoh import RemoteError, SessionConfig, open_session, security_from_env
from vortexhub.adapters.zenoh_codec import decode, encode

__all__ = ["RunHandle", "ServiceClient", "ServiceReplyError", "client_app", "serve_command"]

DEFAULT = "tcp/127.0.0.1:7447"


class ServiceReplyError(RuntimeError):
    """The service refused a request; ``problems`` holds a scenario's problems, if any."""

    def __init__(self, message: str, problems: list[str] | None = None):
        super().__init__(message)
        self.problems = problems or []


class ServiceClient:
    """Requests to a ``vortexhub serve`` service.

    Parameters
    ----------
    connect : list of str
        The service's endpoint(s) (default loopback ``tcp/127.0.0.1:7447``).
    prefix : str
        The service's key prefix.
    timeout_s : float
        Deadline of each request [s] (starting a run builds its bus: allow for compilation).
    """

    def __init__(self, connect=(DEFAULT,), prefix: str = "vortexhub", timeout_s: float = 120.0):
        self.prefix, self.timeout_s = prefix, timeout_s
        self.session = open_session(SessionConfig("peer", [], list(connect),
                                                  security_from_env()))

    def request(self, op: str, **header: Any) -> dict:
        """One request; the reply's header, or :class:`ServiceReplyError`."""
        return self.raw(op, encode(header))

    def raw(self, op: str, payload: bytes) -> dict:
        """Send ``payload`` bytes as the request ``op`` (tests send malformed ones)."""
        try:
            data = self.session.call(f"{self.prefix}/service/{op}", payload, self.timeout_s)
        except RemoteError as exc:
            try:
                head = decode(exc.payload).header
            except ValueError:
                raise ServiceReplyError(exc.payload[:500].decode("utf-8", "replace")) from None
            raise ServiceReplyError(f"{head.get('error')}: {head.get('message')}",
                                    head.get("problems")) from None
        return decode(data).header

    def wait_ready(self, timeout_s: float = 30.0) -> None:
        """Wait until the service answers (it may still be starting)."""
        end = time.monotonic() + timeout_s
        while True:
            try:
                self.request("status")
                return
            except Exception:
                if time.monotonic() > end:
                    raise
                time.sleep(0.2)

    def scenarios(self) -> dict[str, str]:
        return self.request("scenarios")["scenarios"]

    def validate(self, yaml_text: str, overrides=()) -> dict:
        return self.request("validate", yaml=yaml_text, set=list(overrides))

    def start(self, yaml_text: str | None = None, scenario: str | None = None, overrides=(),
              paused: bool = False) -> RunHandle:
        head: dict[str, Any] = {"set": list(overrides), "paused": paused}
        head.update({"yaml": yaml_text} if yaml_text is not None else {"scenario": scenario})
        reply = self.request("start", **head)
        return RunHandle(self, reply["run"], reply["token"])

    def status(self, run: str | None = None) -> dict:
        return self.request("status", **({"run": run} if run else {}))

    def summary(self, run: str) -> dict:
        return self.request("summary", run=run)["summary"]

    def subscribe(self, run: str, callback) -> Any:
        """``callback(signal, value, tick, t_s)`` for every published signal of ``run``."""
        base = f"{self.prefix}/{run}/"

        def on(key: str, data: bytes) -> None:
            msg = decode(data)
            for name, value in msg.values.items():
                callback(name, value, msg.header.get("tick"), msg.header.get("t_s"))

        return self.session.subscribe(base + "**", on)

    def close(self) -> None:
        self.session.close()

    def __enter__(self) -> ServiceClient:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


class RunHandle:
    """A run started by this client (holds its driver token)."""

    def __init__(self, client: ServiceClient, run: str, token: str):
        self.client, self.run, self.token = client, run, token

    def control(self, action: str, **extra: Any) -> dict:
        return self.client.request("control", run=self.run, token=self.token, action=action,
                                   **extra)

    def step(self, n: int = 1) -> dict:
        return self.control("step", n=n)

    def pause(self) -> dict:
        return self.control("pause")

    def resume(self) -> dict:
        return self.control("resume")

    def stop(self) -> dict:
        return self.control("stop")

    def status(self) -> dict:
        return self.client.status(self.run)

    def wait(self, timeout_s: float = 600.0, poll_s: float = 0.2) -> dict:
        """Wait for the end of the run (bounded); its summary."""
        end = time.monotonic() + timeout_s
        while self.status()["state"] != "finished":
            if time.monotonic() > end:
                raise TimeoutError(f"run {self.run} did not finish within {timeout_s:g} s")
            time.sleep(poll_s)
        return self.client.summary(self.run)


# ---------------------------------------------------------------------- command line
ListenOpt = Annotated[list[str] | None, typer.Option(
    "--listen", help="Endpoint to listen on (repeatable; default tcp/127.0.0.1:7447).")]
ConnectOpt = Annotated[list[str] | None, typer.Option(
    "--connect", help="The service's endpoint (default tcp/127.0.0.1:7447).")]
PrefixOpt = Annotated[str, typer.Option(help="Key prefix of the service.")]
SetOpt = Annotated[list[str] | None, typer.Option("--set", help="KEY=VALUE override.")]


def serve_command(listen: ListenOpt = None, prefix: PrefixOpt = "vortexhub",
                  runs_root: Annotated[Path, typer.Option(help="Folder of the runs.")] = Path(
                      "runs"),
                  allowed_root: Annotated[Path | None, typer.Option(
                      help="Folder client scenarios may read files from (default: the "
                           "packaged configs).")] = None,
                  publish_hz: Annotated[float, typer.Option(
                      help="Most publications of a run's signals per second.")] = 10.0,
                  max_request_bytes: Annotated[int, typer.Option(
                      help="Largest request [bytes].")] = 1 << 20,
                  max_runs: Annotated[int, typer.Option(help="Most runs at once.")] = 2,
                  allow_remote: Annotated[bool, typer.Option(
                      help="Accept scenarios with remote peers.")] = False) -> None:
    """Serve the scenario runner over Zenoh (loopback unless --listen); Ctrl-C stops it."""
    import logging
    import signal
    import threading

    from vortexhub.serve import Service

    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(name)s: %(message)s")
    svc = Service(listen or [DEFAULT], prefix, runs_root, allowed_root, publish_hz,
                  max_request_bytes=max_request_bytes, max_runs=max_runs,
                  allow_remote=allow_remote).start()
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    typer.echo(f"serving on {', '.join(listen or [DEFAULT])} (prefix {prefix})", err=True)
    try:
        while not stop.wait(0.5):
            pass
    finally:
        svc.close()


client_app = typer.Typer(help="Drive a `vortexhub serve` service (loopback by default).",
                         no_args_is_help=True)


def _client(connect, prefix) -> ServiceClient:
    return ServiceClient(connect or [DEFAULT], prefix)


def _print(obj: Any) -> None:
    typer.echo(json.dumps(obj, indent=2))


@client_app.command("scenarios")
def client_scenarios(connect: ConnectOpt = None, prefix: PrefixOpt = "vortexhub") -> None:
    """List the service's packaged scenarios."""
    with _client(connect, prefix) as c:
        for name, doc in c.scenarios().items():
            typer.echo(f"{name:24s} {doc}")


@client_app.command("validate")
def client_validate(file: Path, set_: SetOpt = None, connect: ConnectOpt = None,
                    prefix: PrefixOpt = "vortexhub") -> None:
    """Validate a scenario file on the service (exit 2 on problems)."""
    with _client(connect, prefix) as c:
        reply = c.validate(file.read_text(), set_ or [])
    for line in reply["problems"]:
        typer.echo(line, err=True)
    typer.echo("OK" if reply["valid"] else "invalid")
    raise typer.Exit(0 if reply["valid"] else 2)


@client_app.command("run")
def client_run(scenario: Annotated[str, typer.Argument(help="Packaged name or YAML file.")],
               set_: SetOpt = None, connect: ConnectOpt = None,
               prefix: PrefixOpt = "vortexhub",
               timeout_s: Annotated[float, typer.Option(help="Longest wait [s].")] = 3600.0
               ) -> None:
    """Start a run on the service, wait for it, print its summary (exit 1 if FAILED)."""
    path = Path(scenario)
    with _client(connect, prefix) as c:
        try:
            run = (c.start(yaml_text=path.read_text(), overrides=set_ or []) if path.is_file()
                   else c.start(scenario=scenario, overrides=set_ or []))
        except ServiceReplyError as exc:
            for line in exc.problems or [str(exc)]:
                typer.echo(line, err=True)
            raise typer.Exit(2) from None
        typer.echo(f"run {run.run} (token {run.token})", err=True)
        summary = run.wait(timeout_s)
    _print({"status": summary["status"], "figures": summary["figures"],
            "run_dir": summary["run_dir"]})
    raise typer.Exit(1 if summary["status"] == "FAILED" else 0)


@client_app.command("status")
def client_status(run: Annotated[str | None, typer.Argument()] = None,
                  connect: ConnectOpt = None, prefix: PrefixOpt = "vortexhub") -> None:
    """Status of one run, or of every run."""
    with _client(connect, prefix) as c:
        _print(c.status(run))


@client_app.command("summary")
def client_summary(run: str, connect: ConnectOpt = None,
                   prefix: PrefixOpt = "vortexhub") -> None:
    """The summary of a finished run."""
    with _client(connect, prefix) as c:
        _print(c.summary(run))


@client_app.command("control")
def client_control(run: str, action: Annotated[str, typer.Argument(
                       help="step | pause | resume | stop")],
                   token: Annotated[str, typer.Option(help="The driver's token (from run).")],
                   n: Annotated[int, typer.Option(help="Ticks, for step.")] = 1,
                   connect: ConnectOpt = None, prefix: PrefixOpt = "vortexhub") -> None:
    """Step, pause, resume or stop a run (needs the token its start returned)."""
    with _client(connect, prefix) as c:
        extra = {"n": n} if action == "step" else {}
        _print(RunHandle(c, run, token).control(action, **extra))
