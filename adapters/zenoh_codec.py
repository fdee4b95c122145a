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
import sys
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


_LITTLE = sys.byteorder == "little"
_CODE_BY_DTYPE = {dt.newbyteorder("="): c for c, dt in DTYPES.items()}
_U16, _U32, _U8x2 = struct.Struct("<H"), struct.Struct("<I"), struct.Struct("<BB")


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
    if arr.dtype.newbyteorder("=") not in _CODE_BY_DTYPE:
        raise TypeError(f"value '{name}': dtype {arr.dtype} cannot be sent (protocol dtypes: "
                        f"{', '.join(sorted(dt.name for dt in DTYPES.values()))})")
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
    values = values or {}
    parts = [MAGIC, struct.pack("<HI", PROTOCOL_VERSION, len(head)), head,
             _U32.pack(len(values))]
    for name, value in values.items():
        raw_name = str(name).encode()
        if len(raw_name) > MAX_NAME:
            raise TypeError(f"value name of {len(raw_name)} bytes (at most {MAX_NAME})")
        if isinstance(value, str):
            raw = value.encode()
            parts.append(struct.pack(f"<H{len(raw_name)}sBI", len(raw_name), raw_name,
                                     TAG_STRING, len(raw)))
            parts.append(raw)
            continue
        arr = _as_array(name, value)
        code = _CODE_BY_DTYPE[arr.dtype.newbyteorder("=")]
        parts.append(struct.pack(f"<H{len(raw_name)}sBBB{arr.ndim}Q", len(raw_name), raw_name,
                                 TAG_ARRAY, code, arr.ndim, *arr.shape))
        order = arr.dtype.byteorder
        if not (arr.flags.c_contiguous and (order in "<|" or (order == "=" and _LITTLE))):
            arr = np.ascontiguousarray(arr, dtype=DTYPES[code])
        parts.append(arr.tobytes())
    return b"".join(parts)


def _truncated(data: bytes, pos: int, n: int, what: str) -> DecodeError:
    return DecodeError(f"truncated message: {what} needs {n} bytes at offset {pos}, "
                       f"{len(data) - pos} left")


def decode(data: bytes | bytearray | memoryview) -> Message:
    """Decode one message; arrays are read-only views of ``data`` where aligned.

    Raises
    ------
    DecodeError
        For a wrong magic or version, a truncated or oversized field, an unknown tag or dtype
        code, a duplicate name, invalid UTF-8 or JSON, or bytes after the last value.
    """
    data = data if isinstance(data, bytes) else bytes(data)
    if 0 + 10 > len(data):
        raise _truncated(data, 0, 10, "magic, version and header length")
    if data[:4] != MAGIC:
        raise DecodeError("not a vortexhub message (magic is not b'VXHB')")
    version, n_head = struct.unpack_from("<HI", data, 4)
    if version != PROTOCOL_VERSION:
        raise DecodeError(f"protocol version {version}, this side speaks {PROTOCOL_VERSION}")
    if n_head > MAX_HEADER:
        raise DecodeError(f"header of {n_head} bytes (at most {MAX_HEADER})")
    if 10 + n_head + 4 > len(data):
        raise _truncated(data, 10, n_head + 4, "header and value count")
    try:
        header = json.loads(data[10:10 + n_head].decode())
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise DecodeError(f"header is not UTF-8 JSON: {exc}") from None
    if not isinstance(header, dict):
        raise DecodeError("header is not a JSON object")
    pos = 10 + n_head
    (count,) = _U32.unpack_from(data, pos)
    pos += 4
    values: dict[str, Any] = {}
    for i in range(count):
        at = pos
        if pos + 2 > len(data):
            raise _truncated(data, pos, 2, f"name length of value {i}")
        (n_name,) = _U16.unpack_from(data, pos)
        if pos + 2 + n_name + 1 > len(data):
            raise _truncated(data, pos + 2, n_name + 1, f"name and tag of value {i}")
        try:
            name = data[pos + 2:pos + 2 + n_name].decode()
        except UnicodeDecodeError:
            raise DecodeError(f"value {i} at offset {at}: name is not UTF-8") from None
        if name in values:
            raise DecodeError(f"value '{name}' appears twice")
        pos += 2 + n_name
        tag = data[pos]
        pos += 1
        if tag == TAG_STRING:
            if pos + 4 > len(data):
                raise _truncated(data, pos, 4, f"length of string '{name}'")
            (n,) = _U32.unpack_from(data, pos)
            if pos + 4 + n > len(data):
                raise _truncated(data, pos + 4, n, f"string '{name}'")
            try:
                values[name] = data[pos + 4:pos + 4 + n].decode()
            except UnicodeDecodeError:
                raise DecodeError(f"string '{name}' is not UTF-8") from None
            pos += 4 + n
        elif tag == TAG_ARRAY:
            if pos + 2 > len(data):
                raise _truncated(data, pos, 2, f"dtype and ndim of '{name}'")
            code, ndim = _U8x2.unpack_from(data, pos)
            pos += 2
            if code not in DTYPES:
                raise DecodeError(f"array '{name}': unknown dtype code {code}")
            if ndim > MAX_NDIM:
                raise DecodeError(f"array '{name}': {ndim} dimensions (at most {MAX_NDIM})")
            if pos + 8 * ndim > len(data):
                raise _truncated(data, pos, 8 * ndim, f"shape of '{name}'")
            shape = struct.unpack_from(f"<{ndim}Q", data, pos)
            pos += 8 * ndim
            dt = DTYPES[code]
            size = 1
            for n in shape:
                size *= n
            nbytes = size * dt.itemsize
            if pos + nbytes > len(data):
                raise _truncated(data, pos, nbytes, f"data of '{name}' {tuple(shape)} {dt.name}")
            arr = np.frombuffer(data, dtype=dt, count=size, offset=pos).reshape(shape)
            values[name] = arr if _LITTLE else arr.astype(dt.newbyteorder("="))
            pos += nbytes
        else:
            raise DecodeError(f"value '{name}' at offset {at}: unknown tag {tag}")
    if pos != len(data):
        raise DecodeError(f"{len(data) - pos} bytes after the last value")
    return Message(header, values)
