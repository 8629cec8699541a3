"""Rebuild a readable rosbag2 bag from a truncated MCAP file (a recorder that died).

A recorder killed mid-run leaves an MCAP file without its summary, index and
footer, and often without `metadata.yaml`; neither rosbags nor this project's
tools open it. `recover` walks the file's records in order (the MCAP records
are self-delimiting: opcode, length, content), keeps every complete schema,
channel and message, also those inside the last, cut-off chunk when it is
uncompressed (as rosbags writes them), and stops at the first incomplete
record. The records are parsed by the mcap library; the new bag is written by
rosbags (summary, index, `metadata.yaml`), with the same topics, types (the
definitions stored in the file), offered QoS, log times and CDR bytes. The
damaged file is only read, one top-level record at a time, so memory stays
bounded by the largest record (a chunk) whatever the file's size; only a
regular file is read (a link to a device never ends).
"""

from __future__ import annotations

import io
import itertools
import os
import stat
import struct
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import BinaryIO

from mcap.exceptions import EndOfFile, McapError
from mcap.records import Channel, Footer, Message, Schema
from mcap.stream_reader import StreamReader
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.rosbag2.metadata import parse_qos
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from swarm_harness.bag.reader import BagError

__all__ = ["Recovered", "recover"]

MAGIC = b"\x89MCAP0\r\n"
CHUNK = 0x06
_U64 = struct.Struct("<Q")


@dataclass
class Recovered:
    """What `recover` kept."""

    source: Path
    out: Path
    messages: dict[str, int] = field(default_factory=dict)
    """Messages kept per topic."""
    complete: bool = False
    """Whether the source ended with its footer (nothing was cut off)."""


def _mcap_file(source: Path) -> Path:
    if source.is_dir():
        files = sorted(source.glob("*.mcap"))
        if len(files) != 1:
            raise BagError(f"{source}: expected one .mcap file, found {len(files)}")
        source = files[0]
    try:
        mode = os.stat(source).st_mode
    except OSError as error:
        raise BagError(f"{source}: {error.strerror}") from None
    if not stat.S_ISREG(mode):
        raise BagError(f"{source}: not a regular file (a device or a pipe is never read)")
    return source


class _Scan:
    """The complete top-level records of an MCAP file, read one at a time (`records`)."""

    def __init__(self, handle: BinaryIO, size: int) -> None:
        self.handle, self.size = handle, size
        self.footer = False
        """Whether the file's footer was read (nothing was cut off)."""

    def records(self) -> Iterator:
        """Each complete record in order; stops at the first cut-off or damaged one."""
        if self.handle.read(len(MAGIC)) != MAGIC:
            raise BagError("not an MCAP file (no magic bytes)")
        pos = len(MAGIC)  # the next top-level record
        while pos + 9 <= self.size:
            head = self.handle.read(9)
            length = _U64.unpack_from(head, 1)[0]
            if pos + 9 + length > self.size:  # cut off: keep what a plain chunk still holds
                if head[0] == CHUNK:
                    yield from _partial_chunk(self.handle.read(self.size - pos - 9))
                return
            parsed, whole = _parse(head + self.handle.read(length))
            if not whole:
                return  # a damaged record: keep what came before
            yield from parsed
            self.footer = self.footer or any(isinstance(r, Footer) for r in parsed)
            pos += 9 + length


def _partial_chunk(content: bytes) -> list:
    """The complete records at the start of an uncompressed chunk that was cut off."""
    try:
        head = 8 + 8 + 8 + 4
        name = struct.unpack_from("<I", content, head)[0]
        if content[head + 4 : head + 4 + name] != b"":  # compressed: nothing readable
            return []
        start = head + 4 + name + 8
    except struct.error:
        return []
    return _parse(content[start:])[0]  # the first incomplete record ends it


def _parse(buffer: bytes) -> tuple[list, bool]:
    """The records in `buffer` (no magic), and whether it parsed without damage (the
    reader's end of file is where a whole buffer ends, or where a cut-off one does)."""
    out = []
    try:
        for record in StreamReader(io.BytesIO(buffer), skip_magic=True).records:
            out.append(record)
    except EndOfFile:
        return out, True
    except (McapError, ValueError, struct.error):
        return out, False
    return out, True


def recover(source: str | Path, out: str | Path) -> Recovered:
    """Write the complete messages of `source` (a bag directory or .mcap file) to `out`."""
    source, out = Path(source), Path(out)
    if out.exists():
        raise BagError(f"--out {out}: already exists; bags are never overwritten")
    path = _mcap_file(source)
    with open(path, "rb") as handle:
        scan = _Scan(handle, os.fstat(handle.fileno()).st_size)
        try:
            result = _rewrite(scan, source, out, path)
        except BagError as error:
            raise BagError(f"{path}: {error}") from None
    return result


def _rewrite(scan: _Scan, source: Path, out: Path, path: Path) -> Recovered:
    """Write `scan`'s messages into a new bag at `out`."""
    records = scan.records()
    first = next(records, None)  # the magic bytes are checked before `out` is made
    result = Recovered(source, out)
    store = get_typestore(Stores.ROS2_KILTED)
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    connections: dict[int, object] = {}
    writer = Writer(out, version=9, storage_plugin=StoragePlugin.MCAP)
    writer.open()
    try:
        for record in itertools.chain([first] if first is not None else [], records):
            if isinstance(record, Schema):
                schemas[record.id] = record
            elif isinstance(record, Channel):
                channels[record.id] = record
            elif isinstance(record, Message) and record.channel_id in channels:
                if record.channel_id not in connections:
                    connections[record.channel_id] = _connect(
                        writer, store, channels[record.channel_id], schemas
                    )
                writer.write(connections[record.channel_id], record.log_time, record.data)
                topic = channels[record.channel_id].topic
                result.messages[topic] = result.messages.get(topic, 0) + 1
        writer.set_custom_data("swarm_rl.recovered_from", str(path))
    finally:
        writer.close()
    result.complete = scan.footer
    return result


def _connect(writer: Writer, store, channel: Channel, schemas: dict[int, Schema]):
    """A rosbags connection for `channel`, its type registered from the stored schema."""
    schema = schemas.get(channel.schema_id)
    if schema is None:
        raise BagError(f"topic {channel.topic}: its schema was not recorded before it")
    if schema.name not in store.fielddefs:
        store.register(get_types_from_msg(schema.data.decode(), schema.name))
    qos = parse_qos(channel.metadata.get("offered_qos_profiles", "[]"))
    return writer.add_connection(
        channel.topic,
        schema.name,
        typestore=store,
        serialization_format=channel.message_encoding,
        offered_qos_profiles=qos,
    )
