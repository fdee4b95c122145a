"""Write the crafted MCAP corpus of ``tests/data/bad_mcap`` (issue 18, replay hardening).

``python tests/data/bad_mcap/make_corpus.py`` writes ``good.mcap`` (a real logger file of a
small bus run: two signals, the health channels, metadata and attachments, 1 KiB zstd chunks)
and ``truncated_ok.mcap`` (the same cut mid-file, as a killed run leaves it: readable), then
one file per way of breaking it, each named for what it breaks. ``vortexhub replay FILE
--csv '*'`` must refuse each of the broken ones with exit 2 and one line
(``tests/integration/test_reliability_replay.py``). The files are committed; this script
says how each was made and rewrites them all.
"""

from __future__ import annotations

import struct
import sys
import tempfile
import zlib
from collections.abc import Callable
from pathlib import Path

import lz4.frame
import numpy as np
import zstandard

HERE = Path(__file__).resolve().parent
MAGIC = b"\x89MCAP0\r\n"
CHANNEL, MESSAGE, CHUNK, MESSAGE_INDEX, CHUNK_INDEX, METADATA, STATISTICS, FOOTER = (
    0x04, 0x05, 0x06, 0x07, 0x08, 0x0C, 0x0B, 0x02)


def good_file(path: Path) -> None:
    """A real log: a bus run of 40 ticks with the MCAP logger, 1 KiB chunks."""
    from vortexhub.core.bus import Bus, Plugin, PluginSpec, Signal
    from vortexhub.plugins.mcap.logger import McapLogger

    class Source(Plugin):
        def spec(self):
            return PluginSpec(outputs=[Signal("src/x", "m"), Signal("src/v", "m/s", (3,),
                                                                   frame="N")],
                              feedthrough=False)

        def initialize(self, t_ns):
            self.k = 0

        def get_outputs(self):
            return {"src/x": 0.5 * self.k, "src/v": np.array([1.0, 2.0, 3.0]) * self.k}

        def do_step(self, t_ns, dt_ns):
            self.k += 1

    with tempfile.TemporaryDirectory() as tmp:
        log = McapLogger("log", {"chunk_size": 1024})
        Bus([Source("src"), log], 1_000_000, 40, run_dir=Path(tmp)).run(
            before_finalize=lambda r: log.on_summary({"status": r.status.name, "x": 1}))
        path.write_bytes((Path(tmp) / "run.mcap").read_bytes())


# ------------------------------------------------------------------ records
def records(data: bytes) -> list[list]:
    """Top-level records ``[opcode, body]`` of a well-formed file (after the magic)."""
    out, pos = [], 8
    while pos < len(data) - 8:
        op, n = struct.unpack_from("<BQ", data, pos)
        out.append([op, bytearray(data[pos + 9:pos + 9 + n])])
        pos += 9 + n
    return out


def join(recs: list[list], closed: bool = True) -> bytes:
    """The file of ``recs``; a record with a third item is written with that length field."""
    body = b"".join(struct.pack("<BQ", r[0], r[2] if len(r) > 2 else len(r[1])) + bytes(r[1])
                    for r in recs)
    return MAGIC + body + (MAGIC if closed else b"")


def first(recs: list[list], op: int, nth: int = 0) -> list:
    return [r for r in recs if r[0] == op][nth]


def chunk_parts(body: bytes) -> dict:
    t0, t1, usize, crc, clen = struct.unpack_from("<QQQII", body, 0)
    kind = bytes(body[32:32 + clen])
    (dlen,) = struct.unpack_from("<Q", body, 32 + clen)
    return {"t0": t0, "t1": t1, "usize": usize, "crc": crc, "kind": kind,
            "dlen": dlen, "data": bytes(body[40 + clen:])}


def chunk_body(p: dict) -> bytearray:
    return bytearray(struct.pack("<QQQII", p["t0"], p["t1"], p["usize"], p["crc"],
                                 len(p["kind"])) + p["kind"] + struct.pack("<Q", p["dlen"])
                     + p["data"])


def rebuilt(raw: bytes, p: dict) -> bytearray:
    """The chunk ``p`` holding ``raw`` (zstd), sizes and CRC made consistent, its compressed
    data padded with a zstd skippable frame to the old length (so that no offset moves)."""
    for level in range(1, 20):
        data = zstandard.ZstdCompressor(level=level).compress(raw)
        pad = p["dlen"] - len(data)
        if pad >= 8:
            data += struct.pack("<II", 0x184D2A50, pad - 8) + b"\0" * (pad - 8)
            break
    else:
        raise RuntimeError("cannot fit the edited chunk in the old length")
    return chunk_body({**p, "usize": len(raw), "crc": zlib.crc32(raw), "kind": b"zstd",
                       "dlen": len(data), "data": data})


def inner(p: dict) -> bytes:
    return zstandard.ZstdDecompressor().decompress(p["data"], max_output_size=p["usize"])


def with_chunk(edit: Callable[[dict], dict | bytearray]) -> Callable[[list], list]:
    def apply(recs):
        ch = first(recs, CHUNK)
        out = edit(chunk_parts(ch[1]))
        ch[1] = out if isinstance(out, bytearray) else chunk_body(out)
        return recs
    return apply


def with_inner(edit: Callable[[bytes], bytes]) -> Callable[[list], list]:
    """Change the first chunk's records (same length: offsets and indexes stay right)."""
    def apply(recs):
        ch = first(recs, CHUNK)
        p = chunk_parts(ch[1])
        raw = inner(p)
        new = edit(raw)
        assert len(new) == len(raw)
        ch[1] = rebuilt(new, p)
        return recs
    return apply


def fix_summary_crc(data: bytes) -> bytes:
    """``data`` with the footer's summary CRC recomputed (after an edit of the summary)."""
    out = bytearray(data)
    foot = len(out) - 8 - 29
    (start,) = struct.unpack_from("<Q", out, foot + 9)
    struct.pack_into("<I", out, foot + 9 + 16, zlib.crc32(bytes(out[start:foot + 9 + 16])))
    return bytes(out)


def first_message_at(raw: bytes) -> int:
    pos = 0
    while True:
        op, n = struct.unpack_from("<BQ", raw, pos)
        if op == MESSAGE:
            return pos
        pos += 9 + n


def set_u64(op: int, offset: int, value: Callable[[int], int], nth: int = 0):
    def apply(recs):
        r = first(recs, op, nth)
        old = struct.unpack_from("<Q", r[1], offset)[0]
        struct.pack_into("<Q", r[1], offset, value(old))
        return recs
    return apply


def bomb(kind: bytes, declared: Callable[[int], int], size: int = 64 << 20):
    def edit(p):
        zeros = b"\0" * size
        data = (zstandard.ZstdCompressor(level=19).compress(zeros) if kind == b"zstd"
                else lz4.frame.compress(zeros, compression_level=16))
        return {**p, "kind": kind, "usize": declared(size), "crc": 0, "dlen": len(data),
                "data": data}
    return with_chunk(edit)


def non_json(raw: bytes) -> bytes:
    pos = first_message_at(raw)
    n = struct.unpack_from("<Q", raw, pos + 1)[0]
    start = pos + 9 + 22
    return raw[:start] + b"\xff" * (n - 22) + raw[pos + 9 + n:]


def other_channel(raw: bytes) -> bytes:
    pos = first_message_at(raw)
    return raw[:pos + 9] + struct.pack("<H", 999) + raw[pos + 11:]


def flip(op: int, at: Callable[[bytearray], int], nth: int = 0):
    def apply(recs):
        r = first(recs, op, nth)[1]
        r[at(r)] ^= 0xFF
        return recs
    return apply


def metadata_not_utf8(recs):
    r = first(recs, METADATA)[1]
    i = r.index(b"case")
    r[i] = 0xFF
    return recs


def set_u64_raw(recs, op, length):
    """The first record of ``op`` written with the length field ``length`` (body kept)."""
    first(recs, op).append(length)
    return recs


CASES: dict[str, Callable[[bytes], bytes]] = {
    "empty": lambda g: b"",
    "magic_only": lambda g: MAGIC,
    "png_header": lambda g: b"\x89PNG\r\n\x1a\n" + b"\0" * 64,
    "text": lambda g: b"this is not a log\n",
    "magic_then_garbage": lambda g: MAGIC + np.random.default_rng(1).bytes(2048) + MAGIC,
    "record_length_oversized": lambda g: join(set_u64_raw(records(g), CHUNK, 2**62)),
    "header_length_oversized": lambda g: MAGIC + struct.pack("<BQ", 1, 2**60) + g[17:],
    "truncated_then_closed": lambda g: g[:len(g) // 2] + MAGIC,
    "chunk_data_flipped": lambda g: join(flip(CHUNK, lambda b: len(b) - 20)(records(g))),
    "chunk_crc_wrong": lambda g: join(flip(CHUNK, lambda b: 24)(records(g))),
    "chunk_declares_1tib": lambda g: join(with_chunk(lambda p: {**p, "usize": 2**40})(
        records(g))),
    "chunk_declares_more_than_inside": lambda g: join(with_chunk(
        lambda p: {**p, "usize": p["usize"] + 100})(records(g))),
    "zstd_bomb_declared_small": lambda g: join(bomb(b"zstd", lambda n: 4096)(records(g))),
    "zstd_bomb_ratio": lambda g: join(bomb(b"zstd", lambda n: n)(records(g))),
    "lz4_bomb_declared_small": lambda g: join(bomb(b"lz4", lambda n: 4096, 16 << 20)(
        records(g))),
    "unknown_compression": lambda g: join(with_chunk(lambda p: {**p, "kind": b"brotli"})(
        records(g))),
    "compression_name_huge": lambda g: join(flip(CHUNK, lambda b: 31)(records(g))),
    "chunk_data_length_wrong": lambda g: join(with_chunk(
        lambda p: {**p, "dlen": p["dlen"] + 5})(records(g))),
    "message_index_offset_wrong": lambda g: join(set_u64(MESSAGE_INDEX, 6 + 8,
                                                         lambda v: v + 1)(records(g))),
    "message_index_time_wrong": lambda g: join(set_u64(MESSAGE_INDEX, 6,
                                                       lambda v: v + 7)(records(g))),
    "chunk_index_points_nowhere": lambda g: fix_summary_crc(join(set_u64(
        CHUNK_INDEX, 16, lambda v: v + 3)(records(g)))),
    "statistics_count_wrong": lambda g: fix_summary_crc(join(set_u64(
        STATISTICS, 0, lambda v: v + 1)(records(g)))),
    "footer_summary_start_wrong": lambda g: join(set_u64(FOOTER, 0, lambda v: v - 3)(
        records(g))),
    "summary_crc_wrong": lambda g: join(flip(FOOTER, lambda b: 17)(records(g))),
    "message_on_undefined_channel": lambda g: join(with_inner(other_channel)(records(g))),
    "message_payload_not_json": lambda g: join(with_inner(non_json)(records(g))),
    "metadata_not_utf8": lambda g: join(metadata_not_utf8(records(g))),
    "nul_in_signal_name": lambda g: fix_summary_crc(g.replace(b"src/x", b"sr\0/x")),
    "footer_summary_start_past_end": lambda g: fix_summary_crc(join(set_u64(
        FOOTER, 0, lambda v: 2**40)(records(g)))),
}


def main(folder: Path = HERE) -> list[Path]:
    folder.mkdir(parents=True, exist_ok=True)
    good = folder / "good.mcap"
    good_file(good)
    g = good.read_bytes()
    (folder / "truncated_ok.mcap").write_bytes(g[:int(len(g) * 0.6)])
    written = []
    for name, make in CASES.items():
        path = folder / f"{name}.mcap"
        path.write_bytes(make(g))
        written.append(path)
    return written


if __name__ == "__main__":
    for p in main(Path(sys.argv[1]) if len(sys.argv) > 1 else HERE):
        print(f"{p.stat().st_size:>9,}  {p.name}")
