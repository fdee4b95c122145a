"""The logger's Foxglove schemas against the official definitions (issue 17 item 1).

Reference: the message definitions the ``foxglove-sdk`` package ships (``foxglove.messages.
<Type>.get_schema()``: a protobuf FileDescriptorSet built from Foxglove's schema sources).
Every field our JSON schemas declare must exist in the official message, with the JSON type
Foxglove's own JSON schemas give that protobuf type (double/float -> number, integers ->
integer, bool -> boolean, string -> string, bytes -> base64 string, enum -> ``oneOf`` of the
same names and values, message -> object, repeated -> array, Timestamp/Duration -> {sec, nsec}).
"""

import pytest

foxglove_messages = pytest.importorskip("foxglove.messages")
descriptor_pb2 = pytest.importorskip("google.protobuf.descriptor_pb2")

from vortexhub.plugins.mcap.foxglove import SCHEMAS  # noqa: E402

F = descriptor_pb2.FieldDescriptorProto
_NUMBER = {F.TYPE_DOUBLE, F.TYPE_FLOAT}
_INTEGER = {F.TYPE_INT32, F.TYPE_INT64, F.TYPE_UINT32, F.TYPE_UINT64, F.TYPE_FIXED32,
            F.TYPE_FIXED64, F.TYPE_SFIXED32, F.TYPE_SFIXED64, F.TYPE_SINT32, F.TYPE_SINT64}
_TIME = {".google.protobuf.Timestamp", ".google.protobuf.Duration"}


def _official(type_name: str):
    """Messages and enums of the official definition of ``type_name`` by full name."""
    fds = descriptor_pb2.FileDescriptorSet.FromString(
        bytes(getattr(foxglove_messages, type_name.split(".")[1]).get_schema().data))
    msgs, enums = {}, {}

    def walk(prefix, messages, enum_types):
        for e in enum_types:
            enums[f"{prefix}.{e.name}"] = {v.name: v.number for v in e.value}
        for m in messages:
            msgs[f"{prefix}.{m.name}"] = m
            walk(f"{prefix}.{m.name}", m.nested_type, m.enum_type)

    for f in fds.file:
        walk(f".{f.package}", f.message_type, f.enum_type)
    return msgs, enums


def _mismatches(ours: dict, msg, msgs, enums, where: str) -> list[str]:
    fields = {f.name: f for f in msg.field}
    out = []
    for name, sub in ours["properties"].items():
        path = f"{where}.{name}"
        if name not in fields:
            out.append(f"{path}: not in the official message")
            continue
        f = fields[name]
        if f.label == F.LABEL_REPEATED:
            if sub.get("type") != "array":
                out.append(f"{path}: repeated, ours {sub.get('type')!r}")
                continue
            sub = sub["items"]
        if f.type in _NUMBER:
            ok = sub.get("type") == "number"
        elif f.type in _INTEGER:
            ok = sub.get("type") == "integer"
        elif f.type == F.TYPE_BOOL:
            ok = sub.get("type") == "boolean"
        elif f.type == F.TYPE_STRING:
            ok = sub.get("type") == "string" and "contentEncoding" not in sub
        elif f.type == F.TYPE_BYTES:
            ok = sub.get("type") == "string" and sub.get("contentEncoding") == "base64"
        elif f.type == F.TYPE_ENUM:
            ok = {a["title"]: a["const"] for a in sub.get("oneOf", [])} == enums[f.type_name]
        elif f.type_name in _TIME:
            ok = sub.get("type") == "object" and set(sub["properties"]) == {"sec", "nsec"}
        else:
            ok = sub.get("type") == "object"
            if ok:
                out += _mismatches(sub, msgs[f.type_name], msgs, enums, path)
        if not ok:
            out.append(f"{path}: official {F.Type.Name(f.type)}, ours {sub}")
    return out


@pytest.mark.parametrize("name", sorted(SCHEMAS))
def test_every_field_we_declare_is_an_official_field_of_the_same_type(name):
    msgs, enums = _official(name)
    assert _mismatches(SCHEMAS[name], msgs[f".{name}"], msgs, enums, name) == []


def test_the_check_finds_a_wrong_field():
    msgs, enums = _official("foxglove.FrameTransform")
    bad = {"type": "object", "properties": {"translation": {"type": "object", "properties": {
        "x": {"type": "string"}}}, "child": {"type": "string"}}}
    assert _mismatches(bad, msgs[".foxglove.FrameTransform"], msgs, enums, "T") == [
        "T.translation.x: official TYPE_DOUBLE, ours {'type': 'string'}",
        "T.child: not in the official message"]
