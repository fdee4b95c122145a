"""JSON layouts and the viewer frame of the MCAP logger (vortexhub.adapters.mcap_codec).

References: the encodings must invert exactly (JSON floats are written with repr, which
round-trips IEEE doubles); the viewer frame is checked against rotation matrices built by
scipy.spatial.transform.Rotation, an independent implementation of quaternion algebra.
Tolerance 1e-12: a few double roundings of O(1) numbers.
"""

import json

import jsonschema
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from vortexhub.adapters import mcap_codec as codec

floats = st.floats(allow_nan=False, allow_infinity=False, width=64)


@pytest.mark.parametrize(("name", "shape", "layout", "keys"), [
    ("aero/CL", (), "value", ["value"]),
    ("aero/tip/cl_span", (3,), "values", ["values"]),  # three strips, not a vector
    ("aero/force_B", (3,), "fields", ["x", "y", "z"]),
    ("vehicle/euler", (3,), "fields", ["roll", "pitch", "yaw"]),
    ("vehicle/q_NB", (4,), "fields", ["w", "x", "y", "z"]),
    ("aero/wing/cl_span", (5,), "values", ["values"]),
    ("aero/n_vec", (-1, 3), "shaped", ["shape", "values"]),
    ("bus/health/aero", (), "health", ["value", "status"]),
])
def test_layouts_plot_in_foxglove(name, shape, layout, keys):
    assert codec.layout_of(name, shape) == layout
    assert codec.layout_of("src/u", (3,), frame="B") == "fields"  # a declared frame
    value = np.zeros([2 if s < 0 else s for s in shape], dtype="int64" if layout == "health"
                     else "float64")
    msg = codec.make_encoder(name, shape)(value)
    assert list(msg) == keys
    schema = codec.json_schema(name, shape, dtype=str(value.dtype))
    extra = [] if layout == "health" else ["valid", "nonfinite"]
    assert list(schema["properties"]) == keys + extra
    jsonschema.validate(msg, schema)


@settings(max_examples=60, deadline=None)
@given(st.lists(floats, min_size=3, max_size=3), st.lists(floats, min_size=6, max_size=6))
def test_float_values_round_trip_exactly_through_json(v3, v6):
    for name, shape, arr in [("a/f_B", (3,), np.array(v3)),
                             ("a/m", (2, 3), np.array(v6).reshape(2, 3)),
                             ("a/s", (), np.array(v3[0])),
                             ("a/var", (-1, 2), np.array(v6).reshape(3, 2))]:
        enc = codec.make_encoder(name, shape)
        wire = json.loads(json.dumps(enc(arr), allow_nan=False))
        layout = codec.layout_of(name, shape)
        back = codec.decode(layout, wire, shape, "float64", codec.field_names(name, shape))
        assert back.dtype == np.float64 and back.shape == arr.shape
        assert np.array_equal(back, arr)


def test_non_finite_floats_carry_a_validity_flag_and_read_back_exactly():
    enc = codec.make_encoder("a/f_B", (3,))
    msg = enc(np.array([np.nan, np.inf, 1.5]))
    assert msg == {"z": 1.5, "valid": False,
                   "nonfinite": {"index": [0, 1], "kind": ["nan", "inf"]}}
    jsonschema.validate(msg, codec.json_schema("a/f_B", (3,)))
    back = codec.decode("fields", json.loads(json.dumps(msg)), (3,), "float64", list("xyz"))
    assert np.isnan(back[0]) and back[1] == np.inf and back[2] == 1.5
    for name, shape, val in [("a/s", (), np.array(-np.inf)),
                             ("a/m", (2, 2), np.array([[1.0, np.nan], [-np.inf, 2.0]])),
                             ("a/var", (-1, 2), np.array([[np.nan, 3.0]]))]:
        wire = json.loads(codec.make_serializer(name, shape, "float64")(val))
        assert wire["valid"] is False
        jsonschema.validate(wire, codec.json_schema(name, shape))
        back = codec.decode(codec.layout_of(name, shape), wire, shape, "float64")
        np.testing.assert_array_equal(back, val)  # NaN where NaN, the infinities signed


def test_logs_of_the_old_form_still_read():
    back = codec.decode("fields", {"x": None, "y": 2.0, "z": 1.5}, (3,), "float64",
                        list("xyz"))
    assert np.isnan(back[0]) and back[1] == 2.0
    nested = codec.decode("values", {"values": [[1.0, None], [3.0, 4.0]]}, (2, 2), "float64")
    assert nested.shape == (2, 2) and np.isnan(nested[0, 1])


def test_booleans_and_integers_validate_against_their_own_schema():
    for name, shape, dtype, val in [("a/flag", (), "bool", np.array(True)),
                                    ("a/b_N", (3,), "bool", np.array([True, False, True])),
                                    ("a/mask", (4,), "bool", np.zeros(4, bool)),
                                    ("a/n", (), "int64", np.array(-3)),
                                    ("a/ids", (-1,), "int32", np.arange(3, dtype="int32"))]:
        schema = codec.json_schema(name, shape, dtype=dtype)
        assert schema["title"].endswith(".boolean" if dtype == "bool" else ".integer")
        msg = json.loads(codec.make_serializer(name, shape, dtype)(val))
        jsonschema.validate(msg, schema)
        assert np.array_equal(codec.decode(codec.layout_of(name, shape), msg, shape, dtype,
                                           codec.field_names(name, shape)), val)


def test_integer_and_bool_dtypes_keep_their_type():
    for dtype, val in [("int64", np.array([1, -2, 3])), ("bool", np.array([True, False, True])),
                       ("float32", np.array([0.1, 0.2, 0.3], dtype="float32"))]:
        msg = json.loads(json.dumps(codec.make_encoder("a/v_B", (3,))(val)))
        back = codec.decode("fields", msg, (3,), dtype, list("xyz"))
        assert back.dtype == np.dtype(dtype) and np.array_equal(back, val)


def test_view_frame_is_enu_from_ned():
    # North (x_N) is the viewer's y, East (y_N) its x, Down (z_N) its -z.
    assert np.array_equal(codec.n_to_view([1.0, 0.0, 0.0]), [0.0, 1.0, 0.0])
    assert np.array_equal(codec.n_to_view([0.0, 1.0, 0.0]), [1.0, 0.0, 0.0])
    assert np.array_equal(codec.n_to_view([0.0, 0.0, 1.0]), [0.0, 0.0, -1.0])
    r = Rotation.from_quat(codec.Q_VN, scalar_first=True).as_matrix()
    assert np.allclose(r, codec.C_VN, atol=1e-15)
    assert np.isclose(np.linalg.det(codec.C_VN), 1.0)


quats = st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(
    lambda q: np.linalg.norm(q) > 1e-2).map(lambda q: np.array(q) / np.linalg.norm(q))


@settings(max_examples=50, deadline=None)
@given(quats, st.lists(st.floats(-100, 100), min_size=3, max_size=3))
def test_frame_transform_maps_vehicle_flu_axes_like_the_ned_attitude(q_NB, pos):
    msg = codec.frame_transform(1_500_000_000, np.array(pos), q_NB)
    r = msg["rotation"]
    q_VF = np.array([r["w"], r["x"], r["y"], r["z"]])
    C_VF = Rotation.from_quat(q_VF, scalar_first=True).as_matrix()
    C_NB = Rotation.from_quat(q_NB, scalar_first=True).as_matrix()
    C_BF = np.diag([1.0, -1.0, -1.0])  # FLU -> FRD
    assert np.allclose(C_VF, codec.C_VN @ C_NB @ C_BF, atol=1e-12)
    t = msg["translation"]
    assert np.allclose([t["x"], t["y"], t["z"]], codec.C_VN @ pos, atol=0)
    assert msg["timestamp"] == {"sec": 1, "nsec": 500_000_000}
    assert (msg["parent_frame_id"], msg["child_frame_id"]) == ("world", "vehicle")


def test_point_cloud_and_scene_lines_invert_exactly():
    rng = np.random.default_rng(3)
    p = rng.normal(size=(50, 7))
    msg = json.loads(json.dumps(codec.point_cloud(0, p)))
    assert np.array_equal(codec.particles_from_cloud(msg), p)
    assert msg["point_stride"] == 64 and [f["name"] for f in msg["fields"]][:3] == list("xyz")
    raw = np.frombuffer(__import__("base64").b64decode(msg["data"]), "<f8").reshape(-1, 8)
    assert np.allclose(raw[:, 3], np.linalg.norm(p[:, 3:6], axis=1), rtol=0, atol=0)
    assert np.array_equal(raw[:, 2], -p[:, 2])  # z up
    seg = rng.normal(size=(9, 2, 3))
    msg = json.loads(json.dumps(codec.scene_lines(0, seg)))
    assert msg["entities"][0]["lines"][0]["type"] == 2  # LINE_LIST
    assert np.array_equal(codec.segments_from_scene(msg), seg)
    empty = codec.point_cloud(0, np.zeros((0, 7)))
    assert codec.particles_from_cloud(empty).shape == (0, 7)


@settings(max_examples=80, deadline=None)
@given(st.lists(st.floats(width=64), min_size=4, max_size=4), st.integers(-2**40, 2**40))
def test_fast_serializer_writes_what_json_dumps_writes(v, i):
    with np.errstate(over="ignore"):  # large doubles become float32 infinities: fine here
        v32 = np.array(v[:3]).astype("float32")
    cases = [("a/s", (), "float64", np.array(v[0])), ("a/f_B", (3,), "float64", np.array(v[:3])),
             ("v/q_NB", (4,), "float64", np.array(v)), ("v/euler", (3,), "float32", v32),
             ("a/n", (), "int64", np.array(i)), ("a/b", (3,), "bool", np.array(v[:3]) > 0),
             ("a/b_N", (3,), "bool", np.array(v[:3]) > 0),
             ("a/m", (2, 2), "float64", np.array(v).reshape(2, 2)),
             ("bus/health/x", (), "int64", np.array(abs(i) % 4))]
    for name, shape, dtype, val in cases:
        text = codec.make_serializer(name, shape, dtype)(val)
        ref = json.dumps(codec.make_encoder(name, shape)(val), separators=(",", ":"),
                         allow_nan=False).encode()
        assert text == ref, name


def test_health_messages_name_the_status_from_the_table_given():
    names = {0: "OK", 3: "FAILED"}
    assert codec.make_encoder("bus/health/x", (), status_names=names)(np.array(3)) == {
        "value": 3, "status": "FAILED"}
    assert codec.make_encoder("bus/health/x", (), status_names=names)(np.array(7)) == {
        "value": 7, "status": "7"}  # a value the table does not name: its number
    ser = codec.make_serializer("bus/health/x", (), "int64", status_names=names)
    assert ser(np.array(0)) == b'{"value":0,"status":"OK"}'
