"""A structural check of an MCAP file before anything decompresses or trusts it (issue 18).

:func:`verify` walks the file's top-level records (opcode, length) without the ``mcap``
package, so that a crafted file cannot make a reader allocate or loop beyond these limits:

- every chunk: a known compression (``""``, ``zstd``, ``lz4``), a declared uncompressed size of
  at most :data:`MAX_CHUNK_BYTES` and at most :data:`MAX_RATIO` times its compressed size
  (always, also with ``deep=False``); with ``deep`` (the default, ``--no-verify`` turns it
  off) the chunk is decompressed with a bound of its declared size, and the size and the CRC
  of what comes out must be the declared ones; the records inside must tile it exactly;
- every message index after a chunk (``deep``): its entries must be the chunk's messages of
  that channel, the same (log time, offset) pairs;
- a closed file (with footer): the chunk indexes of the summary must point at chunks that are
  there, and the statistics' message count must be the number of messages found (``deep``).

A record cut short at the end of the file is not an error (a killed run's log ends so; the
reader recovers what is before it). Anything else is a :class:`McapCorrupt` naming the byte
offset and what is wrong: one line for ``vortexhub replay``.
"""

from __future__ import annotations

import struct
import zlib
from pathlib import Path

__all__ = ["MAX_CHUNK_BYTES", "MAX_RATIO", "McapCorrupt", "verify"]

MAGIC = b"\x89MCAP0\r\n"
#: Largest decompressed chunk accepted [bytes] (the logger writes 64 KiB chunks; one message
#: of a 10^6-particle field is 28 MB).
MAX_CHUNK_BYTES = 512 * 1024 * 1024
#: Largest decompressed / compressed size ratio of a chunk (JSON of a held field compresses
#: ~100x with zstd; a decompression bomb goes far beyond).
MAX_RATIO = 5000
_FOOTER, _CHANNEL, _MESSAGE, _CHUNK, _MESSAGE_INDEX, _CHUNK_INDEX, _STATISTICS = (
    0x02, 0x04, 0x05, 0x06, 0x07, 0x08, 0x0B)


class McapCorrupt(ValueError):
    """The file is not a well-formed MCAP file (or breaks a limit); the message says where."""


def _decompress(kind: str, data: bytes, size: int, where: str) -> bytes:
    """The chunk's records, decompressed with a bound of one byte more than ``size``."""
    limit = size + 1  # one byte more than declared: a lie shows as too long
    if kind == "":
        out = data
    else:
        try:
            out = _bounded(kind, data, limit)
        except Exception as exc:  # noqa: BLE001 - zstd/lz4 errors of a damaged chunk
            raise McapCorrupt(f"{where}: chunk does not decompress ({kind}: "
                              f"{type(exc).__name__}: {exc})") from None
    if len(out) > size:
        raise McapCorrupt(f"{where}: chunk decompresses to more than {size:,} bytes, the "
                          "size it declares")
    if len(out) < size:
        raise McapCorrupt(f"{where}: chunk decompresses to {len(out):,} bytes, not the "
                          f"{size:,} it declares")
    return out


def _bounded(kind: str, data: bytes, limit: int) -> bytes:
    if kind == "zstd":
        import zstandard

        parts, n = [], 0
        with zstandard.ZstdDecompressor().stream_reader(data) as reader:
            while n < limit:
                piece = reader.read(limit - n)
                if not piece:
                    break
                parts.append(piece)
                n += len(piece)
        return b"".join(parts)
    import lz4.frame

    return lz4.frame.LZ4FrameDecompressor().decompress(data, max_length=limit)


def _inner_messages(data: bytes, where: str,
                    channels: set[int]) -> dict[int, list[tuple[int, int]]]:
    """(log time, offset) of each message in a chunk's records, by channel id; the channel
    ids defined in it are added to ``channels``, a message of an undefined one is refused."""
    found: dict[int, list[tuple[int, int]]] = {}
    pos, end = 0, len(data)
    while pos < end:
        if end - pos < 9:
            raise McapCorrupt(f"{where}: a record header cut at byte {pos} of the chunk")
        op, n = struct.unpack_from("<BQ", data, pos)
        if n > end - pos - 9:
            raise McapCorrupt(f"{where}: record at byte {pos} of the chunk claims {n:,} bytes, "
                              f"{end - pos - 9:,} are left")
        if op == _CHANNEL and n >= 2:
            channels.add(struct.unpack_from("<H", data, pos + 9)[0])
        if op == _MESSAGE:
            if n < 22:
                raise McapCorrupt(f"{where}: message at byte {pos} of the chunk is too short")
            cid, _seq, t = struct.unpack_from("<HIQ", data, pos + 9)
            if cid not in channels:
                raise McapCorrupt(f"{where}: message at byte {pos} of the chunk is on channel "
                                  f"{cid}, which no channel record defines before it")
            found.setdefault(cid, []).append((t, pos))
        pos += 9 + n
    return found


def verify(path: str | Path, deep: bool = True) -> int:
    """Check ``path`` (see the module docstring); return the number of messages found in
    chunks (0 where ``deep`` is false). Raise :class:`McapCorrupt` on the first problem."""
    path = Path(path)
    size = path.stat().st_size
    n_messages = 0
    channels: set[int] = set()
    starts: set[int] = set()
    closed = False
    chunks: dict[int, dict[int, list[tuple[int, int]]] | None] = {}
    with path.open("rb") as fh:
        if fh.read(8) != MAGIC:
            raise McapCorrupt(f"{path}: not an MCAP file (bad magic bytes)")
        if size >= 16:
            fh.seek(size - 8)
            closed = fh.read(8) == MAGIC  # a closed file: nothing may run past its end
        pos, last_chunk, stats, chunk_index, footer = 8, None, None, [], None
        while pos + 9 <= size:
            fh.seek(pos)
            op, n = struct.unpack("<BQ", fh.read(9))
            where = f"{path}: record at byte {pos}"
            if n > size - pos - 9 - (8 if closed else 0):
                if closed:
                    raise McapCorrupt(f"{where}: claims {n:,} bytes, the file has "
                                      f"{size - pos - 9:,} after it")
                break  # cut short (a killed run): the reader recovers what is before
            starts.add(pos)
            if op == _CHUNK:
                body = fh.read(n)
                if n < 36:
                    raise McapCorrupt(f"{where}: chunk header too short ({n} bytes)")
                _t0, _t1, usize, crc, clen = struct.unpack_from("<QQQII", body, 0)
                if clen > n - 36:
                    raise McapCorrupt(f"{where}: chunk compression name of {clen:,} bytes")
                kind = body[32:32 + clen].decode("ascii", "replace")
                (dlen,) = struct.unpack_from("<Q", body, 32 + clen)
                data = body[40 + clen:]
                if dlen != len(data):
                    raise McapCorrupt(f"{where}: chunk data of {dlen:,} bytes declared, "
                                      f"{len(data):,} in the record")
                if kind not in ("", "zstd", "lz4"):
                    raise McapCorrupt(f"{where}: unknown chunk compression {kind[:20]!r}")
                if usize > MAX_CHUNK_BYTES or usize > MAX_RATIO * max(len(data), 1):
                    raise McapCorrupt(f"{where}: chunk of {len(data):,} bytes declares "
                                      f"{usize:,} bytes decompressed (limits: "
                                      f"{MAX_CHUNK_BYTES:,} bytes, ratio {MAX_RATIO})")
                chunks[pos] = None
                if deep:
                    raw = _decompress(kind, data, usize, where)
                    if crc and zlib.crc32(raw) != crc:
                        raise McapCorrupt(f"{where}: chunk CRC {zlib.crc32(raw):#010x} is "
                                          f"not the declared {crc:#010x}")
                    chunks[pos] = _inner_messages(raw, where, channels)
                    n_messages += sum(len(v) for v in chunks[pos].values())
                last_chunk = pos
            elif op == _MESSAGE_INDEX and deep:
                body = fh.read(n)
                if n < 6 or last_chunk is None:
                    raise McapCorrupt(f"{where}: message index without a chunk before it")
                cid, nb = struct.unpack_from("<HI", body, 0)
                if nb != n - 6 or nb % 16:
                    raise McapCorrupt(f"{where}: message index of {nb:,} bytes in a record "
                                      f"of {n:,}")
                pairs = list(struct.iter_unpack("<QQ", body[6:]))
                if sorted(pairs) != sorted(chunks[last_chunk].get(cid, [])):
                    raise McapCorrupt(f"{where}: message index of channel {cid} does not "
                                      f"match the chunk at byte {last_chunk}")
            elif op == _CHUNK_INDEX:
                body = fh.read(min(n, 24))
                if len(body) < 24:
                    raise McapCorrupt(f"{where}: chunk index too short ({n} bytes)")
                chunk_index.append((struct.unpack_from("<Q", body, 16)[0], pos))
            elif op == _STATISTICS and n >= 8:
                (stats,) = struct.unpack("<Q", fh.read(8))
            elif op == _CHANNEL and n >= 2:
                channels.add(struct.unpack("<H", fh.read(2))[0])
            elif op == _FOOTER:
                if n != 20:
                    raise McapCorrupt(f"{where}: footer of {n} bytes, not 20")
                footer = (pos, *struct.unpack("<QQI", fh.read(20)))
            pos += 9 + n
    if footer is not None and footer[1] and footer[1] not in starts:
        raise McapCorrupt(f"{path}: the footer's summary start {footer[1]:,} is not the start "
                          "of a record")
    if deep and footer is not None and footer[1] and footer[3]:
        with path.open("rb") as fh:
            fh.seek(footer[1])
            covered = fh.read(footer[0] + 9 + 16 - footer[1])
        if zlib.crc32(covered) != footer[3]:
            raise McapCorrupt(f"{path}: summary CRC {zlib.crc32(covered):#010x} is not the "
                              f"footer's {footer[3]:#010x}")
    for start, where in chunk_index:
        if start not in chunks:
            raise McapCorrupt(f"{path}: chunk index at byte {where} points at byte {start}, "
                              "where no chunk starts")
    if deep and stats is not None and stats != n_messages:
        raise McapCorrupt(f"{path}: the statistics count {stats:,} messages, the chunks hold "
                          f"{n_messages:,}")
    return n_messages
