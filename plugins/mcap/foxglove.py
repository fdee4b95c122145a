"""JSON schemas of the Foxglove well-known message types the logger writes.

Foxglove recognises these messages by schema name (``foxglove.PointCloud`` ...) with schema
encoding ``jsonschema`` and message encoding ``json``; byte fields are base64 strings. The
schemas below describe the subset of fields we fill, with the types of the published
definitions (https://docs.foxglove.dev/docs/visualization/message-schemas).
"""

from __future__ import annotations

_NUM = {"type": "number"}
_INT = {"type": "integer", "minimum": 0}
TIME = {"type": "object", "title": "time",
        "properties": {"sec": _INT, "nsec": {"type": "integer", "minimum": 0,
                                             "maximum": 999_999_999}}}
DURATION = {"type": "object", "title": "duration",
            "properties": {"sec": {"type": "integer"},
                           "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}}}
VECTOR3 = {"title": "foxglove.Vector3", "type": "object",
           "properties": {"x": _NUM, "y": _NUM, "z": _NUM}}
POINT3 = {"title": "foxglove.Point3", "type": "object",
          "properties": {"x": _NUM, "y": _NUM, "z": _NUM}}
QUATERNION = {"title": "foxglove.Quaternion", "type": "object",
              "properties": {"x": _NUM, "y": _NUM, "z": _NUM, "w": _NUM}}
POSE = {"title": "foxglove.Pose", "type": "object",
        "properties": {"position": VECTOR3, "orientation": QUATERNION}}
COLOR = {"title": "foxglove.Color", "type": "object",
         "properties": {"r": _NUM, "g": _NUM, "b": _NUM, "a": _NUM}}

FRAME_TRANSFORM = {
    "title": "foxglove.FrameTransform",
    "description": "A transform between two reference frames in 3D space",
    "type": "object",
    "properties": {"timestamp": TIME, "parent_frame_id": {"type": "string"},
                   "child_frame_id": {"type": "string"}, "translation": VECTOR3,
                   "rotation": QUATERNION},
}

NUMERIC_TYPES = ["UNKNOWN", "UINT8", "INT8", "UINT16", "INT16", "UINT32", "INT32", "FLOAT32",
                 "FLOAT64"]
PACKED_ELEMENT_FIELD = {
    "title": "foxglove.PackedElementField", "type": "object",
    "properties": {"name": {"type": "string"}, "offset": _INT,
                   "type": {"title": "foxglove.NumericType",
                            "oneOf": [{"title": t, "const": i}
                                      for i, t in enumerate(NUMERIC_TYPES)]}},
}
POINT_CLOUD = {
    "title": "foxglove.PointCloud",
    "description": "A collection of N-dimensional points with per-point fields",
    "type": "object",
    "properties": {"timestamp": TIME, "frame_id": {"type": "string"}, "pose": POSE,
                   "point_stride": _INT,
                   "fields": {"type": "array", "items": PACKED_ELEMENT_FIELD},
                   "data": {"type": "string", "contentEncoding": "base64"}},
}

LINE_PRIMITIVE = {
    "title": "foxglove.LinePrimitive", "type": "object",
    "properties": {
        "type": {"title": "foxglove.LineType",
                 "oneOf": [{"title": "LINE_STRIP", "const": 0},
                           {"title": "LINE_LOOP", "const": 1},
                           {"title": "LINE_LIST", "const": 2}]},
        "pose": POSE, "thickness": {"type": "number", "minimum": 0},
        "scale_invariant": {"type": "boolean"},
        "points": {"type": "array", "items": POINT3}, "color": COLOR,
        "colors": {"type": "array", "items": COLOR},
        "indices": {"type": "array", "items": _INT},
    },
}


def _primitives(kind: str) -> dict:
    """Array of a primitive the logger leaves empty (every object names its properties)."""
    return {"type": "array", "items": {"title": f"foxglove.{kind}Primitive", "type": "object",
                                       "properties": {"pose": POSE, "color": COLOR}}}



SCENE_ENTITY = {
    "title": "foxglove.SceneEntity", "type": "object",
    "properties": {
        "timestamp": TIME, "frame_id": {"type": "string"}, "id": {"type": "string"},
        "lifetime": DURATION, "frame_locked": {"type": "boolean"},
        "metadata": {"type": "array", "items": {
            "title": "foxglove.KeyValuePair", "type": "object",
            "properties": {"key": {"type": "string"}, "value": {"type": "string"}}}},
        "arrows": _primitives("Arrow"), "cubes": _primitives("Cube"),
        "spheres": _primitives("Sphere"), "cylinders": _primitives("Cylinder"),
        "lines": {"type": "array", "items": LINE_PRIMITIVE},
        "triangles": _primitives("TriangleList"), "texts": _primitives("Text"),
        "models": _primitives("Model"),
    },
}
SCENE_UPDATE = {
    "title": "foxglove.SceneUpdate",
    "description": "An update to the entities displayed in a 3D scene",
    "type": "object",
    "properties": {
        "deletions": {"type": "array", "items": {
            "title": "foxglove.SceneEntityDeletion", "type": "object",
            "properties": {"timestamp": TIME, "id": {"type": "string"},
                           "type": {"oneOf": [{"title": "MATCHING_ID", "const": 0},
                                              {"title": "ALL", "const": 1}]}}}},
        "entities": {"type": "array", "items": SCENE_ENTITY},
    },
}

SCHEMAS = {"foxglove.FrameTransform": FRAME_TRANSFORM, "foxglove.PointCloud": POINT_CLOUD,
           "foxglove.SceneUpdate": SCENE_UPDATE}
