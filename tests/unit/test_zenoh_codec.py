"""The binary encoding of bus values (adapters/zenoh_codec.py, protocol version 1).

Reference: the layout in the module docstring (docs/remote.md). Round trips are exact (bytes
compared: tolerance 0, NaN payloads included); malformed bytes raise DecodeError, never
another exception.
"""

from __future__ import annotations

import struct

import hypothesis.extra.numpy as hnp
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from vortexhub.adapters.zenoh_codec import (
    DTYPES,
    MAGIC,
    PROTOCOL_VERSION,
    DecodeError,
    decode,
    encode,
)

DTYPE_LIST = [dt.newbyteorder("=") for dt in DTYPES.values()]
names = st.text(min_size=1, max_size=20)
arrays = st.sampled_from(DTYPE_LIST).flatmap(
    lambda dt: hnp.arrays(dt, hnp.array_shapes(min_dims=0, max_dims=4, min_side=0,
                                               max_side=5)))
values = st.one_of(arrays, st.text(max_size=50))


def same(a, b) -> bool:
    if isinstance(a, str):
        return a == b
    return (a.dtype == b.dtype and a.shape == b.shape
            and np.ascontiguousarray(a).tobytes() == np.ascontiguousarray(b).tobytes())


@settings(max_examples=100, deadline=None)
@given(st.dictionaries(names, values, max_size=6),
       st.dictionaries(st.text(max_size=8), st.integers(-10**12, 10**12), max_size=3))
def test_round_trip_every_dtype_and_shape(vals, header):
    msg = decode(encode(header, vals))
    assert msg.header == header
    assert set(msg.values) == set(vals)
    for k, v in vals.items():
        assert same(v, msg.values[k]), k


@pytest.mark.parametrize("dt", DTYPE_LIST, ids=lambda d: d.name)
def test_scalars_are_0d_arrays(dt):
    out = decode(encode({}, {"x": np.zeros((), dtype=dt)})).values["x"]
    assert out.shape == () and out.dtype == dt


def test_python_scalars_and_noncontiguous_arrays():
    a = np.arange(20.0).reshape(4, 5)[:, ::2]            # not C-contiguous
    m = decode(encode({"op": "x"}, {"b": True, "i": -3, "f": 2.5, "c": 1j, "a": a,
                                    "s": "Γ σ"})).values
    assert m["b"].dtype == np.bool_ and m["i"].dtype == np.int64
    assert m["f"].dtype == np.float64 and m["c"].dtype == np.complex128
    assert np.array_equal(m["a"], a) and m["s"] == "Γ σ"


def test_layout_is_the_documented_one():
    data = encode({}, {"x": np.array([1.0, 2.0])})
    assert data[:4] == MAGIC
    assert struct.unpack("<HI", data[4:10]) == (PROTOCOL_VERSION, 2)   # header "{}"
    assert data[10:12] == b"{}" and struct.unpack("<I", data[12:16]) == (1,)
    assert struct.unpack("<H", data[16:18]) == (1,) and data[18:19] == b"x"
    assert data[19:22] == bytes([1, 12, 1])                           # array, float64, 1-d
    assert struct.unpack("<Q", data[22:30]) == (2,)
    assert np.frombuffer(data[30:], "<f8").tolist() == [1.0, 2.0]


def test_unsupported_dtype_is_refused():
    with pytest.raises(TypeError, match="cannot be sent"):
        encode({}, {"o": np.array(["a"], dtype=object)})


@pytest.mark.parametrize("mutate, match", [
    (lambda b: b"XXXX" + b[4:], "magic"),
    (lambda b: b[:4] + struct.pack("<H", 9) + b[6:], "protocol version 9"),
    (lambda b: b[:-1], "truncated"),
    (lambda b: b + b"\0", "after the last value"),
    (lambda b: b[:19] + bytes([7]) + b[20:], "unknown tag 7"),
    (lambda b: b[:20] + bytes([99]) + b[21:], "unknown dtype code 99"),
    (lambda b: b[:10] + b"[]" + b[12:], "not a JSON object"),
])
def test_malformed_bytes_raise_decode_error(mutate, match):
    good = encode({}, {"x": np.array([1.0, 2.0])})
    with pytest.raises(DecodeError, match=match):
        decode(mutate(good))


@settings(max_examples=100, deadline=None)
@given(st.binary(max_size=64))
def test_random_bytes_never_crash(data):
    try:
        decode(MAGIC + data)
    except DecodeError:
        pass
