"""The MCAP adapter: writing, reading back, CRC validation and recovery of cut files.

The independent reference is the ``mcap`` package's own readers (``make_reader`` with
``validate_crcs=True``, and the linear ``StreamReader``), which share no code with our
recovery path beyond record parsing.
"""

import json

import pytest
from mcap.exceptions import McapError
from mcap.reader import make_reader

from vortexhub.adapters.mcap import McapFile, McapWriter, validate


def _write(path, n=3000, chunk_size=2048, compression="zstd"):
    sizes = []  # file size after each message: where a kill could leave the file
    with McapWriter(path, chunk_size=chunk_size, compression=compression) as w:
        sid = w.add_schema("S", {"type": "object"})
        a = w.add_channel("/a", sid, {"unit": "N"})
        b = w.add_channel("/b", sid, {"unit": "m"})
        for i in range(n):
            w.write_json(a, 1000 * i, {"value": i})
            if i % 3 == 0:
                w.write_json(b, 1000 * i, {"value": -i})
            sizes.append(path.stat().st_size)
        w.add_metadata("meta", {"k": "v"})
        w.add_attachment("x.json", b'{"a": 1}')
    return sizes


@pytest.mark.parametrize("compression", ["zstd", "lz4", "none"])
def test_write_and_read_back_through_the_mcap_package(tmp_path, compression):
    path = tmp_path / "f.mcap"
    _write(path, compression=compression)
    assert validate(path) == 3000 + 1000
    with open(path, "rb") as fh:
        reader = make_reader(fh, validate_crcs=True)
        got = [(c.topic, m.log_time, json.loads(m.data)["value"])
               for _, c, m in reader.iter_messages()]
        assert {c.topic: dict(c.metadata) for c in reader.get_summary().channels.values()} == {
            "/a": {"unit": "N"}, "/b": {"unit": "m"}}
    assert [g for g in got if g[0] == "/a"] == [("/a", 1000 * i, i) for i in range(3000)]
    f = McapFile(path)
    assert f.complete and f.recovery_error == ""
    assert (f.channels["/b"].count, f.channels["/b"].start_ns, f.channels["/b"].end_ns) == (
        1000, 0, 2_997_000)
    assert f.metadata() == {"meta": {"k": "v"}}
    assert f.attachments() == {"x.json": ("application/json", b'{"a": 1}')}
    sl = f.read_json("/a", start_ns=5000, end_ns=8000)["/a"]
    assert [t for t, _ in sl] == [5000, 6000, 7000, 8000]


def test_corrupted_chunk_fails_crc_validation(tmp_path):
    path = tmp_path / "f.mcap"
    _write(path, compression="none")
    data = bytearray(path.read_bytes())
    i = data.index(b'{"value":1234}')
    data[i + 10] = ord("5")  # same length, different content
    path.write_bytes(bytes(data))
    with pytest.raises((McapError, ValueError), match="CRC|crc"):
        validate(path)


def test_corrupted_summary_fails_the_footer_crc(tmp_path):
    path = tmp_path / "f.mcap"
    _write(path, compression="none")
    data = bytearray(path.read_bytes())
    i = data.rindex(b"unit")  # channel metadata, repeated in the summary section
    data[i] = ord("U")
    path.write_bytes(bytes(data))
    with pytest.raises(McapError, match="summary CRC"):
        validate(path)


def test_cut_file_recovers_every_complete_chunk(tmp_path):
    path = tmp_path / "f.mcap"
    sizes = _write(path, n=1500)
    full = path.read_bytes()
    # Sizes at which a chunk had just been handed to the OS: a kill there loses nothing
    # written before; a kill later (mid-chunk, in memory) loses only the chunk in progress.
    boundaries = sorted({s for s in sizes if s > sizes[0]})
    assert len(boundaries) > 5
    for cut in [boundaries[0], boundaries[len(boundaries) // 2], boundaries[-1]]:
        cut_path = tmp_path / f"cut{cut}.mcap"
        cut_path.write_bytes(full[:cut])
        # /a messages on disk: up to the one after which the file reached this size
        n_written = next(i for i, s in enumerate(sizes) if s >= cut) + 1
        f = McapFile(cut_path)
        assert not f.complete and f.recovery_error
        rec = f.read_json("/a")["/a"]
        # every message of /a up to the last one in a finished chunk, in order, none invented
        assert [v["value"] for _, v in rec] == list(range(len(rec)))
        assert len(rec) == n_written
    # a cut in the middle of the next chunk: the torn chunk is dropped, the ones before kept
    clean, torn = tmp_path / "clean.mcap", tmp_path / "torn.mcap"
    clean.write_bytes(full[:boundaries[3]])
    torn.write_bytes(full[:boundaries[3] + 50])
    assert McapFile(torn).read_json("/a") == McapFile(clean).read_json("/a")
    with pytest.raises((McapError, ValueError)):
        validate(torn)


def test_bad_arguments_are_reported(tmp_path):
    with pytest.raises(ValueError, match="compression 'gzip'"):
        McapWriter(tmp_path / "f.mcap", compression="gzip")
    with pytest.raises(FileNotFoundError, match="no such MCAP file"):
        McapFile(tmp_path / "missing.mcap")
