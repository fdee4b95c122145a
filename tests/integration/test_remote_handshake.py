"""Remote peers: the handshake (spec over the wire) and a clean run, peers served in-process.

The peers here are PeerServer objects in this test process (each its own Zenoh session on a
free loopback port, closed in a finally); process death and hangs are in
test_remote_failures.py. References: the spec the bus sees through the wire equals the local
plugin's spec (exact); a spec problem is a ConfigError before the run, as for a local plugin;
a remote integrator gives the same figures as the same class in-process (exact: the values
travel as raw float64 bytes).
"""

from __future__ import annotations

import contextlib
import time

import numpy as np
import pytest
from processes import free_port

from vortexhub.adapters.zenoh import SessionConfig
from vortexhub.core.bus import Plugin, PluginSpec, Signal
from vortexhub.core.config import ConfigError
from vortexhub.remote import PeerServer
from vortexhub.simulation import Simulation

MODULE = __name__


class Integrator(Plugin):
    """x' = u (non-feedthrough), with a (3,) output and a checkpoint."""

    unit = "1"
    feedthrough = False
    extra_input: str | None = None

    def spec(self) -> PluginSpec:
        inputs = [Signal("ctrl/u", self.unit)]
        if self.extra_input:
            inputs.append(Signal(self.extra_input))
        return PluginSpec(inputs=inputs,
                          outputs=[Signal("peer/x"), Signal("peer/v", "m/s", (3,), frame="N")],
                          feedthrough=self.feedthrough, doc="integrator")

    def initialize(self, t_ns):
        self.x = 0.0

    def set_inputs(self, inputs):
        self.u = float(inputs["ctrl/u"])

    def get_outputs(self):
        return {"peer/x": self.x, "peer/v": np.array([self.x, 2 * self.x, 3.0])}

    def do_step(self, t_ns, dt_ns):
        self.x += self.u * dt_ns / 1e9

    def summary(self):
        return {"peer/x_end": self.x}

    def checkpoint(self):
        return {"x": self.x}

    def restore(self, state):
        self.x = state["x"]


class WrongUnit(Integrator):
    unit = "m"


class Unknown(Integrator):
    extra_input = "nobody/publishes"


class Echo(Plugin):
    """Feedthrough: loop/b = loop/a (local), used to close a zero-delay cycle with a peer."""

    def spec(self):
        return PluginSpec(inputs=[Signal("loop/a")], outputs=[Signal("loop/b")])

    def set_inputs(self, inputs):
        self.a = inputs["loop/a"]

    def get_outputs(self):
        return {"loop/b": self.a}


class EchoBack(Plugin):
    """Feedthrough: loop/a = loop/b (the remote half of the cycle)."""

    def spec(self):
        return PluginSpec(inputs=[Signal("loop/b")], outputs=[Signal("loop/a")])

    def set_inputs(self, inputs):
        self.b = inputs["loop/b"]

    def get_outputs(self):
        return {"loop/a": self.b}


@contextlib.contextmanager
def peer(plugin: Plugin, key: str):
    port = free_port()
    server = PeerServer(plugin, key, SessionConfig(listen=[f"tcp/127.0.0.1:{port}"])).start()
    try:
        yield port
    finally:
        server.close()


def scenario(port: int, key: str, steps: int = 5, local: str | None = None, **cfg) -> dict:
    plugins = {"src": {"use": "prescribed",
                       "config": {"signals": {"ctrl/u": {"function": "1 + t", "unit": "1"}}}}}
    if local:
        plugins["peer"] = {"use": local}
    else:
        plugins["peer"] = {"use": "remote", "config": {
            "key": key, "connect": [f"tcp/127.0.0.1:{port}"], "deadline_s": 2.0,
            "startup_timeout_s": 5.0, **cfg}}
    return {"case": "remote_test", "run": {"name": "remote_test", "dt": 0.01, "steps": steps},
            "plugins": plugins}


def test_remote_run_equals_local_run(tmp_path):
    with peer(Integrator("peer"), "test/integrator") as port:
        sim = Simulation(scenario(port, "test/integrator"), out=tmp_path / "remote")
        spec = sim.bus.specs["peer"]
        local_spec = Integrator("x").spec()
        assert [s.describe() for s in spec.outputs] == \
            [s.describe() for s in local_spec.outputs]
        assert spec.is_feedthrough("peer/x") is False
        remote = sim.run()
    local = Simulation(scenario(0, "", local=f"{MODULE}:Integrator"),
                       out=tmp_path / "local").run()
    assert remote.status == "OK", remote.summary["errors"]
    assert remote.figures["peer/x_end"] == local.figures["peer/x_end"]
    # x(t_K) = sum over steps of u(t_k) dt with u = 1 + t (explicit Euler), exact to round-off
    t = np.arange(5) * 0.01
    assert remote.figures["peer/x_end"] == pytest.approx(np.sum((1 + t) * 0.01), rel=1e-12)


def test_remote_checkpoint_round_trip(tmp_path):
    with peer(Integrator("peer"), "test/ckpt") as port:
        sim = Simulation(scenario(port, "test/ckpt", steps=6), out=tmp_path / "a")
        sim.step(3)
        state = sim.bus.checkpoint()
        first = sim.run().figures["peer/x_end"]
        again = Simulation(scenario(port, "test/ckpt", steps=6), out=tmp_path / "b")
        again.start()
        again.bus.restore(state)
        assert again.run().figures["peer/x_end"] == first


@pytest.mark.parametrize("cls, match", [
    (WrongUnit, "unit"),
    (Unknown, "nobody/publishes"),
])
def test_spec_problems_are_config_errors_before_the_run(tmp_path, cls, match):
    with peer(cls("peer"), "test/bad") as port:
        with pytest.raises(ConfigError, match=match):
            Simulation(scenario(port, "test/bad"), out=tmp_path / "run")
    assert not (tmp_path / "run").exists()


def test_zero_delay_cycle_through_a_remote_peer_is_refused(tmp_path):
    with peer(EchoBack("peer"), "test/cycle") as port:
        sc = scenario(port, "test/cycle")
        sc["plugins"]["echo"] = {"use": f"{MODULE}:Echo"}
        with pytest.raises(ConfigError, match="cycle"):
            Simulation(sc, out=tmp_path / "run")


def test_startup_timeout_names_the_key(tmp_path):
    t0 = time.monotonic()
    with pytest.raises(ConfigError, match=r"test/absent.*did not appear within"):
        Simulation(scenario(free_port(), "test/absent", startup_timeout_s=0.5),
                   out=tmp_path / "run")
    assert time.monotonic() - t0 < 10


def test_bad_key_and_endpoint_are_config_errors():
    sc = scenario(1, "bad/*/key")
    sc["plugins"]["peer"]["config"]["connect"] = ["http://example.com"]
    with pytest.raises(ConfigError) as err:
        Simulation(sc)
    text = str(err.value)
    assert "plugins.peer.config.key" in text and "connect" in text



DECLARED = {"feedthrough": False, "inputs": [{"name": "ctrl/u"}],
            "outputs": [{"name": "peer/x"},
                        {"name": "peer/v", "unit": "m/s", "shape": [3], "frame": "N"}]}


def test_declared_spec_builds_without_the_peer_and_is_checked_at_setup(tmp_path):
    sc = scenario(free_port(), "test/declared", spec=DECLARED, startup_timeout_s=0.5)
    sim = Simulation(sc, out=tmp_path / "nopeer")  # built: no peer needed
    assert [s.name for s in sim.bus.specs["peer"].outputs] == ["peer/x", "peer/v"]
    with peer(Integrator("peer"), "test/declared") as port:
        ok = Simulation(scenario(port, "test/declared", spec=DECLARED), out=tmp_path / "ok")
        assert ok.run().status == "OK"
        wrong = {**DECLARED, "outputs": [{"name": "peer/x", "unit": "N"}, DECLARED["outputs"][1]]}
        bad = Simulation(scenario(port, "test/declared", spec=wrong), out=tmp_path / "bad")
        result = bad.run()
    assert result.status == "FAILED"
    err = result.report.errors[0]
    assert err.method == "setup" and "differs from config.spec" in str(err), str(err)
    assert "outputs 'peer/x'" in str(err)
