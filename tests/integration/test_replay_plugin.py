"""Re-running a downstream plugin from a log: the ``replay`` participant.

Reference: the first run itself. A source drives a first-order filter; the filter's outputs are
logged. The second run has no source: the replay plugin publishes the source's recorded
signals and the same filter must produce identical outputs (bit for bit: the JSON log keeps
IEEE doubles exactly and the replayed values are held at the recorded ticks).
"""

import numpy as np
import pytest
from pydantic import ValidationError

import vortexhub.replay as replay
from vortexhub.core.bus import Bus, Connection, Plugin, PluginSpec, Signal, Status
from vortexhub.plugins.mcap.logger import McapLogger
from vortexhub.plugins.replay.player import ReplayPlugin

DT_NS = 2_000_000  # 2 ms


class Source(Plugin):
    def spec(self):
        return PluginSpec(outputs=[Signal("src/u_B", "N", (3,), frame="B"),
                                   Signal("src/gain", "1", (), "int64", start=1)],
                          feedthrough=False)

    def initialize(self, t_ns):
        self.t = t_ns

    def get_outputs(self):
        t = self.t / 1e9
        rng = np.random.default_rng(int(self.t))
        return {"src/u_B": [np.sin(40 * t), np.cos(7 * t), rng.normal()],
                "src/gain": 1 + int(t * 100) % 3}

    def do_step(self, t_ns, dt_ns):
        self.t = t_ns + dt_ns


class Filter(Plugin):
    """y' = (gain u - y) / tau (explicit Euler), z = 2 u (feedthrough)."""

    def spec(self):
        return PluginSpec(inputs=[Signal("src/u_B", "N", (3,), frame="B"),
                                  Signal("src/gain", "1", (), "int64")],
                          outputs=[Signal("filt/y_B", "N", (3,), frame="B"),
                                   Signal("filt/z_B", "N", (3,), frame="B")],
                          feedthrough={"filt/y_B": False, "filt/z_B": True})

    def initialize(self, t_ns):
        self.y = np.zeros(3)

    def set_inputs(self, values):
        self.u, self.g = np.array(values["src/u_B"]), int(values["src/gain"])

    def get_outputs(self):
        return {"filt/y_B": self.y.copy(), "filt/z_B": 2.0 * self.u}

    def do_step(self, t_ns, dt_ns):
        self.y = self.y + dt_ns / 1e9 / 0.01 * (self.g * self.u - self.y)


def _run(folder, plugins, steps=60, connections=None, **log_cfg):
    bus = Bus([*plugins, McapLogger("log", log_cfg)], DT_NS, steps, connections,
              run_dir=folder)
    return bus.run(), replay.open(folder / "run.mcap")


def test_replayed_source_gives_the_filter_identical_outputs(tmp_path):
    _, first = _run(tmp_path / "a", [Source("src"), Filter("filt")])
    player = ReplayPlugin("src", {"file": str(tmp_path / "a" / "run.mcap"),
                                  "signals": ["src/*"]})
    report, second = _run(tmp_path / "b", [player, Filter("filt")])
    assert report.status == Status.OK
    for name in ("filt/y_B", "filt/z_B", "src/u_B", "src/gain"):
        a, b = first[name], second[name]
        assert np.array_equal(a.t_ns, b.t_ns) and np.array_equal(a.values, b.values), name
        assert (a.unit, a.frame, a.dtype) == (b.unit, b.frame, b.dtype)
    assert np.abs(first["filt/y_B"].values).max() > 0.1  # the filter did something


def test_lower_rate_records_are_held_and_names_can_change(tmp_path):
    _, first = _run(tmp_path / "a", [Source("src")], steps=20, every={"src/u_B": 4})
    player = ReplayPlugin("rp", {"file": str(tmp_path / "a"), "signals": ["src/u_B"],
                                 "rename": {"src/u_B": "loads/u_B"}})
    spec = player.spec()
    assert [(s.name, s.unit, s.shape, s.frame) for s in spec.outputs] == [
        ("loads/u_B", "N", (3,), "B")]
    _, second = _run(tmp_path / "b", [player], steps=20)
    rec_u, out = first["src/u_B"], second["loads/u_B"]
    assert np.array_equal(rec_u.t_ns, np.arange(0, 21, 4) * DT_NS)
    for k in range(21):  # zero-order hold of the record at or before t_k
        assert np.array_equal(out.values[k], rec_u.values[k // 4])


def test_a_renamed_replay_feeds_a_connection(tmp_path):
    _run(tmp_path / "a", [Source("src"), Filter("filt")], steps=10)
    player = ReplayPlugin("rp", {"file": str(tmp_path / "a" / "run.mcap"),
                                 "signals": ["src/*"],
                                 "rename": {"src/u_B": "old/u_B", "src/gain": "old/gain"}})
    conns = [Connection("old/u_B", "src/u_B"), Connection("old/gain", "src/gain")]
    _, second = _run(tmp_path / "b", [player, Filter("filt")], steps=10, connections=conns)
    first = replay.open(tmp_path / "a" / "run.mcap")
    assert np.array_equal(first["filt/y_B"].values, second["filt/y_B"].values)


def test_offset_and_terminate_at_the_end_of_the_record(tmp_path):
    _, first = _run(tmp_path / "a", [Source("src")], steps=20)
    player = ReplayPlugin("rp", {"file": str(tmp_path / "a" / "run.mcap"),
                                 "signals": ["src/gain"], "offset": 10 * DT_NS / 1e9,
                                 "at_end": "terminate"})
    report, second = _run(tmp_path / "b", [player], steps=100)
    assert report.status == Status.TERMINATE and "end of the recording" in report.reason
    assert np.array_equal(second["src/gain"].values, first["src/gain"].values[10:])


def test_config_errors_name_the_key(tmp_path):
    _run(tmp_path, [Source("src")], steps=3)
    path = str(tmp_path / "run.mcap")
    with pytest.raises(ValidationError, match="'aero/CL' matches no signal recorded"):
        ReplayPlugin("rp", {"file": path, "signals": ["aero/CL"]})
    with pytest.raises(ValidationError, match="rename: 'src/x' is not among"):
        ReplayPlugin("rp", {"file": path, "signals": ["src/*"], "rename": {"src/x": "a/b"}})
    with pytest.raises(ValidationError, match="both be named 'a/b'"):
        ReplayPlugin("rp", {"file": path, "signals": ["src/*"],
                            "rename": {"src/u_B": "a/b", "src/gain": "a/b"}})
    with pytest.raises(ValidationError, match="no such file"):
        ReplayPlugin("rp", {"file": str(tmp_path / "nope.mcap"), "signals": ["src/*"]})
    with pytest.raises(ValidationError, match="signals"):
        ReplayPlugin("rp", {"file": path, "signals": []})
