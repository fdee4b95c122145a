"""Every channel of a real run's MCAP file validates against its embedded schema and passes
the open-source Foxglove-family viewers' JSON-schema parser (issue 17).

References:

- JSON Schema validation by ``jsonschema`` (an independent implementation of the spec), over
  every message of every channel of a shortened swept_wing and glider_pitch_hold run.
- The viewer rules, transcribed from ``parseJsonSchema`` of the last open-source Foxglove
  Studio (``packages/studio-base/src/util/parseJsonSchema.ts``, MPL-2.0) and of Lichtblick
  (``packages/suite-base/src/util/parseJsonSchema.ts``), the function that turns a channel's
  ``jsonschema`` into the panels' datatypes. Its rules, in :func:`viewer_schema_errors`: the
  root and every nested object have ``"type": "object"`` and a ``properties`` map; a field
  with ``oneOf`` is an enum whose every alternative has a numeric ``const``; otherwise a
  field's ``type`` is one string among boolean, string, number, integer, object, array (no
  type unions: ``["number", "null"]`` is "Unsupported type"); a string's ``contentEncoding``
  is absent or ``base64``; an array has ``items`` whose type is boolean, string (without
  ``contentEncoding``), number, integer or object (no arrays of arrays).
"""

import json

import jsonschema
import pytest
from mcap.reader import make_reader

import vortexhub

_FIELD_TYPES = {"boolean", "string", "number", "integer", "object", "array"}
_ITEM_TYPES = {"boolean", "string", "number", "integer", "object"}


def viewer_schema_errors(schema: dict, path: str = "") -> list[str]:
    """What the open-source viewers' JSON-schema parser refuses in ``schema`` (empty: ok)."""
    if schema.get("type") != "object":
        return [f"{path or '<root>'}: expected \"type\": \"object\", got {schema.get('type')!r}"]
    if not isinstance(schema.get("properties"), dict):
        return [f"{path or '<root>'}: an object without properties"]
    errors = []
    for name, field in schema["properties"].items():
        where = f"{path}.{name}" if path else name
        if isinstance(field.get("oneOf"), list):
            if not all(isinstance(alt.get("const"), int | float) for alt in field["oneOf"]):
                errors.append(f"{where}: oneOf alternatives must have number values")
            continue
        t = field.get("type")
        if not isinstance(t, str) or t not in _FIELD_TYPES:
            errors.append(f"{where}: Unsupported type {json.dumps(t)}")
        elif t == "string" and field.get("contentEncoding") not in (None, "base64"):
            errors.append(f"{where}: Unsupported contentEncoding {field['contentEncoding']!r}")
        elif t == "object":
            errors += viewer_schema_errors(field, where)
        elif t == "array":
            items = field.get("items")
            it = items.get("type") if isinstance(items, dict) else None
            if not isinstance(it, str) or it not in _ITEM_TYPES:
                errors.append(f"{where}: Unsupported type {json.dumps(it)} for array item")
            elif it == "string" and items.get("contentEncoding") is not None:
                errors.append(f"{where}: Unsupported contentEncoding for array item")
            elif it == "object":
                errors += viewer_schema_errors(items, where)
    return errors


def test_the_checker_refuses_what_the_viewers_refuse():
    ok = {"type": "object", "properties": {"v": {"type": "number"}}}
    assert viewer_schema_errors(ok) == []
    union = {"type": "object", "properties": {"v": {"type": ["number", "null"]}}}
    assert viewer_schema_errors(union) == ['v: Unsupported type ["number", "null"]']
    bare = {"type": "object", "properties": {"a": {"type": "array"}}}
    assert viewer_schema_errors(bare) == ["a: Unsupported type null for array item"]
    nested = {"type": "object", "properties": {"a": {"type": "array",
                                                     "items": {"type": "array"}}}}
    assert viewer_schema_errors(nested)
    no_props = {"type": "object", "properties": {"o": {"type": "object"}}}
    assert viewer_schema_errors(no_props) == ["o: an object without properties"]


def _run(tmp_path_factory, case, overrides):
    out = tmp_path_factory.mktemp(case) / "run"
    res = vortexhub.run(case, overrides, out=out)
    assert res.exit_code == 0
    return out / "run.mcap"


@pytest.fixture(scope="module", params=[("swept_wing", ["run.steps=4"]),
                                        ("glider_pitch_hold", ["run.steps=5"])],
                ids=["swept_wing", "glider_pitch_hold"])
def log(request, tmp_path_factory):
    return _run(tmp_path_factory, *request.param)


def _channels(path):
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        msgs: dict[int, list] = {cid: [] for cid in summary.channels}
        for _, ch, m in reader.iter_messages():
            msgs[ch.id].append(json.loads(m.data))
    return [(ch, summary.schemas[ch.schema_id], msgs[cid])
            for cid, ch in summary.channels.items()]


def test_every_message_validates_against_its_embedded_schema(log):
    for ch, schema, msgs in _channels(log):
        assert schema.encoding == "jsonschema" and ch.message_encoding == "json"
        body = json.loads(schema.data)
        validator = jsonschema.Draft202012Validator(body)
        jsonschema.Draft202012Validator.check_schema(body)
        assert msgs, ch.topic
        for msg in msgs:
            errors = [e.message for e in validator.iter_errors(msg)]
            assert not errors, (ch.topic, errors[:3])


def test_every_schema_passes_the_open_source_viewer_rules(log):
    for ch, schema, _ in _channels(log):
        assert viewer_schema_errors(json.loads(schema.data)) == [], (ch.topic, schema.name)


def test_a_run_with_a_vehicle_has_tf(log):
    chans = {ch.topic: msgs for ch, _, msgs in _channels(log)}
    assert "/tf" in chans and len(chans["/tf"]) == len(chans["/bus/health/log"])
    tf = chans["/tf"][-1]
    assert (tf["parent_frame_id"], tf["child_frame_id"]) == ("world", "vehicle")
    if "swept_wing" in str(log):  # no driver: the engine flies engine.state at v_N = 49.7 m/s
        assert tf["translation"]["y"] == pytest.approx(49.7 * 0.01)  # North is the viewer's y


def test_static_geometry_is_sent_once(log):
    """swept_wing flies a rigid wing at 49.7 m/s: one lifting-line message in the vehicle frame
    (frame-locked, moved by /tf), not 13 kB per tick."""
    chans = {ch.topic: msgs for ch, _, msgs in _channels(log)}
    lines = chans["/aero/lifting_lines_N"]
    assert lines[0]["entities"][0]["frame_id"] == "vehicle"
    if "swept_wing" in str(log):
        assert len(lines) == 1
    else:  # the elevator turns in the vehicle frame: only its segments are rewritten
        assert all(e["id"] == "lifting_lines_moving" for m in lines[2:] for e in m["entities"])
