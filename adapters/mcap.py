"""Thin writer and reader over the ``mcap`` package (https://mcap.dev), knowing nothing of the bus.

Writer: chunked, compressed (zstd or lz4) MCAP with JSON-schema channels, metadata and
attachments. Every complete chunk goes straight to the operating system (no user-space buffer
in between), so a process killed mid-run leaves every chunk finished before the kill on disk.
``close()`` writes the summary section (schemas, channels, statistics, chunk, attachment and
metadata indexes) and the footer; it is idempotent.

Reader: a file with a footer is read through ``mcap``'s seeking reader (indexed, CRCs checked);
a file without one (a killed writer) is recovered by reading its records in order up to the
first incomplete record, so every complete chunk before the cut is returned.

Examples
--------
>>> with McapWriter("run.mcap") as w:                       # doctest: +SKIP
...     sid = w.add_schema("Scalar", {"type": "object"})
...     cid = w.add_channel("aero/CL", sid, {"unit": "1"})
...     w.write_json(cid, 0, {"value": 0.24})
>>> McapFile("run.mcap").read_json("aero/CL")               # doctest: +SKIP
"""

from __future__ import annotations

import json
import os
import struct
import zlib
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from mcap.exceptions import McapError
from mcap.opcode import Opcode
from mcap.reader import SeekingReader
from mcap.records import Attachment, Channel, Footer, Message, Metadata, Schema
from mcap.stream_reader import StreamReader
from mcap.writer import CompressionType, Writer

_COMPRESSION = {"zstd": CompressionType.ZSTD, "lz4": CompressionType.LZ4,
                "none": CompressionType.NONE}
LIBRARY = "vortexhub"
_FOOTER_SIZE = 1 + 8 + 8 + 8 + 4  # opcode, length, summary start, offset start, crc


class _DirectFile:
    """Write-only file object that hands every ``write`` to the OS at once (no user buffer).

    ``mcap.Writer`` re-buffers a ``RawIOBase``, so this class is deliberately not one. The
    writer calls ``write`` once per finished chunk (and per metadata/attachment record), so
    the number of system calls stays small.
    """

    def __init__(self, path: Path, exclusive: bool = False):
        flags = os.O_WRONLY | os.O_CREAT | (os.O_EXCL if exclusive else os.O_TRUNC)
        self._fd = os.open(path, flags, 0o644)  # exclusive: FileExistsError, even for a link
        self._pos = 0

    def write(self, data: bytes) -> int:
        view = memoryview(data)
        while view:
            n = os.write(self._fd, view)
            view = view[n:]
        self._pos += len(data)
        return len(data)

    def tell(self) -> int:
        return self._pos

    def flush(self) -> None:
        """Nothing is buffered here; data is already with the OS."""

    def fsync(self) -> None:
        os.fsync(self._fd)

    def close(self) -> None:
        if self._fd >= 0:
            os.close(self._fd)
            self._fd = -1


class McapWriter:
    """Chunked, compressed MCAP writer with JSON message helpers.

    Parameters
    ----------
    path : str or Path
        File to create (truncated if it exists, unless ``exclusive``).
    chunk_size : int
        Uncompressed chunk size [bytes] at which a chunk is closed and written.
    compression : {"zstd", "lz4", "none"}
        Chunk compression.
    profile : str
        MCAP profile string of the header ("" for none).
    exclusive : bool
        Refuse (``FileExistsError``) a path that exists already, a symbolic link included,
        instead of truncating it.
    """

    def __init__(self, path: str | Path, chunk_size: int = 64 * 1024,
                 compression: str = "zstd", profile: str = "", exclusive: bool = False):
        if compression not in _COMPRESSION:
            raise ValueError(f"compression {compression!r}: expected one of "
                             f"{sorted(_COMPRESSION)}")
        if chunk_size <= 0:
            raise ValueError(f"chunk_size {chunk_size}: expected a positive number of bytes")
        self.path = Path(path)
        self._file = _DirectFile(self.path, exclusive)
        self._writer = Writer(self._file, chunk_size=chunk_size,
                              compression=_COMPRESSION[compression], enable_data_crcs=True)
        self._writer.start(profile=profile, library=LIBRARY)
        self._schemas: dict[str, int] = {}
        self._sequence: dict[int, int] = {}
        self.closed = False

    # -- definitions -------------------------------------------------------------------------
    def add_schema(self, name: str, schema: dict | bytes, encoding: str = "jsonschema") -> int:
        """Register a schema once per name and return its id.

        Parameters
        ----------
        name : str
            Schema name (``foxglove.PointCloud`` for Foxglove's well-known schemas).
        schema : dict or bytes
            JSON schema (dict, serialised here) or raw schema bytes.
        encoding : str
            MCAP schema encoding.
        """
        if name in self._schemas:
            return self._schemas[name]
        data = schema if isinstance(schema, bytes) else json.dumps(schema).encode()
        sid = self._writer.register_schema(name=name, encoding=encoding, data=data)
        self._schemas[name] = sid
        return sid

    def add_channel(self, topic: str, schema_id: int, metadata: dict[str, str] | None = None,
                    message_encoding: str = "json") -> int:
        """Register a channel and return its id; metadata values must be strings."""
        meta = {str(k): str(v) for k, v in (metadata or {}).items()}
        cid = self._writer.register_channel(topic=topic, message_encoding=message_encoding,
                                            schema_id=schema_id, metadata=meta)
        self._sequence[cid] = 0
        return cid

    # -- data --------------------------------------------------------------------------------
    def write(self, channel_id: int, log_time_ns: int, data: bytes,
              publish_time_ns: int | None = None) -> None:
        """Append one message (``publish_time`` defaults to ``log_time``) [ns]."""
        seq = self._sequence[channel_id]
        self._sequence[channel_id] = seq + 1
        self._writer.add_message(channel_id=channel_id, log_time=int(log_time_ns), data=data,
                                 publish_time=int(log_time_ns if publish_time_ns is None
                                                  else publish_time_ns), sequence=seq)

    def write_json(self, channel_id: int, log_time_ns: int, obj: Any) -> None:
        """Append one JSON message (strict JSON: NaN/inf are rejected, map them first)."""
        self.write(channel_id, log_time_ns,
                   json.dumps(obj, separators=(",", ":"), allow_nan=False).encode())

    def add_metadata(self, name: str, data: dict[str, str]) -> None:
        """Write a metadata record (string to string map) outside the chunks."""
        self._writer.add_metadata(name, {str(k): str(v) for k, v in data.items()})

    def add_attachment(self, name: str, data: bytes, media_type: str = "application/json",
                       log_time_ns: int = 0) -> None:
        """Write an attachment record (a named file) outside the chunks."""
        self._writer.add_attachment(create_time=0, log_time=int(log_time_ns), name=name,
                                    media_type=media_type, data=data)

    def flush(self) -> None:
        """Close the chunk in progress now (if it holds messages) and hand it to the OS."""
        self._writer.flush()

    def close(self) -> None:
        """Write the summary section and footer and close the file (idempotent)."""
        if self.closed:
            return
        self.closed = True
        try:
            self._writer.finish()
        finally:
            self._file.close()

    def __enter__(self) -> McapWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


@dataclass
class ChannelInfo:
    """A channel of a read file with its message count and time span [ns]."""

    id: int
    topic: str
    message_encoding: str
    schema_name: str
    schema_encoding: str
    metadata: dict[str, str]
    count: int = 0
    start_ns: int | None = None
    end_ns: int | None = None
    schema_data: bytes = b""  # the schema itself (a JSON schema: UTF-8 JSON)


@dataclass
class _Recovered:
    """Everything a linear pass over a (possibly truncated) file found."""

    schemas: dict[int, Schema] = field(default_factory=dict)
    channels: dict[int, Channel] = field(default_factory=dict)
    messages: list[Message] = field(default_factory=list)
    metadata: list[Metadata] = field(default_factory=list)
    attachments: list[Attachment] = field(default_factory=list)
    complete: bool = False
    error: str = ""


def _recover(path: Path, validate_crcs: bool) -> _Recovered:
    """Read records in file order until the footer or the first incomplete record."""
    out = _Recovered()
    with open(path, "rb") as fh:
        reader = StreamReader(fh, validate_crcs=validate_crcs)
        try:
            for rec in reader.records:
                if isinstance(rec, Schema):
                    out.schemas[rec.id] = rec
                elif isinstance(rec, Channel):
                    out.channels[rec.id] = rec
                elif isinstance(rec, Message):
                    out.messages.append(rec)
                elif isinstance(rec, Metadata):
                    out.metadata.append(rec)
                elif isinstance(rec, Attachment):
                    out.attachments.append(rec)
                elif isinstance(rec, Footer):
                    out.complete = True
        except Exception as exc:  # noqa: BLE001 - any failure marks the cut: truncated or torn
            # records raise struct.error, EndOfFile, CRC, zstd or lz4 errors at a cut; every
            # record before it is kept, which is the whole point of recovery.
            out.error = f"{type(exc).__name__}: {exc}"
    return out


class McapFile:
    """Read an MCAP file written by :class:`McapWriter` (or by any MCAP writer).

    Parameters
    ----------
    path : str or Path
        File to read.
    validate_crcs : bool
        Check chunk CRCs (and the data-section CRC in recovery mode).

    Attributes
    ----------
    complete : bool
        True if the file has its summary section and footer (a normally closed file).
    recovery_error : str
        Why a linear read stopped early ("" for a complete file).
    channels : dict[str, ChannelInfo]
        Channels by topic, with message counts and time spans.
    """

    def __init__(self, path: str | Path, validate_crcs: bool = True):
        self.path = Path(path)
        if not self.path.is_file():
            raise FileNotFoundError(f"{self.path}: no such MCAP file")
        self.validate_crcs = validate_crcs
        self._recovered: _Recovered | None = None
        self.recovery_error = ""
        summary = None
        try:
            with open(self.path, "rb") as fh:
                summary = SeekingReader(fh, validate_crcs=validate_crcs).get_summary()
        except (McapError, ValueError, EOFError, OSError, StopIteration):
            summary = None
        self.complete = summary is not None
        if summary is None:
            self._recovered = _recover(self.path, validate_crcs)
            self.complete = self._recovered.complete
            self.recovery_error = self._recovered.error
            schemas, channels = self._recovered.schemas, self._recovered.channels
            counts: dict[int, list[int]] = {}
            for m in self._recovered.messages:
                counts.setdefault(m.channel_id, []).append(m.log_time)
        else:
            schemas, channels = summary.schemas, summary.channels
            counts = {}
        self.channels: dict[str, ChannelInfo] = {}
        self._topic_of: dict[int, str] = {}
        for cid, ch in channels.items():
            sch = schemas.get(ch.schema_id)
            info = ChannelInfo(cid, ch.topic, ch.message_encoding,
                               sch.name if sch else "", sch.encoding if sch else "",
                               dict(ch.metadata), schema_data=bytes(sch.data) if sch else b"")
            times = counts.get(cid)
            if times:
                info.count, info.start_ns, info.end_ns = len(times), min(times), max(times)
            self.channels[ch.topic] = info
            self._topic_of[cid] = ch.topic
        if summary is not None:
            self._fill_counts_from_chunks(summary)

    def _fill_counts_from_chunks(self, summary: Any) -> None:
        """Per-channel counts and first/last times from the message indexes (no decompression)."""
        times: dict[int, list[np.ndarray]] = {}
        with open(self.path, "rb") as fh:
            for ci in summary.chunk_indexes:
                for cid, off in ci.message_index_offsets.items():
                    fh.seek(off)
                    head = fh.read(1 + 8 + 2 + 4)
                    if len(head) < 15 or head[0] != Opcode.MESSAGE_INDEX:
                        raise McapError(f"{self.path}: bad message index at byte {off}")
                    (n_bytes,) = struct.unpack_from("<I", head, 11)
                    entries = np.frombuffer(fh.read(n_bytes), dtype="<u8").reshape(-1, 2)
                    times.setdefault(cid, []).append(entries[:, 0])
        for cid, parts in times.items():
            if cid in self._topic_of:
                t = np.concatenate(parts)
                info = self.channels[self._topic_of[cid]]
                if len(t):
                    info.count, info.start_ns, info.end_ns = len(t), int(t.min()), int(t.max())

    # -- messages ----------------------------------------------------------------------------
    def messages(self, topics: Iterable[str] | str | None = None, start_ns: int | None = None,
                 end_ns: int | None = None) -> Iterator[tuple[str, int, bytes]]:
        """Yield ``(topic, log_time_ns, data)`` in log-time order, ``start <= t <= end``."""
        if isinstance(topics, str):
            topics = [topics]
        wanted = None if topics is None else set(topics)
        if self._recovered is not None:
            msgs = sorted(self._recovered.messages, key=lambda m: m.log_time)
            for m in msgs:
                topic = self._topic_of.get(m.channel_id)
                if topic is None or (wanted is not None and topic not in wanted):
                    continue
                if (start_ns is not None and m.log_time < start_ns) or (
                        end_ns is not None and m.log_time > end_ns):
                    continue
                yield topic, m.log_time, m.data
            return
        with open(self.path, "rb") as fh:
            reader = SeekingReader(fh, validate_crcs=self.validate_crcs)
            it = reader.iter_messages(
                topics=None if wanted is None else sorted(wanted), starting_at=start_ns,
                ending_at=end_ns)
            for _schema, channel, message in it:
                yield channel.topic, message.log_time, message.data

    def read_json(self, topics: Iterable[str] | str | None = None, start_ns: int | None = None,
                  end_ns: int | None = None) -> dict[str, list[tuple[int, Any]]]:
        """Decode JSON channels: ``{topic: [(log_time_ns, object), ...]}``."""
        out: dict[str, list[tuple[int, Any]]] = {}
        for topic, t, data in self.messages(topics, start_ns, end_ns):
            out.setdefault(topic, []).append((t, json.loads(data)))
        return out

    # -- metadata and attachments ------------------------------------------------------------
    def metadata(self) -> dict[str, dict[str, str]]:
        """Metadata records by name (a later record of the same name wins)."""
        if self._recovered is not None:
            records = self._recovered.metadata
        else:
            with open(self.path, "rb") as fh:
                records = list(SeekingReader(fh).iter_metadata())
        return {m.name: dict(m.metadata) for m in records}

    def attachments(self) -> dict[str, tuple[str, bytes]]:
        """Attachments by name: ``(media_type, data)`` (a later one of the same name wins)."""
        if self._recovered is not None:
            records = self._recovered.attachments
        else:
            with open(self.path, "rb") as fh:
                records = list(SeekingReader(fh).iter_attachments())
        return {a.name: (a.media_type, bytes(a.data)) for a in records}


def validate(path: str | Path) -> int:
    """Read a whole file with ``mcap``'s own readers, CRCs checked; return the message count.

    Both the indexed path (summary, chunk indexes, chunk CRCs) and the linear path (every
    record, data-section CRC) are exercised, and the footer's summary CRC is recomputed.

    Raises
    ------
    mcap.exceptions.McapError, ValueError
        If the file is truncated, has no summary, or a CRC does not match.
    """
    path = Path(path)
    with open(path, "rb") as fh:
        reader = SeekingReader(fh, validate_crcs=True)
        summary = reader.get_summary()
        if summary is None:
            raise McapError(f"{path}: no summary section")
        n_indexed = sum(1 for _ in reader.iter_messages())
    with open(path, "rb") as fh:
        n_linear = sum(1 for r in StreamReader(fh, validate_crcs=True).records
                       if isinstance(r, Message))
    if n_indexed != n_linear or (summary.statistics and
                                 summary.statistics.message_count != n_linear):
        raise McapError(f"{path}: message counts disagree (index {n_indexed}, "
                        f"records {n_linear})")
    with open(path, "rb") as fh:  # the summary CRC, reading only the summary and footer
        size = fh.seek(0, os.SEEK_END)
        fh.seek(size - 8 - _FOOTER_SIZE)
        opcode, _length, summary_start, _offsets, summary_crc = struct.unpack(
            "<BQQQI", fh.read(_FOOTER_SIZE))
        if opcode != Opcode.FOOTER:
            raise McapError(f"{path}: no footer record before the closing magic")
        fh.seek(summary_start)
        covered = fh.read(size - 8 - 4 - summary_start)  # summary + footer up to its CRC
    if summary_crc != 0 and zlib.crc32(covered) != summary_crc:
        raise McapError(f"{path}: summary CRC {zlib.crc32(covered):#010x} != footer's "
                        f"{summary_crc:#010x}")
    return n_linear
