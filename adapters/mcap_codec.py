"""How signal values become MCAP messages and back: JSON layouts, schemas, the viewer frame.

Plain values only (a signal's name, shape, dtype and frame, a status-name table): this module
knows nothing of the bus, so the logger plugin writes and the replay reader reads with it.

Signal channels (topic ``/`` + signal name, message encoding ``json``, schema ``jsonschema``):

==========================  ======================================  =========================
signal shape                message                                 Foxglove plot path
==========================  ======================================  =========================
``()``                      ``{"value": v}``                        ``/aero/CL.value``
``(3,)``                    ``{"x": .., "y": .., "z": ..}``         ``/aero/force_B.x``
``(3,)`` named ``*euler``   ``{"roll": .., "pitch": .., "yaw": ..}`` ``/vehicle/euler.pitch``
``(4,)`` named ``q_*``      ``{"w": .., "x": .., "y": .., "z": ..}`` ``/vehicle/q_NB.w``
other fixed shapes          ``{"values": nested list}``             ``/aero/wing/cl_span.values[3]``
variable shapes             ``{"shape": [..], "values": nested}``   (for scripts)
``bus/health/<plugin>``     ``{"value": int, "status": "FAILED"}``  ``/bus/health/aero.value``
==========================  ======================================  =========================

Non-finite floats (NaN, +-inf) are written as ``null`` (strict JSON, which Foxglove parses)
and read back as NaN. Values stay in the bus frame (``N`` NED, ``B`` FRD); only the viewer
channels below are converted.

Viewer frame ``world`` (z up): ``x_V = y_N`` (East), ``y_V = x_N`` (North), ``z_V = -z_N`` (Up),
i.e. ENU from NED, ``v_V = C_VN v_N`` with ``C_VN = [[0,1,0],[1,0,0],[0,0,-1]]`` (a proper
rotation: pi about (1,1,0)/sqrt 2). Vehicle frame ``vehicle`` (FLU, z up):
``x_F = x_B``, ``y_F = -y_B``, ``z_F = -z_B`` (pi about x). The ``/tf`` FrameTransform from
``world`` to ``vehicle`` carries ``position_V = C_VN position_N`` and
``q_VF = q_VN * q_NB * q_BF``.
"""

from __future__ import annotations

import base64
import math
import re
from collections.abc import Mapping
from typing import Any

import numpy as np

HEALTH_PREFIX = "bus/health/"
PARTICLES = "aero/particles"
LIFTING_LINES = "aero/lifting_lines_N"
VIEW_FRAME = "world"
VEHICLE_FRAME = "vehicle"
VIEW_FRAME_DOC = ("world: z-up ENU from NED, x_V = y_N (East), y_V = x_N (North), "
                  "z_V = -z_N (Up)")

C_VN = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
_S = math.sqrt(0.5)
Q_VN = np.array([0.0, _S, _S, 0.0])  # scalar first: pi about (1, 1, 0)/sqrt(2)
Q_BF = np.array([0.0, 1.0, 0.0, 0.0])  # scalar first: pi about x


def topic_of(name: str) -> str:
    """MCAP topic of a signal name (Foxglove convention: a leading slash)."""
    return "/" + name


def name_of(topic: str) -> str:
    """Signal name of an MCAP topic."""
    return topic[1:] if topic.startswith("/") else topic


# ------------------------------------------------------------------------ JSON signal layouts
_FRAME_SUFFIX = re.compile(r"_[A-Z][A-Za-z0-9]*$")  # force_B, v_N, r_BN_N


def field_names(name: str, shape: tuple[int, ...], frame: str | None = None) -> list[str] | None:
    """Named fields of a small vector signal, or None when it is written as a list.

    A ``(3,)`` signal is a vector ``x, y, z`` when it has a frame (declared, or as a name
    suffix such as ``_B``); ``*euler*`` gives ``roll, pitch, yaw``; a ``(4,)`` ``q_*`` signal
    gives ``w, x, y, z``. Anything else (a 3-strip ``cl_span``) is a list.
    """
    leaf = name.rsplit("/", 1)[-1]
    if shape == (3,):
        if leaf.startswith("euler"):
            return ["roll", "pitch", "yaw"]
        if frame or _FRAME_SUFFIX.search(leaf):
            return ["x", "y", "z"]
    if shape == (4,) and leaf.startswith("q_"):
        return ["w", "x", "y", "z"]
    return None


def layout_of(name: str, shape: tuple[int, ...], frame: str | None = None) -> str:
    """``value`` | ``health`` | ``fields`` | ``values`` | ``shaped`` (see the module table)."""
    if name.startswith(HEALTH_PREFIX):
        return "health"
    if shape == ():
        return "value"
    if any(s < 0 for s in shape):
        return "shaped"
    return "fields" if field_names(name, shape, frame) is not None else "values"


def _clean(x: Any) -> Any:
    """Nested lists with non-finite floats replaced by None."""
    if isinstance(x, list):
        return [_clean(v) for v in x]
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


def _tolist(arr: np.ndarray) -> Any:
    out = arr.tolist()
    if arr.dtype.kind == "f" and not np.isfinite(arr).all():
        out = _clean(out)
    return out


def make_encoder(name: str, shape: tuple[int, ...], frame: str | None = None,
                 status_names: Mapping[int, str] | None = None):
    """Return ``encode(value) -> dict`` for one signal (the layout is fixed per signal).

    ``status_names`` maps a health value to its name (``{3: "FAILED"}``, from the bus's
    ``Status``); a value it does not name is written as its number.
    """
    layout = layout_of(name, shape, frame)
    if layout == "health":
        names = status_names or {}

        def enc_health(v):
            i = int(v)
            return {"value": i, "status": names.get(i, str(i))}
        return enc_health
    if layout == "value":
        return lambda v: {"value": _tolist(np.asarray(v))}
    if layout == "fields":
        keys = field_names(name, shape, frame)
        return lambda v: dict(zip(keys, _tolist(np.asarray(v)), strict=True))
    if layout == "values":
        return lambda v: {"values": _tolist(np.asarray(v))}
    return lambda v: {"shape": list(np.shape(v)), "values": _tolist(np.asarray(v))}


def _number_text(kind: str):
    """Python scalar -> JSON text, exactly as ``json.dumps`` writes it (NaN/inf -> null)."""
    if kind == "b":
        return lambda x: "true" if x else "false"
    if kind in "iu":
        return lambda x: str(int(x))
    return lambda x: repr(float(x)) if math.isfinite(x) else "null"


def make_serializer(name: str, shape: tuple[int, ...], dtype: str, frame: str | None = None,
                    status_names: Mapping[int, str] | None = None):
    """Return ``serialize(value) -> bytes``: the encoder's message as compact JSON.

    Scalars, named vectors and health statuses are formatted directly (several times faster
    than building a dict for ``json.dumps``); other layouts go through ``json.dumps``. Both give
    the same text for the same value.
    """
    import json

    layout = layout_of(name, shape, frame)
    num = _number_text(np.dtype(dtype).kind)
    enc = make_encoder(name, shape, frame, status_names)
    if layout == "value":
        return lambda v: ('{"value":' + num(np.asarray(v).item()) + "}").encode()
    if layout == "health":
        return lambda v: json.dumps(enc(v), separators=(",", ":")).encode()
    if layout == "fields":
        keys = field_names(name, shape, frame)
        template = "{" + ",".join(f'"{k}":%s' for k in keys) + "}"
        return lambda v: (template % tuple(num(x) for x in np.asarray(v).tolist())).encode()
    return lambda v: json.dumps(enc(v), separators=(",", ":"), allow_nan=False).encode()


def decode(layout: str, obj: dict, shape: tuple[int, ...], dtype: str,
           fields: list[str] | None = None) -> np.ndarray:
    """Inverse of the encoder: a JSON message back to an array of the signal's dtype.

    ``fields`` are the field names of a ``fields`` layout (channel metadata ``fields``).
    """
    if layout in ("value", "health"):
        raw = obj["value"]
    elif layout == "fields":
        raw = [obj[k] for k in fields]
    elif layout == "values":
        raw = obj["values"]
    else:
        raw = obj["values"]
        fixed = tuple(obj["shape"])
        if np.size(raw) == 0:
            return np.zeros(fixed, dtype=dtype)
    kind = np.dtype(dtype).kind
    if kind in "fc":
        arr = np.array(raw, dtype=object)
        arr[arr == None] = np.nan  # noqa: E711 - elementwise test of JSON nulls
        return arr.astype(dtype)
    return np.asarray(raw, dtype=dtype)


def schema_name(name: str, shape: tuple[int, ...], frame: str | None = None) -> str:
    """Name of the JSON schema shared by every signal of the same layout."""
    layout = layout_of(name, shape, frame)
    if layout == "fields":  # vortexhub.xyz, .rpy, .wxyz
        return "vortexhub." + "".join(k[0] for k in field_names(name, shape, frame))
    return f"vortexhub.{layout}"


def json_schema(name: str, shape: tuple[int, ...], frame: str | None = None) -> dict:
    """JSON schema of a signal's messages (units and frames are in the channel metadata)."""
    layout = layout_of(name, shape, frame)
    num = {"type": ["number", "null"]}
    if layout == "health":
        props = {"value": {"type": "integer"}, "status": {"type": "string"}}
    elif layout == "value":
        props = {"value": num}
    elif layout == "fields":
        props = {k: num for k in field_names(name, shape, frame)}
    elif layout == "values":
        props = {"values": {"type": "array"}}
    else:
        props = {"shape": {"type": "array", "items": {"type": "integer"}},
                 "values": {"type": "array"}}
    return {"title": schema_name(name, shape, frame), "type": "object", "properties": props}


# ------------------------------------------------------------------------ viewer frame
def quat_mul(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Hamilton product of scalar-first quaternions ``p * q``."""
    pw, px, py, pz = p
    qw, qx, qy, qz = q
    return np.array([pw * qw - px * qx - py * qy - pz * qz,
                     pw * qx + px * qw + py * qz - pz * qy,
                     pw * qy - px * qz + py * qw + pz * qx,
                     pw * qz + px * qy - py * qx + pz * qw])


def n_to_view(v_N: np.ndarray) -> np.ndarray:
    """NED vectors (..., 3) to the z-up viewer frame (exact: a swap and a sign)."""
    v_N = np.asarray(v_N, dtype=float)
    return np.stack([v_N[..., 1], v_N[..., 0], -v_N[..., 2]], axis=-1)


def view_to_n(v_V: np.ndarray) -> np.ndarray:
    """Inverse of :func:`n_to_view` (the map is its own inverse)."""
    return n_to_view(v_V)


def _stamp(t_ns: int) -> dict:
    return {"sec": int(t_ns) // 1_000_000_000, "nsec": int(t_ns) % 1_000_000_000}


def frame_transform(t_ns: int, position_N: np.ndarray, q_NB: np.ndarray) -> dict:
    """``foxglove.FrameTransform`` world -> vehicle (FLU) from the NED pose."""
    p = n_to_view(position_N)
    q = quat_mul(quat_mul(Q_VN, np.asarray(q_NB, dtype=float)), Q_BF)
    return {"timestamp": _stamp(t_ns), "parent_frame_id": VIEW_FRAME,
            "child_frame_id": VEHICLE_FRAME,
            "translation": {"x": float(p[0]), "y": float(p[1]), "z": float(p[2])},
            "rotation": {"x": float(q[1]), "y": float(q[2]), "z": float(q[3]),
                         "w": float(q[0])}}


PARTICLE_FIELDS = ["x", "y", "z", "gamma_norm", "sigma", "gamma_x", "gamma_y", "gamma_z"]
_FLOAT64 = 8  # foxglove.NumericType


def point_cloud(t_ns: int, particles: np.ndarray) -> dict:
    """``foxglove.PointCloud`` of particle rows (x, y, z, Gx, Gy, Gz, sigma) in frame N.

    Points are float64 in the viewer frame: position, |Gamma| [m^3/s], sigma [m] and the
    Gamma components, so coloring by ``gamma_norm`` or ``sigma`` works in Foxglove and the
    rows convert back to N exactly.
    """
    p = np.asarray(particles, dtype=float).reshape(-1, 7)
    pos = n_to_view(p[:, 0:3])
    gam = n_to_view(p[:, 3:6])
    packed = np.column_stack([pos, np.linalg.norm(p[:, 3:6], axis=1), p[:, 6], gam])
    data = np.ascontiguousarray(packed, dtype="<f8").tobytes()
    return {"timestamp": _stamp(t_ns), "frame_id": VIEW_FRAME,
            "pose": {"position": {"x": 0.0, "y": 0.0, "z": 0.0},
                     "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}},
            "point_stride": 8 * len(PARTICLE_FIELDS),
            "fields": [{"name": n, "offset": 8 * i, "type": _FLOAT64}
                       for i, n in enumerate(PARTICLE_FIELDS)],
            "data": base64.b64encode(data).decode("ascii")}


def particles_from_cloud(msg: dict) -> np.ndarray:
    """Inverse of :func:`point_cloud`: rows (x, y, z, Gx, Gy, Gz, sigma) in frame N."""
    names = [f["name"] for f in msg["fields"]]
    stride = msg["point_stride"] // 8
    raw = np.frombuffer(base64.b64decode(msg["data"]), dtype="<f8").reshape(-1, stride)
    col = {n: raw[:, f["offset"] // 8] for n, f in zip(names, msg["fields"], strict=True)}
    pos = view_to_n(np.column_stack([col["x"], col["y"], col["z"]]))
    gam = view_to_n(np.column_stack([col["gamma_x"], col["gamma_y"], col["gamma_z"]]))
    return np.column_stack([pos, gam, col["sigma"]]).reshape(-1, 7)


def scene_lines(t_ns: int, segments_N: np.ndarray) -> dict:
    """``foxglove.SceneUpdate`` with one LINE_LIST of bound-vortex segments (n, 2, 3) in N."""
    seg = n_to_view(np.asarray(segments_N, dtype=float).reshape(-1, 2, 3)).reshape(-1, 3)
    points = [{"x": x, "y": y, "z": z} for x, y, z in seg.tolist()]
    ident = {"position": {"x": 0.0, "y": 0.0, "z": 0.0},
             "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}}
    line = {"type": 2, "pose": ident, "thickness": 2.0, "scale_invariant": True,
            "points": points, "color": {"r": 0.1, "g": 0.6, "b": 1.0, "a": 1.0},
            "colors": [], "indices": []}
    entity = {"timestamp": _stamp(t_ns), "frame_id": VIEW_FRAME, "id": "lifting_lines",
              "lifetime": {"sec": 0, "nsec": 0}, "frame_locked": False, "metadata": [],
              "arrows": [], "cubes": [], "spheres": [], "cylinders": [], "lines": [line],
              "triangles": [], "texts": [], "models": []}
    return {"deletions": [], "entities": [entity]}


def segments_from_scene(msg: dict) -> np.ndarray:
    """Inverse of :func:`scene_lines`: segments (n, 2, 3) in N."""
    pts = [[p["x"], p["y"], p["z"]] for p in msg["entities"][0]["lines"][0]["points"]]
    return view_to_n(np.asarray(pts, dtype=float).reshape(-1, 3)).reshape(-1, 2, 3)
