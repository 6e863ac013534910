# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
What a damaged or cut-off rosbag2 folder still holds, read without rosbags' index (no rclpy).

- An mcap file that ends early (a copy cut short, a recorder killed before it wrote the summary
  and footer) cannot be opened by rosbags; `read_mcap` reads its records from the start, chunk
  by chunk, up to the first incomplete or broken one, and says where it stopped.
- A sqlite3 database whose writer was killed has no metadata.yaml, and possibly a hot journal
  (the last, uncommitted transaction); `scan_sqlite(recover=True)` lets sqlite roll that back (as
  any sqlite client does when it opens the file) and counts what the database holds.
- `metadata(...)` is the metadata.yaml rosbag2 and rosbags read, rebuilt from either
  (launcher/reindex.py writes it: `guidance-launch reindex BAG`).
"""
from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from dataclasses import field
from pathlib import Path
import sqlite3
import struct
from typing import BinaryIO

MCAP_MAGIC = b'\x89MCAP0\r\n'
_SCHEMA, _CHANNEL, _MESSAGE, _CHUNK, _DATA_END, _FOOTER = 0x03, 0x04, 0x05, 0x06, 0x0F, 0x02
_RECORD_HEADER = struct.Struct('<BQ')          # opcode, content length
_MESSAGE_HEADER = struct.Struct('<HIQQ')       # channel, sequence, log time, publish time
_CHUNK_HEADER = struct.Struct('<QQQI')         # start, end, uncompressed size, crc


@dataclass(frozen=True)
class Topic:
    name: str
    msgtype: str
    qos: str = ''               # offered_qos_profiles as the writer stored it
    type_hash: str = ''


@dataclass
class Salvage:
    """What could be read: topics, message counts and log-time span, and where reading stopped."""

    storage: str                                   # 'mcap' or 'sqlite3'
    file: Path
    topics: dict[int, Topic] = field(default_factory=dict)      # channel / topic id -> Topic
    counts: dict[int, int] = field(default_factory=dict)        # channel / topic id -> messages
    start_ns: int | None = None
    end_ns: int | None = None
    damage: str = ''                               # '' when the file was read to its end
    # sqlite3: the writer was killed within a transaction
    recovered: bool = False

    def count(self, topic_id: int, log_ns: int) -> None:
        self.counts[topic_id] = self.counts.get(topic_id, 0) + 1
        self.start_ns = log_ns if self.start_ns is None else min(self.start_ns, log_ns)
        self.end_ns = log_ns if self.end_ns is None else max(self.end_ns, log_ns)

    @property
    def message_count(self) -> int:
        return sum(self.counts.values())


# -- mcap -------------------------------------------------------------------------------------
def _string(view: memoryview, at: int) -> tuple[str, int]:
    (n,) = struct.unpack_from('<I', view, at)
    return bytes(view[at + 4:at + 4 + n]).decode('utf-8'), at + 4 + n


def _channel(view: memoryview, schemas: dict[int, str]) -> tuple[int, Topic]:
    channel_id, schema_id = struct.unpack_from('<HH', view, 0)
    topic, at = _string(view, 4)
    _encoding, at = _string(view, at)
    (map_bytes,) = struct.unpack_from('<I', view, at)
    metadata, at, end = {}, at + 4, at + 4 + map_bytes
    while at < end:
        key, at = _string(view, at)
        metadata[key], at = _string(view, at)
    return channel_id, Topic(topic, schemas.get(schema_id, ''),
                             metadata.get('offered_qos_profiles', ''))


def _decompress(data: bytes, compression: str, size: int) -> bytes:
    """
    Return a chunk's records, decompressed by rosbags' own decompressors.

    '', lz4, zstd: what rosbags can write.
    """
    from rosbags.rosbag2.storage_mcap import DECOMPRESSORS
    if compression not in DECOMPRESSORS:
        raise ValueError(f'chunk compression {compression!r} cannot be read here')
    return bytes(DECOMPRESSORS[compression](data, size))[:size]


def _records(data: memoryview) -> Iterator[tuple[int, memoryview]]:
    at = 0
    while at + _RECORD_HEADER.size <= len(data):
        opcode, length = _RECORD_HEADER.unpack_from(data, at)
        at += _RECORD_HEADER.size
        if at + length > len(data):
            raise ValueError('a record inside a chunk is cut off')
        yield opcode, data[at:at + length]
        at += length


class _McapScan:
    """The records of one mcap file in file order; state: schemas, channels, where it stopped."""

    def __init__(self, path: Path, salvage: Salvage) -> None:
        self.path, self.salvage = path, salvage
        self.schemas: dict[int, str] = {}

    def messages(self, bio: BinaryIO) -> Iterator[tuple[int, int, bytes]]:
        """
        (channel id, log time, data) of every readable message.

        salvage.damage says why it stopped.
        """
        if bio.read(len(MCAP_MAGIC)) != MCAP_MAGIC:
            self.salvage.damage = 'not an mcap file (no magic at its start)'
            return
        while True:
            offset = bio.tell()
            head = bio.read(_RECORD_HEADER.size)
            if not head:
                self.salvage.damage = (
                    f'the file ends at byte {offset} without its summary and footer'
                )
                return
            if len(head) < _RECORD_HEADER.size:
                self.salvage.damage = f'the file ends inside a record header at byte {offset}'
                return
            opcode, length = _RECORD_HEADER.unpack(head)
            content = bio.read(length)
            if len(content) < length:
                self.salvage.damage = (f'the file ends inside a record at byte {offset} '
                                       f'({len(content)} of its {length} bytes are there)')
                return
            if opcode in (_DATA_END, _FOOTER):
                return                  # the summary follows: everything was read
            try:
                yield from self._record(opcode, memoryview(content))
            except (ValueError, struct.error) as err:
                self.salvage.damage = f'a broken record at byte {offset}: {err}'
                return

    def _record(self, opcode: int, view: memoryview) -> Iterator[tuple[int, int, bytes]]:
        if opcode == _SCHEMA:
            (schema_id,) = struct.unpack_from('<H', view, 0)
            self.schemas[schema_id] = _string(view, 2)[0]
        elif opcode == _CHANNEL:
            channel_id, topic = _channel(view, self.schemas)
            self.salvage.topics.setdefault(channel_id, topic)
        elif opcode == _MESSAGE:
            channel_id, _sequence, log_ns, _publish_ns = _MESSAGE_HEADER.unpack_from(view, 0)
            self.salvage.count(channel_id, log_ns)
            yield channel_id, log_ns, bytes(view[_MESSAGE_HEADER.size:])
        elif opcode == _CHUNK:
            _start, _end, size, _crc = _CHUNK_HEADER.unpack_from(view, 0)
            compression, at = _string(view, _CHUNK_HEADER.size)
            (n,) = struct.unpack_from('<Q', view, at)
            records = _decompress(bytes(view[at + 8:at + 8 + n]), compression, size)
            for inner, content in _records(memoryview(records)):
                yield from self._record(inner, content)


def read_mcap(path: Path, salvage: Salvage | None = None) -> Iterator[tuple[Topic, int, bytes]]:
    """
    Yield (topic, log time ns, CDR data) of every message up to the damage.

    salvage.damage says where.
    """
    salvage = salvage if salvage is not None else Salvage('mcap', path)
    scan = _McapScan(path, salvage)
    with open(path, 'rb') as bio:
        for channel_id, log_ns, data in scan.messages(bio):
            topic = salvage.topics.get(channel_id)
            if topic is not None:
                yield topic, log_ns, data


def scan_mcap(path: Path) -> Salvage:
    """Topics and counts of the readable part of an mcap file."""
    salvage = Salvage('mcap', path)
    for _ in read_mcap(path, salvage):
        pass
    return salvage


# -- sqlite3 ----------------------------------------------------------------------------------
def scan_sqlite(path: Path, *, recover: bool) -> Salvage:
    """
    Topics and counts of a rosbag2 sqlite3 database.

    With recover, a hot journal (a writer killed within a transaction) is rolled back first, as
    sqlite does for any client that opens the file; without it the database is opened read-only and
    a hot journal is an error.
    """
    journal = path.with_name(path.name + '-journal')
    salvage = Salvage('sqlite3', path, recovered=recover and journal.is_file()
                      and journal.stat().st_size > 0)
    uri = f'file:{path}' + ('' if recover else '?mode=ro')
    try:
        conn = sqlite3.connect(uri, uri=True)
        try:
            columns = {row[1] for row in conn.execute('PRAGMA table_info(topics)')}
            hashed = 'type_description_hash' in columns
            query = 'SELECT id, name, type, offered_qos_profiles' + (', type_description_hash'
                                                                     if hashed else '')
            for row in conn.execute(query + ' FROM topics'):
                salvage.topics[row[0]] = Topic(row[1], row[2], row[3] or '', row[4] if hashed
                                               else '')
            for topic_id, n, first, last in conn.execute(
                    'SELECT topic_id, COUNT(*), MIN(timestamp), MAX(timestamp) FROM messages'
                    ' GROUP BY topic_id'):
                salvage.counts[topic_id] = n
                salvage.start_ns = (
                    first if salvage.start_ns is None else min(salvage.start_ns, first)
                )
                salvage.end_ns = last if salvage.end_ns is None else max(salvage.end_ns, last)
        finally:
            conn.close()
    except sqlite3.DatabaseError as err:
        salvage.damage = f'the database cannot be read: {err}'
    return salvage


# -- metadata.yaml ----------------------------------------------------------------------------
def metadata(salvage: Salvage, *, custom_data: dict[str, str] | None = None) -> dict:
    """
    Return the rosbag2 metadata.yaml (version 9) of what the salvage found.

    A dict for yaml.safe_dump.
    """
    start = salvage.start_ns or 0
    duration = 0 if salvage.end_ns is None else salvage.end_ns - start
    count = salvage.message_count
    return {'rosbag2_bagfile_information': {
        'version': 9,
        'storage_identifier': salvage.storage,
        'relative_file_paths': [salvage.file.name],
        'duration': {'nanoseconds': duration},
        'starting_time': {'nanoseconds_since_epoch': start},
        'message_count': count,
        'topics_with_message_count': [
            {'topic_metadata': {'name': t.name, 'type': t.msgtype, 'serialization_format': 'cdr',
                                'offered_qos_profiles': t.qos,
                                'type_description_hash': t.type_hash},
             'message_count': salvage.counts.get(topic_id, 0)}
            for topic_id, t in sorted(salvage.topics.items())],
        'compression_format': '',
        'compression_mode': '',
        'files': [{'path': salvage.file.name, 'starting_time': {'nanoseconds_since_epoch': start},
                   'duration': {'nanoseconds': duration}, 'message_count': count}],
        'custom_data': custom_data or None,
        'ros_distro': 'guidance_nodes reindex',
    }}


__all__ = ['MCAP_MAGIC', 'Salvage', 'Topic', 'metadata', 'read_mcap', 'scan_mcap', 'scan_sqlite']
