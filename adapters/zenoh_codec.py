"""The binary encoding of vortexhub messages on Zenoh (protocol version 1).

One message is a JSON header (metadata: the operation, the tick, a status) and a list of named
values (numpy arrays of any shape, scalars as 0-d arrays, strings). Every integer is
little-endian; the layout, written so that a peer in another language can implement it::

    offset  size      field
    0       4         magic  b"VXHB"
    4       2         u16    protocol version (1)
    6       4         u32    H, length of the header
    10      H         header UTF-8 JSON object (may be "{}")
    10+H    4         u32    N, number of values
    ...               N values, each:
                        u16 L, name length; L bytes UTF-8 name (unique in the message)
                        u8  tag: 1 array, 2 string
                        tag 1: u8 dtype code (DTYPES below); u8 ndim (<= 32);
                               ndim x u64 dimensions; prod(dims) * itemsize bytes of data,
                               C order (row major), little-endian
                        tag 2: u32 length; that many bytes of UTF-8
    nothing may follow the last value

A scalar is an array with ``ndim = 0`` (one element). Python ``bool``/``int``/``float``/
``complex`` are sent as 0-d ``bool``/``int64``/``float64``/``complex128`` arrays. Decoding
checks every length against the bytes present and the limits below and raises
:class:`DecodeError` saying what is wrong and at which offset. ``docs/remote.md`` is the
user-facing copy of this layout.
"""

from __future__ import annotations

import json
import struct
from collections.abc import Mapping
from typing import Any

import numpy as np

__all__ = ["DTYPES", "MAGIC", "MAX_HEADER", "MAX_NDIM", "PROTOCOL_VERSION", "DecodeError",
           "Message", "decode", "encode"]

MAGIC = b"VXHB"
PROTOCOL_VERSION = 1
MAX_NDIM = 32
MAX_HEADER = 1 << 20          # [bytes] the JSON header
MAX_NAME = 1024               # [bytes] a value's name
TAG_ARRAY, TAG_STRING = 1, 2

#: dtype code -> numpy dtype (little-endian); the codes are part of the protocol
DTYPES: dict[int, np.dtype] = {code: np.dtype(name).newbyteorder("<") for code, name in {
    1: "bool", 2: "int8", 3: "int16", 4: "int32", 5: "int64", 6: "uint8", 7: "uint16",
    8: "uint32", 9: "uint64", 10: "float16", 11: "float32", 12: "float64", 13: "complex64",
    14: "complex128"}.items()}
_CODE_OF = {np.dtype(dt).name: c for c, dt in DTYPES.items()}


class DecodeError(ValueError):
    """Bytes that are not a valid message of this protocol (what is wrong, and where)."""


class Message:
    """A decoded message: ``header`` (dict) and ``values`` (name -> array or str).

    Parameters
    ----------
    header : Mapping
        JSON-serialisable metadata.
    values : Mapping
        Named numpy arrays (or scalars, converted) and strings.
    """

    __slots__ = ("header", "values")

    def __init__(self, header: Mapping[str, Any] | None = None,
                 values: Mapping[str, Any] | None = None):
        self.header = dict(header or {})
        self.values = dict(values or {})

    def __repr__(self) -> str:
        return f"Message({self.header!r}, {sorted(self.values)!r})"


def _as_array(name: str, value: Any) -> np.ndarray:
    """A value as an array of a protocol dtype (Python scalars to their 64-bit dtypes)."""
    if isinstance(value, bool):
        return np.asarray(value, dtype=np.bool_)
    if isinstance(value, int):
        return np.asarray(value, dtype=np.int64)
    if isinstance(value, float):
        return np.asarray(value, dtype=np.float64)
    if isinstance(value, complex):
        return np.asarray(value, dtype=np.complex128)
    arr = np.asarray(value)
    if arr.dtype.name not in _CODE_OF:
        raise TypeError(f"value '{name}': dtype {arr.dtype} cannot be sent (protocol dtypes: "
                        f"{', '.join(sorted(_CODE_OF))})")
    if arr.ndim > MAX_NDIM:
        raise TypeError(f"value '{name}': {arr.ndim} dimensions (at most {MAX_NDIM})")
    return arr


def encode(header: Mapping[str, Any] | None = None,
           values: Mapping[str, Any] | None = None) -> bytes:
    """Encode a header and named values into one message (layout in the module docstring).

    Raises
    ------
    TypeError
        For a value of a dtype the protocol has no code for, or a header that is not JSON.
    """
    head = json.dumps(dict(header or {}), separators=(",", ":"), allow_nan=False).encode()
    if len(head) > MAX_HEADER:
        raise TypeError(f"header of {len(head)} bytes (at most {MAX_HEADER})")
    values = dict(values or {})
    parts = [MAGIC, struct.pack("<HI", PROTOCOL_VERSION, len(head)), head,
             struct.pack("<I", len(values))]
    for name, value in values.items():
        raw_name = str(name).encode()
        if len(raw_name) > MAX_NAME:
            raise TypeError(f"value name of {len(raw_name)} bytes (at most {MAX_NAME})")
        parts.append(struct.pack("<H", len(raw_name)) + raw_name)
        if isinstance(value, str):
            raw = value.encode()
            parts.append(struct.pack("<BI", TAG_STRING, len(raw)) + raw)
            continue
        arr = _as_array(name, value)
        code = _CODE_OF[arr.dtype.name]
        parts.append(struct.pack(f"<BBB{arr.ndim}Q", TAG_ARRAY, code, arr.ndim, *arr.shape))
        parts.append(np.ascontiguousarray(arr, dtype=DTYPES[code]).tobytes())
    return b"".join(parts)


class _Reader:
    """Bounds-checked reading of a message's bytes."""

    def __init__(self, data: bytes):
        self.data = memoryview(data)
        self.pos = 0

    def take(self, n: int, what: str) -> memoryview:
        if n < 0 or self.pos + n > len(self.data):
            raise DecodeError(f"truncated message: {what} needs {n} bytes at offset "
                              f"{self.pos}, {len(self.data) - self.pos} left")
        out = self.data[self.pos:self.pos + n]
        self.pos += n
        return out

    def unpack(self, fmt: str, what: str) -> tuple:
        return struct.unpack(fmt, self.take(struct.calcsize(fmt), what))


def decode(data: bytes | bytearray | memoryview) -> Message:
    """Decode one message; arrays are read-only views of ``data`` where aligned.

    Raises
    ------
    DecodeError
        For a wrong magic or version, a truncated or oversized field, an unknown tag or dtype
        code, a duplicate name, invalid UTF-8 or JSON, or bytes after the last value.
    """
    r = _Reader(bytes(data) if not isinstance(data, bytes) else data)
    if bytes(r.take(4, "magic")) != MAGIC:
        raise DecodeError("not a vortexhub message (magic is not b'VXHB')")
    version, n_head = r.unpack("<HI", "version and header length")
    if version != PROTOCOL_VERSION:
        raise DecodeError(f"protocol version {version}, this side speaks {PROTOCOL_VERSION}")
    if n_head > MAX_HEADER:
        raise DecodeError(f"header of {n_head} bytes (at most {MAX_HEADER})")
    try:
        header = json.loads(bytes(r.take(n_head, "header")).decode())
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise DecodeError(f"header is not UTF-8 JSON: {exc}") from None
    if not isinstance(header, dict):
        raise DecodeError("header is not a JSON object")
    (count,) = r.unpack("<I", "value count")
    values: dict[str, Any] = {}
    for i in range(count):
        at = r.pos
        (n_name,) = r.unpack("<H", f"name length of value {i}")
        try:
            name = bytes(r.take(n_name, f"name of value {i}")).decode()
        except UnicodeDecodeError:
            raise DecodeError(f"value {i} at offset {at}: name is not UTF-8") from None
        if name in values:
            raise DecodeError(f"value '{name}' appears twice")
        (tag,) = r.unpack("<B", f"tag of '{name}'")
        if tag == TAG_STRING:
            (n,) = r.unpack("<I", f"length of string '{name}'")
            try:
                values[name] = bytes(r.take(n, f"string '{name}'")).decode()
            except UnicodeDecodeError:
                raise DecodeError(f"string '{name}' is not UTF-8") from None
        elif tag == TAG_ARRAY:
            code, ndim = r.unpack("<BB", f"dtype and ndim of '{name}'")
            if code not in DTYPES:
                raise DecodeError(f"array '{name}': unknown dtype code {code}")
            if ndim > MAX_NDIM:
                raise DecodeError(f"array '{name}': {ndim} dimensions (at most {MAX_NDIM})")
            shape = r.unpack(f"<{ndim}Q", f"shape of '{name}'")
            dt = DTYPES[code]
            size = int(np.prod(shape, dtype=object)) if ndim else 1
            raw = r.take(size * dt.itemsize, f"data of '{name}' {tuple(shape)} {dt.name}")
            arr = np.frombuffer(raw, dtype=dt).reshape(shape)
            values[name] = arr.astype(dt.newbyteorder("="), copy=False)
        else:
            raise DecodeError(f"value '{name}' at offset {at}: unknown tag {tag}")
    if r.pos != len(r.data):
        raise DecodeError(f"{len(r.data) - r.pos} bytes after the last value")
    return Message(header, values)
