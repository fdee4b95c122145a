"""The MCAP logger on a real bus: round trip, failures, config, independent reader.

References: the values a test source emitted (kept in memory) must come back bit for bit; the
``mcap`` package's readers with CRC validation are the independent check of the file.
"""

import json
import logging

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap.records import Message
from mcap.stream_reader import StreamReader
from pydantic import ValidationError

import vortexhub.replay as replay
from vortexhub.adapters import mcap_codec as codec
from vortexhub.adapters.mcap import validate
from vortexhub.core.bus import Bus, Plugin, PluginSpec, SetupContext, Signal, Status
from vortexhub.plugins.mcap.logger import McapLogger

DT_NS = 1_000_000  # 1 ms
SIGNALS = [
    Signal("src/s", "N"),
    Signal("src/f_B", "N", (3,), frame="B"),
    Signal("vehicle/position_N", "m", (3,), frame="N"),
    Signal("vehicle/q_NB", "1", (4,), start=[1.0, 0.0, 0.0, 0.0]),
    Signal("vehicle/euler", "rad", (3,)),
    Signal("src/count", "1", (), "int64", start=0),
    Signal("src/flag", "1", (), "bool", start=False),
    Signal("src/mat", "m/s", (2, 3), "float32"),
    Signal("aero/w/cl_span", "1", (3,)),
    Signal("src/var", "m", (-1,), start=None),
    Signal("aero/particles", "mixed", (-1, 7), frame="N", start=None),
    Signal("aero/lifting_lines_N", "m", (-1, 2, 3), frame="N", start=None),
]


class Source(Plugin):
    """Emits pseudo-random values of every shape and dtype; remembers what it emitted."""

    def spec(self):
        return PluginSpec(outputs=list(SIGNALS), feedthrough=False)

    def initialize(self, t_ns):
        self.k = 0
        self.emitted = []

    def get_outputs(self):
        rng = np.random.default_rng(self.k)
        q = rng.normal(size=4)
        n = 1 + self.k % 5
        out = {"src/s": rng.normal(), "src/f_B": rng.normal(size=3) * 1e3,
               "vehicle/position_N": rng.normal(size=3), "vehicle/q_NB": q / np.linalg.norm(q),
               "vehicle/euler": rng.uniform(-3, 3, 3), "src/count": self.k * 7 - 20,
               "src/flag": bool(self.k % 2), "src/mat": rng.normal(size=(2, 3)),
               "aero/w/cl_span": rng.normal(size=3),
               "src/var": rng.normal(size=n), "aero/particles": rng.normal(size=(n * 3, 7)),
               "aero/lifting_lines_N": rng.normal(size=(n, 2, 3))}
        self.emitted.append({s.name: s.coerce(out[s.name]).copy() for s in SIGNALS})
        return out

    def do_step(self, t_ns, dt_ns):
        self.k += 1


class EveryThird(Plugin):
    """Publishes a new particle field every third tick and holds it in between (the engine's
    ``particles_every``)."""

    def spec(self):
        return PluginSpec(outputs=[SIGNALS[-2]], feedthrough=False)

    def initialize(self, t_ns):
        self.k, self.field, self.published = 0, None, {}

    def get_outputs(self):
        if self.k % 3 == 0:
            self.field = np.random.default_rng(self.k).normal(size=(4 + self.k, 7))
            self.published[self.k] = self.field
        return {"aero/particles": self.field}

    def do_step(self, t_ns, dt_ns):
        self.k += 1


class Faulty(Plugin):
    """Raises in ``method`` at tick ``at``."""

    def __init__(self, name, at, method="do_step"):
        super().__init__(name)
        self.at, self.method, self.k = at, method, 0

    def spec(self):
        return PluginSpec(outputs=[Signal("faulty/y")], feedthrough=False)

    def get_outputs(self):
        if self.method == "get_outputs" and self.k == self.at:
            raise RuntimeError("boom in get_outputs")
        return {"faulty/y": float(self.k)}

    def do_step(self, t_ns, dt_ns):
        if self.method == "do_step" and self.k == self.at:
            raise RuntimeError("boom in do_step")
        self.k += 1


def _run(tmp_path, plugins, steps=30, **log_cfg):
    log = McapLogger("log", log_cfg)
    bus = Bus([*plugins, log], DT_NS, steps, run_dir=tmp_path)
    report = bus.run(before_finalize=lambda r: log.on_summary(
        {"CL": 0.25, "status": r.status.name, "config": {"case": "t", "x": 1}}))
    return report, tmp_path / "run.mcap"


def test_every_signal_round_trips_with_values_times_units_and_frames(tmp_path):
    src = Source("src")
    report, path = _run(tmp_path, [src], steps=30, every={"aero/particles": 4})
    assert report.status == Status.OK
    rec = replay.open(path)
    assert rec.complete
    ticks = np.arange(31)
    for sig in SIGNALS:
        data = rec[sig.name]
        assert (data.unit, data.frame, data.shape, data.dtype) == (
            sig.unit, sig.frame or "", sig.shape, sig.dtype), sig.name
        every = 4 if sig.name == "aero/particles" else 1
        kept = ticks[ticks % every == 0]
        assert np.array_equal(data.t_ns, kept * DT_NS), sig.name
        for i, k in enumerate(kept):
            want = src.emitted[k][sig.name]
            got = data.values[i]
            if sig.name == "aero/lifting_lines_N":  # vehicle frame and back: round-off only
                np.testing.assert_allclose(got, want, rtol=0, atol=1e-14, err_msg=str(k))
                continue
            assert got.dtype == want.dtype and np.array_equal(got, want), (sig.name, k)
    health = rec["bus/health/src"]
    assert np.array_equal(health.values, np.zeros(31, dtype="int64"))
    tf = rec.file.read_json("/tf")["/tf"]
    assert len(tf) == 31
    assert tf[5][1] == codec.frame_transform(5 * DT_NS, src.emitted[5]["vehicle/position_N"],
                                             src.emitted[5]["vehicle/q_NB"])
    assert rec.summary == {"CL": 0.25, "status": "OK", "config": {"case": "t", "x": 1}}
    assert rec.scenario == {"case": "t", "x": 1}  # the summary's resolved config
    assert rec.status["status"] == "OK" and rec.status["last_tick"] == 30
    assert rec.run["dt_ns"] == str(DT_NS)


@pytest.mark.parametrize(("method", "at"), [("do_step", 7), ("get_outputs", 5)])
def test_a_failing_participant_leaves_a_valid_log_showing_the_failure(tmp_path, method, at):
    report, path = _run(tmp_path, [Source("src"), Faulty("faulty", at, method)])
    assert report.status == Status.FAILED
    n = validate(path)  # complete file: summary section, CRCs
    assert n > 0
    rec = replay.open(path)
    health = rec["bus/health/faulty"]
    assert health.t_ns[-1] == at * DT_NS and health.values[-1] == int(Status.FAILED)
    assert np.all(health.values[:-1] == 0)
    assert np.array_equal(np.unique(rec["src/s"].t_ns), rec["src/s"].t_ns)  # no repeats
    assert rec["src/s"].t_ns[-1] == at * DT_NS
    st = rec.status
    assert st["status"] == "FAILED" and st["reason"].startswith("failed: plugin 'faulty'")
    assert st["events"] == [{"plugin": "faulty", "status": "FAILED", "tick": at,
                             "t_s": at * DT_NS / 1e9}]
    assert rec.summary["status"] == "FAILED"


def test_config_switches_channels_off_and_sets_rates(tmp_path, caplog):
    with caplog.at_level(logging.WARNING):
        _, path = _run(tmp_path, [Source("src")], steps=20, exclude=["src/mat", "aero/*"],
                       every={"src/s": 5, "nothing/*": 2}, transforms=False)
    rec = replay.open(path)
    assert "src/mat" not in rec and "aero/particles" not in rec and "/tf" not in rec.file.channels
    assert np.array_equal(rec["src/s"].t_ns, np.arange(0, 21, 5) * DT_NS)
    assert len(rec["src/f_B"]) == 21
    assert "pattern 'nothing/*' matches no signal" in caplog.text
    (tmp_path / "b").mkdir()
    src = EveryThird("src")
    Bus([src, McapLogger("log")], DT_NS, 12, run_dir=tmp_path / "b").run()
    rec = replay.open(tmp_path / "b" / "run.mcap")  # each field the producer published
    assert np.array_equal(rec["aero/particles"].t_ns, np.arange(0, 13, 3) * DT_NS)
    assert all(np.array_equal(v, src.published[k]) for v, k in
               zip(rec["aero/particles"].values, range(0, 13, 3), strict=True))
    with pytest.raises(ValidationError, match="exclud"):
        McapLogger("log", {"exclud": ["x"]})
    with pytest.raises(ValidationError, match="every.aero/CL"):
        McapLogger("log", {"every": {"aero/CL": 0}})
    with pytest.raises(ValidationError, match="engine.particles_every"):
        McapLogger("log", {"particles_every": 3})


def test_without_a_run_folder_setup_says_what_to_do():
    log = McapLogger("log")
    with pytest.raises(ValueError, match="no run folder to write 'run.mcap' into"):
        log.setup(SetupContext(DT_NS, 1, None))


@pytest.mark.parametrize("compression", ["zstd", "lz4"])
def test_the_file_passes_the_mcap_packages_reader_with_crcs(tmp_path, compression):
    _, path = _run(tmp_path, [Source("src")], steps=40, compression=compression,
                   chunk_size=4096)
    with open(path, "rb") as fh:
        reader = make_reader(fh, validate_crcs=True)
        summary = reader.get_summary()
        assert summary.statistics.chunk_count > 3  # several chunks were exercised
        n = 0
        for schema, channel, message in reader.iter_messages():
            json.loads(message.data)  # strict JSON everywhere
            assert schema.encoding == "jsonschema" and channel.message_encoding == "json"
            n += 1
        assert n == summary.statistics.message_count
        names = {s.name for s in summary.schemas.values()}
        assert {"foxglove.PointCloud", "foxglove.SceneUpdate", "foxglove.FrameTransform"} <= names
        for s in summary.schemas.values():
            assert json.loads(s.data)["title"] == s.name
        assert {m.name for m in reader.iter_metadata()} >= {
            "vortexhub.run", "vortexhub.scenario", "vortexhub.status", "vortexhub.summary"}
    with open(path, "rb") as fh:  # linear pass: every record, data-section CRC checked
        records = list(StreamReader(fh, validate_crcs=True).records)
    assert sum(isinstance(r, Message) for r in records) == n


def test_every_dtype_and_shape_validates_and_passes_the_viewer_rules(tmp_path):
    """Floats, float32, int64, bool, named vectors, matrices, variable shapes, NaN/inf, the
    particle cloud and the vehicle-frame lifting lines: every message of every channel
    validates against its embedded schema (jsonschema), every schema passes the open-source
    viewers' parser rules (``test_mcap_viewer_schemas.viewer_schema_errors``)."""
    import jsonschema
    from test_mcap_viewer_schemas import viewer_schema_errors

    class WithNonFinite(Source):
        def get_outputs(self):
            out = super().get_outputs()
            if self.k == 3:
                out["src/f_B"] = np.array([np.nan, np.inf, 1.0])
                out["src/s"] = -np.inf
            return out

    _, path = _run(tmp_path, [WithNonFinite("src")], steps=8)
    with open(path, "rb") as fh:
        reader = make_reader(fh)
        seen = set()
        for schema, channel, message in reader.iter_messages():
            body = json.loads(schema.data)
            assert viewer_schema_errors(body) == [], channel.topic
            errors = [e.message for e in jsonschema.Draft202012Validator(body).iter_errors(
                json.loads(message.data))]
            assert not errors, (channel.topic, errors[:3])
            seen.add(schema.name)
    assert {"vortexhub.value.boolean", "vortexhub.value.integer"} <= seen
