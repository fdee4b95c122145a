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
other fixed shapes          ``{"values": flat list}`` (C order)     ``/aero/wing/cl_span.values[3]``
variable shapes             ``{"shape": [..], "values": flat}``     (for scripts)
``bus/health/<plugin>``     ``{"value": int, "status": "FAILED"}``  ``/bus/health/aero.value``
==========================  ======================================  =========================

Every field has one plain JSON type (``number``, ``integer`` or ``boolean``, after the
signal's dtype), so the schemas pass the open-source Foxglove-family schema parser, which
refuses type unions and nested arrays. JSON has no NaN or infinity: a message whose value has
non-finite entries carries ``"valid": false`` and ``"nonfinite": {"index": [i, ..], "kind":
["nan" | "inf" | "-inf", ..]}`` (flat C-order indices); those entries are left out of a
named-field message (a plot shows a gap, not a number) and hold ``0.0`` in a list. The reader
puts them back exactly. A message without ``valid`` is valid. Values stay in the bus frame
(``N`` NED, ``B`` FRD); only the viewer channels below are converted.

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


NONFINITE_KINDS = ("nan", "inf", "-inf")


def _nonfinite(flat: np.ndarray) -> tuple[list[int], list[str]] | None:
    """Flat indices and kinds (``nan``, ``inf``, ``-inf``) of the non-finite entries, or None."""
    if flat.dtype.kind not in "fc" or np.isfinite(flat).all():
        return None
    idx = np.flatnonzero(~np.isfinite(flat))
    kinds = ["nan" if np.isnan(flat[i]) else ("inf" if flat[i] > 0 else "-inf") for i in idx]
    return idx.tolist(), kinds


def make_encoder(name: str, shape: tuple[int, ...], frame: str | None = None,
                 status_names: Mapping[int, str] | None = None):
    """Return ``encode(value) -> dict`` for one signal (the layout is fixed per signal).

    ``status_names`` maps a health value to its name (``{3: "FAILED"}``, from the bus's
    ``Status``); a value it does not name is written as its number. A value with NaN or
    +-inf entries gets ``"valid": false`` and ``"nonfinite": {"index": [..], "kind": [..]}``
    (flat C-order indices); its named fields are left out and its list entries hold 0.0, so
    every number in the message is a plain finite JSON number (see the module docstring).
    """
    layout = layout_of(name, shape, frame)
    if layout == "health":
        names = status_names or {}

        def enc_health(v):
            i = int(v)
            return {"value": i, "status": names.get(i, str(i))}
        return enc_health
    keys = field_names(name, shape, frame) if layout == "fields" else None

    def enc(v):
        arr = np.asarray(v)
        flat = arr.reshape(-1)
        bad = _nonfinite(flat)
        if bad is not None:
            flat = flat.copy()
            flat[bad[0]] = 0.0
        vals = flat.tolist()
        if layout == "value":
            msg = {} if bad else {"value": vals[0]}
        elif layout == "fields":
            skip = set(bad[0]) if bad else ()
            msg = {k: x for i, (k, x) in enumerate(zip(keys, vals, strict=True))
                   if i not in skip}
        elif layout == "values":
            msg = {"values": vals}
        else:
            msg = {"shape": list(arr.shape), "values": vals}
        if bad:
            msg["valid"] = False
            msg["nonfinite"] = {"index": bad[0], "kind": bad[1]}
        return msg
    return enc


def _number_text(kind: str):
    """Python scalar -> JSON text, exactly as ``json.dumps`` writes it (finite values)."""
    if kind == "b":
        return lambda x: "true" if x else "false"
    if kind in "iu":
        return lambda x: str(int(x))
    return lambda x: repr(float(x))


def make_serializer(name: str, shape: tuple[int, ...], dtype: str, frame: str | None = None,
                    status_names: Mapping[int, str] | None = None):
    """Return ``serialize(value) -> bytes``: the encoder's message as compact JSON.

    Finite scalars, named vectors and health statuses are formatted directly (several times
    faster than building a dict for ``json.dumps``); other layouts and values with non-finite
    entries go through ``json.dumps``. Both give the same text for the same value.
    """
    import json

    layout = layout_of(name, shape, frame)
    kind = np.dtype(dtype).kind
    num = _number_text(kind)
    enc = make_encoder(name, shape, frame, status_names)

    def slow(v):
        return json.dumps(enc(v), separators=(",", ":"), allow_nan=False).encode()
    if layout == "health":
        return slow
    if layout == "value":
        if kind in "fc":
            return lambda v: (('{"value":' + num(x) + "}").encode() if math.isfinite(
                x := np.asarray(v).item()) else slow(v))
        return lambda v: ('{"value":' + num(np.asarray(v).item()) + "}").encode()
    if layout == "fields":
        keys = field_names(name, shape, frame)
        template = "{" + ",".join(f'"{k}":%s' for k in keys) + "}"
        if kind in "fc":
            def fields_float(v):
                xs = np.asarray(v).tolist()
                if all(map(math.isfinite, xs)):
                    return (template % tuple(map(num, xs))).encode()
                return slow(v)
            return fields_float
        return lambda v: (template % tuple(num(x) for x in np.asarray(v).tolist())).encode()
    return slow


def decode(layout: str, obj: dict, shape: tuple[int, ...], dtype: str,
           fields: list[str] | None = None) -> np.ndarray:
    """Inverse of the encoder: a JSON message back to an array of the signal's dtype.

    ``fields`` are the field names of a ``fields`` layout (channel metadata ``fields``);
    ``nonfinite`` entries are put back as NaN, +inf or -inf. A message of the old form (lists
    nested by shape, ``null`` for a non-finite float) reads too.
    """
    bad = obj.get("nonfinite")
    if layout in ("value", "health"):
        raw, fixed = obj.get("value", 0.0), ()
    elif layout == "fields":
        raw, fixed = [obj.get(k, 0.0) for k in fields], (len(fields),)
    elif layout == "values":
        raw, fixed = obj["values"], shape
    else:
        raw, fixed = obj["values"], tuple(obj["shape"])
    kind = np.dtype(dtype).kind
    if kind in "fc":
        arr = np.array(raw, dtype=object)
        arr[arr == None] = np.nan  # noqa: E711 - JSON nulls of logs written before
        arr = arr.astype(dtype)
    else:
        arr = np.asarray(raw, dtype=dtype)
    if bad:
        arr = arr.reshape(-1).copy()
        arr[bad["index"]] = [float(k) for k in bad["kind"]]
    return arr.reshape(fixed)


def schema_name(name: str, shape: tuple[int, ...], frame: str | None = None,
                dtype: str = "float64") -> str:
    """Name of the JSON schema shared by every signal of the same layout and element type.

    ``vortexhub.value``, ``vortexhub.xyz`` ... for floats; ``.integer`` or ``.boolean``
    appended for integer and boolean signals (``vortexhub.value.boolean``).
    """
    layout = layout_of(name, shape, frame)
    if layout == "fields":  # vortexhub.xyz, .rpy, .wxyz
        base = "vortexhub." + "".join(k[0] for k in field_names(name, shape, frame))
    else:
        base = f"vortexhub.{layout}"
    elem = _element_type(dtype)
    return base if layout == "health" or elem == "number" else f"{base}.{elem}"


def _element_type(dtype: str) -> str:
    kind = np.dtype(dtype).kind
    return "boolean" if kind == "b" else "integer" if kind in "iu" else "number"


_NONFINITE_SCHEMA = {
    "type": "object", "description": "entries that are NaN or +-inf (flat C-order index)",
    "properties": {"index": {"type": "array", "items": {"type": "integer", "minimum": 0}},
                   "kind": {"type": "array", "items": {"type": "string",
                                                       "enum": list(NONFINITE_KINDS)}}}}


def json_schema(name: str, shape: tuple[int, ...], frame: str | None = None,
                dtype: str = "float64") -> dict:
    """JSON schema of a signal's messages (units and frames are in the channel metadata).

    One plain type per field (``number``, ``integer`` or ``boolean`` after the signal's dtype;
    no type unions, no nested arrays), as the open-source Foxglove-family viewers require.
    """
    layout = layout_of(name, shape, frame)
    num = {"type": _element_type(dtype)}
    if layout == "health":
        props = {"value": {"type": "integer"}, "status": {"type": "string"}}
    elif layout == "value":
        props = {"value": num}
    elif layout == "fields":
        props = {k: num for k in field_names(name, shape, frame)}
    elif layout == "values":
        props = {"values": {"type": "array", "items": num,
                            "description": f"row-major (C order), shape {list(shape)}"}}
    else:
        props = {"shape": {"type": "array", "items": {"type": "integer", "minimum": 0}},
                 "values": {"type": "array", "items": num,
                            "description": "row-major (C order), of the message's shape"}}
    if num["type"] == "number" and layout != "health":
        props["valid"] = {"type": "boolean",
                          "description": "false when some entry is NaN or +-inf"}
        props["nonfinite"] = _NONFINITE_SCHEMA
    return {"title": schema_name(name, shape, frame, dtype), "type": "object",
            "properties": props}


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


# ----------------------------------------------------------- lifting lines in the vehicle frame
LINES_STATIC, LINES_MOVING = "lifting_lines", "lifting_lines_moving"
_C_FB = np.diag([1.0, -1.0, -1.0])  # FLU from FRD (pi about x, its own inverse)


def to_vehicle(points_N: np.ndarray, position_N: np.ndarray, q_NB: np.ndarray) -> np.ndarray:
    """Points (..., 3) in N [m] to the viewer's vehicle frame F (FLU about the reference
    point): ``p_F = C_FB C_NB^T (p_N - position_N)``."""
    from vortexhub.core.kinematics.frames import dcm_from_quat

    c = _C_FB @ dcm_from_quat(np.asarray(q_NB, dtype=float)).T
    return (np.asarray(points_N, dtype=float) - np.asarray(position_N, dtype=float)) @ c.T


def from_vehicle(points_F: np.ndarray, position_N: np.ndarray, q_NB: np.ndarray) -> np.ndarray:
    """Inverse of :func:`to_vehicle`: ``p_N = position_N + C_NB C_BF p_F`` [m]."""
    from vortexhub.core.kinematics.frames import dcm_from_quat

    c = dcm_from_quat(np.asarray(q_NB, dtype=float)) @ _C_FB
    return np.asarray(points_F, dtype=float) @ c.T + np.asarray(position_N, dtype=float)


def pose_from_transform(msg: dict) -> tuple[np.ndarray, np.ndarray]:
    """Inverse of :func:`frame_transform`: ``(position_N [m], q_NB)``."""
    tr, r = msg["translation"], msg["rotation"]
    q_vf = np.array([r["w"], r["x"], r["y"], r["z"]])
    conj = np.array([1.0, -1.0, -1.0, -1.0])
    q_nb = quat_mul(quat_mul(Q_VN * conj, q_vf), Q_BF * conj)
    return view_to_n(np.array([tr["x"], tr["y"], tr["z"]])), q_nb


def _ranges(rows: np.ndarray) -> str:
    """Sorted row indices as ``a:b,c:d`` (half-open ranges)."""
    if len(rows) == 0:
        return ""
    cut = np.flatnonzero(np.diff(rows) != 1) + 1
    return ",".join(f"{g[0]}:{g[-1] + 1}" for g in np.split(rows, cut))


def _rows(text: str) -> np.ndarray:
    parts = [p.split(":") for p in text.split(",") if p]
    return np.concatenate([np.arange(int(a), int(b)) for a, b in parts] or [np.zeros(0, int)])


def vehicle_lines(t_ns: int, n: int, parts: Mapping[str, tuple[np.ndarray, np.ndarray]],
                  deletions: tuple[str, ...] = ()) -> dict:
    """``foxglove.SceneUpdate`` of lifting-line entities in the vehicle frame (frame-locked).

    Parameters
    ----------
    n : int
        Number of segments of the whole set.
    parts : mapping
        Entity id -> ``(rows, segments_F)``: row indices into the set and their segments
        (len(rows), 2, 3) in F [m]; the rows go into the entity's metadata (``rows``,
        half-open ranges ``a:b,...``) with ``n``, so that a reader puts the set back together.
    deletions : tuple of str
        Entity ids to delete first.
    """
    msg = {"deletions": [{"timestamp": _stamp(t_ns), "id": d, "type": 0} for d in deletions],
           "entities": []}
    for ident, (rows, seg) in parts.items():
        ent = scene_lines(t_ns, n_to_view(np.asarray(seg, dtype=float)))["entities"][0]
        ent.update(frame_id=VEHICLE_FRAME, id=ident, frame_locked=True,
                   metadata=[{"key": "rows", "value": _ranges(np.asarray(rows))},
                             {"key": "n", "value": str(int(n))}])
        msg["entities"].append(ent)
    return msg


def vehicle_lines_parts(msg: dict) -> tuple[list[str], dict[str, tuple[int, np.ndarray,
                                                                      np.ndarray]]]:
    """Inverse of :func:`vehicle_lines`: ``(deleted ids, {id: (n, rows, segments_F)})``."""
    parts = {}
    for ent in msg["entities"]:
        meta = {kv["key"]: kv["value"] for kv in ent["metadata"]}
        seg = n_to_view(segments_from_scene({"entities": [ent]}))  # the points are F
        parts[ent["id"]] = (int(meta["n"]), _rows(meta["rows"]), seg)
    return [d["id"] for d in msg["deletions"]], parts
