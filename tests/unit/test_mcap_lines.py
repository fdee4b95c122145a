"""Lifting lines in the MCAP log: static geometry once, only the moving parts per tick (issue 17).

References: a vehicle that translates and turns carries a rigid wing (fixed in B) and a
"rotor" (segments turning about the body z axis). The wing is written once; the rotor's
segments move in the vehicle frame at every tick and are the only ones rewritten. The reader
puts the set back in N from the entities and ``/tf``: compared with the segments the source
published, to round-off (1e-13 m at coordinates of ~10 m).
"""

import json

import numpy as np
from mcap.reader import make_reader

import vortexhub.replay as replay
from vortexhub.adapters import mcap_codec as codec
from vortexhub.core.bus import Bus, Plugin, PluginSpec, Signal
from vortexhub.core.kinematics.frames import dcm_from_quat, quat_from_euler
from vortexhub.plugins.mcap.lines import VehicleLines
from vortexhub.plugins.mcap.logger import McapLogger

DT_NS = 10_000_000  # 10 ms
WING_B = np.array([[[0.1, y, 0.0], [0.1, y + 0.5, 0.0]] for y in np.arange(-2.0, 2.0, 0.5)])


def _rotor_B(angle: float) -> np.ndarray:
    r = np.linspace(0.1, 0.5, 4)
    d = np.array([np.cos(angle), np.sin(angle), 0.0])
    return np.array([[[-0.5, 0, -0.3] + a * d, [-0.5, 0, -0.3] + b * d]
                     for a, b in zip(r[:-1], r[1:], strict=True)])


class Flyer(Plugin):
    """A vehicle flying a circle-ish path with a rigid wing and a turning rotor."""

    def spec(self):
        return PluginSpec(outputs=[
            Signal("vehicle/position_N", "m", (3,), frame="N"),
            Signal("vehicle/q_NB", "1", (4,), start=[1.0, 0.0, 0.0, 0.0]),
            Signal("aero/lifting_lines_N", "m", (-1, 2, 3), frame="N", start=None)],
            feedthrough=False)

    def initialize(self, t_ns):
        self.k, self.published = 0, []

    def get_outputs(self):
        t = self.k * DT_NS / 1e9
        pos = np.array([10.0 + 20 * t, 3.0 * t, -5.0 - t])
        q = quat_from_euler([0.1 * t, 0.05 + 0.2 * t, 0.3 * t])
        seg_B = np.concatenate([WING_B, _rotor_B(40.0 * t)])
        seg_N = seg_B @ dcm_from_quat(q).T + pos
        self.published.append(seg_N)
        return {"vehicle/position_N": pos, "vehicle/q_NB": q, "aero/lifting_lines_N": seg_N}

    def do_step(self, t_ns, dt_ns):
        self.k += 1


def test_rigid_geometry_is_written_once_and_only_moving_rows_after():
    lines = VehicleLines()
    pos, q = np.array([1.0, 2.0, 3.0]), quat_from_euler([0.1, 0.2, 0.3])
    first = lines.update(0, WING_B @ dcm_from_quat(q).T + pos, pos, q)
    assert [e["id"] for e in first["entities"]] == [codec.LINES_STATIC]
    ent = first["entities"][0]
    assert ent["frame_id"] == "vehicle" and ent["frame_locked"]
    pos2, q2 = pos + [5.0, -1.0, 0.5], quat_from_euler([0.4, -0.1, 1.0])
    assert lines.update(1, WING_B @ dcm_from_quat(q2).T + pos2, pos2, q2) is None
    moved = WING_B.copy()
    moved[2:4] += 0.01  # two segments deflect
    msg = lines.update(2, moved @ dcm_from_quat(q2).T + pos2, pos2, q2)
    _, parts = codec.vehicle_lines_parts(json.loads(json.dumps(msg)))
    assert sorted(parts) == sorted([codec.LINES_MOVING, codec.LINES_STATIC])
    assert list(parts[codec.LINES_MOVING][1]) == [2, 3]
    assert list(parts[codec.LINES_STATIC][1]) == [0, 1, 4, 5, 6, 7]
    assert codec._ranges(np.array([0, 1, 4, 5, 6, 7])) == "0:2,4:8"


def test_a_flying_vehicle_with_a_rotor_round_trips_through_the_log(tmp_path):
    src = Flyer("src")
    log = McapLogger("log", {})
    report = Bus([src, log], DT_NS, 20, run_dir=tmp_path).run()
    assert report.status.name == "OK"
    with open(tmp_path / "run.mcap", "rb") as f:
        msgs = [json.loads(m.data) for _, ch, m in make_reader(f).iter_messages()
                if ch.topic == "/aero/lifting_lines_N"]
    assert len(msgs) == 21  # the rotor turns at every tick
    ids = [[e["id"] for e in m["entities"]] for m in msgs]
    assert ids[0] == [codec.LINES_STATIC]  # everything, once
    assert ids[1] == [codec.LINES_STATIC, codec.LINES_MOVING]  # the wing alone from now on
    assert all(i == [codec.LINES_MOVING] for i in ids[2:])  # then only the rotor
    assert all(len(m["entities"][0]["lines"][0]["points"]) == 2 * 3 for m in msgs[2:])
    rec = replay.open(tmp_path / "run.mcap")
    got = rec["aero/lifting_lines_N"]
    assert len(got) == 21
    for k in range(21):
        np.testing.assert_allclose(got.values[k], src.published[k], rtol=0, atol=1e-13)
    t, seg = rec.lifting_lines(0.105)  # held between ticks: the pose of tick 10
    assert t == 0.1
    np.testing.assert_allclose(seg, src.published[10], rtol=0, atol=1e-13)
