"""``vortexhub serve`` started as a process on a free loopback port and driven by the client.

References: a run driven through the service (paused, stepped, resumed) has the summary of the
same scenario run by ``vortexhub run`` (figures exactly equal: same code, same inputs; status
and steps equal); ``validate`` gives the problem lines of ``vortexhub.check`` for the same
mapping; refused requests (``module:Class``, a path outside the allowed root, an oversized or
malformed request, a wrong driver token) get error replies and the service keeps answering.
The service process is stopped by its PID in a finally.
"""

from __future__ import annotations

import json
import subprocess
import sys
import time

import pytest
import yaml
from processes import free_port, stop

from vortexhub.core.config import ConfigError
from vortexhub.core.config.loader import configs_root
from vortexhub.runner import check
from vortexhub.serve_client import ServiceClient, ServiceReplyError

SETS = ["run.steps=6", "plugins.vtk.enabled=false"]


@pytest.fixture(scope="module")
def service(tmp_path_factory):
    port = free_port()
    runs = tmp_path_factory.mktemp("service_runs")
    proc = subprocess.Popen([sys.executable, "-m", "vortexhub.cli", "serve", "--listen",
                             f"tcp/127.0.0.1:{port}", "--runs-root", str(runs),
                             "--max-request-bytes", "65536", "--publish-hz", "50"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    client = None
    try:
        client = ServiceClient([f"tcp/127.0.0.1:{port}"], timeout_s=120.0)
        client.session_config_connect = f"tcp/127.0.0.1:{port}"
        client.wait_ready(60.0)
        yield client
    finally:
        if client is not None:
            client.close()
        stop(proc, wait_s=30)


def still_up(client: ServiceClient) -> None:
    assert "runs" in client.status()


def test_lists_packaged_scenarios(service):
    names = service.scenarios()
    assert "vortex_ring" in names and "swept_wing" in names


def test_validate_gives_the_problems_of_check(service):
    bad = {"case": "bad", "run": {"dt": -1.0, "steps": 5},
           "plugins": {"mon": {"use": "vortex_rings", "config": {"n_rings": "two"}}}}
    reply = service.validate(yaml.safe_dump(bad))
    with pytest.raises(ConfigError) as err:
        check(bad, base_dir=configs_root())
    assert reply["valid"] is False
    assert reply["problems"] == [str(p) for p in err.value.problems]
    assert service.validate(yaml.safe_dump({"run": {"dt": 0.01, "steps": 2}}))["valid"]


@pytest.mark.parametrize("text, words", [
    ("run: {dt: 0.01, steps: 2}\nplugins:\n  x: {use: 'os:system'}\n", "installed plugins"),
    ("include: ../../../../etc/hostname\nrun: {dt: 0.01, steps: 2}\n", "outside"),
    ("run: {dt: 0.01, steps: 2}\nplugins:\n  p: {use: remote, config: {key: a/b}}\n",
     "--allow-remote"),
    ("a: &x 1\nb: *x\n", "anchors"),
])
def test_refused_scenarios_get_problems_and_the_service_stays_up(service, text, words):
    reply = service.validate(text)
    assert reply["valid"] is False and any(words in p for p in reply["problems"]), reply
    with pytest.raises(ServiceReplyError) as err:
        service.start(yaml_text=text)
    assert any(words in p for p in err.value.problems) or words in str(err.value)
    still_up(service)


def test_refused_override_module_class(service):
    with pytest.raises(ServiceReplyError, match="installed plugins"):
        service.start(scenario="vortex_ring", overrides=["plugins.rings.use=os:system"])
    still_up(service)


def test_oversized_and_malformed_requests_get_error_replies(service):
    with pytest.raises(ServiceReplyError, match="65,536"):
        service.raw("validate", b"x" * 70_000)
    with pytest.raises(ServiceReplyError, match="malformed request"):
        service.raw("start", b"not a message")
    with pytest.raises(ServiceReplyError, match="no run"):
        service.request("summary", run="nope")
    still_up(service)


def test_full_run_through_the_service_equals_the_cli_run(service, tmp_path):
    seen: list[str] = []
    run = service.start(scenario="vortex_ring", overrides=SETS, paused=True)
    service.subscribe(run.run, lambda name, value, tick, t: seen.append(name))
    run.step(2)
    end = time.monotonic() + 120
    while run.status()["tick"] < 2 and time.monotonic() < end:
        time.sleep(0.1)
    status = run.status()
    assert status["tick"] == 2 and status["state"] == "paused"
    with pytest.raises(ServiceReplyError, match="another client"):
        service.request("control", run=run.run, token="0" * 32, action="stop")
    run.resume()
    summary = run.wait(timeout_s=300)
    cli = subprocess.run([sys.executable, "-m", "vortexhub.cli", "run", "vortex_ring", "-q",
                          *[a for s in SETS for a in ("--set", s)],
                          "--out", str(tmp_path / "cli")],
                         capture_output=True, text=True, timeout=300)
    assert cli.returncode == 0, cli.stderr[-2000:]
    ref = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert summary["status"] == ref["status"] == "OK"
    assert summary["steps"] == ref["steps"]
    assert summary["figures"] == ref["figures"]
    assert "aero/n_particles" in seen



def test_client_commands(service, tmp_path):
    endpoint = service.session_config_connect
    bad = tmp_path / "bad.yaml"
    bad.write_text("run: {dt: 0.01, stpes: 2}\n")
    base = [sys.executable, "-m", "vortexhub.cli", "client"]
    listed = subprocess.run([*base, "scenarios", "--connect", endpoint], capture_output=True,
                            text=True, timeout=120)
    assert listed.returncode == 0 and "vortex_ring" in listed.stdout, listed.stderr[-2000:]
    checked = subprocess.run([*base, "validate", str(bad), "--connect", endpoint],
                             capture_output=True, text=True, timeout=120)
    assert checked.returncode == 2 and "run.stpes: unknown key" in checked.stderr
    still_up(service)
