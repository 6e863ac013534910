# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Read rosbag2 folders.

The one place that opens a bag (rosbags' AnyReader, sqlite3 or mcap, compressed or not).

    info = bag_info(path)                          # topics, types, counts, times, custom_data
    for m in messages(path, (topics.DEPTH_IMAGE,)):    # BagMessage, in the bag's (log time) order
        m.topic, m.msgtype, m.stamp_ns, m.log_ns, m.data, m.msg
    by_topic = read_topics(path,
                           wanted)           # {topic: [BagMessage, ...]} for every wanted topic

Every message comes with its header stamp (`stamp_ns`; the log time for a type without a
std_msgs/Header first) and its CDR bytes (`data`); `msg` is the deserialised message (rosbags
types, which msg_adapters reads like rclpy ones) unless `deserialise=False`. A missing, empty
or corrupt bag is one BagError with the path and what is wrong, raised when the bag is opened
or, for damage further in, while it is read.

With `on_damage` (a callable taking one line of text), a damaged bag is read as far as it can
be instead (replay of what was recorded): an mcap file rosbags cannot open (cut off: no summary
or footer, or no metadata.yaml) is read record by record up to its damage (bag_salvage), and
damage met while reading ends the messages; on_damage says what happened. A sqlite3 recording
without metadata.yaml (its recorder was killed) needs `guidance-launch reindex BAG` first.
"""
from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
import contextlib
from dataclasses import dataclass
from dataclasses import field
import functools
from pathlib import Path
import struct
from typing import Any

from guidance_nodes.errors import GuidanceError
import yaml

HEADER_TYPE = 'std_msgs/msg/Header'
OnDamage = Callable[[str], None]


class BagError(GuidanceError):
    """Unreadable bag: missing, not a rosbag2 folder, corrupt, or without what is needed."""


@dataclass(frozen=True)
class BagMessage:
    topic: str
    msgtype: str
    stamp_ns: int                 # header stamp (log time when the type has no header)
    data: bytes                   # CDR, as it travels over DDS
    log_ns: int = 0               # the bag's receive time
    # deserialised (rosbags type), None when not asked for
    msg: Any = field(default=None, compare=False)


@dataclass(frozen=True)
class BagInfo:
    path: Path
    topics: dict[str, str]        # topic -> message type
    counts: dict[str, int]        # topic -> messages
    start_ns: int                 # log time of the first message
    end_ns: int                   # just after the log time of the last one
    # metadata.yaml's custom_data (the simulator names its case there)
    custom_data: dict[str, str]

    def count(self, topic: str) -> int:
        return self.counts.get(topic, 0)


def header_stamp_ns(data: bytes) -> int:
    """Stamp of a serialized message that starts with std_msgs/Header (CDR, either endianness)."""
    if len(data) < 12:
        raise ValueError('message too short for a header')
    order = '<' if data[1] == 1 else '>'
    sec, nanosec = struct.unpack_from(f'{order}iI', data, 4)
    return sec * 1_000_000_000 + nanosec


def with_header_stamp(data: bytes, stamp_ns: int) -> bytes:
    """Restamp a serialized message that starts with std_msgs/Header (CDR, either endianness)."""
    out = bytearray(data)
    sec, nanosec = divmod(int(stamp_ns), 1_000_000_000)
    struct.pack_into('<iI' if out[1] == 1 else '>iI', out, 4, sec, nanosec)
    return bytes(out)


def _check_folder(path: Path) -> None:
    if not path.exists():
        raise BagError(f'{path}: no such bag')
    if path.is_dir() and not (path / 'metadata.yaml').is_file():
        storage = sorted(p.name for p in path.glob('*') if p.suffix in ('.db3', '.mcap'))
        hint = (
            f'; it holds {", ".join(storage)}: a recording cut off before it was finished? '
            f'`guidance-launch reindex {path}` rebuilds metadata.yaml from it' if storage else '')
        raise BagError(f'{path}: not a rosbag2 folder (no metadata.yaml){hint}')


def _mcap_file(path: Path) -> Path | None:
    """Find the bag's one mcap file, to read it without rosbags' index (None: not an mcap bag)."""
    found = sorted(path.glob('*.mcap')) if path.is_dir() else ([path] if path.suffix == '.mcap'
                                                               else [])
    return found[0] if len(found) == 1 else None


def _open_reader(path: Path) -> Any:
    """Open a rosbags AnyReader of the bag (close it); BagError instead of rosbags' own errors."""
    from rosbags.highlevel import AnyReader  # only reading bags needs rosbags
    _check_folder(path)
    reader = AnyReader([path])
    try:
        reader.open()
    except Exception as err:   # rosbags, sqlite3, mcap and zstd raise many kinds
        raise BagError(f'{path}: cannot open the bag ({type(err).__name__}: {err})') from None
    return reader


@contextlib.contextmanager
def open_bag(path: Path | str):
    """Return an open rosbags AnyReader of the bag; BagError instead of rosbags' own errors."""
    reader = _open_reader(Path(path))
    try:
        yield reader
    finally:
        reader.close()


def bag_info(path: Path | str, *, on_damage: OnDamage | None = None) -> BagInfo:
    """
    Tell what the bag holds, from its index (no message is read).

    A damaged mcap bag (with on_damage): what its readable part holds (scanned).
    """
    path = Path(path)
    try:
        reader = _open_reader(path)
    except BagError as err:
        salvaged = _salvage_info(path, err, on_damage)
        if salvaged is None:
            raise
        return salvaged
    try:
        types = {c.topic: c.msgtype for c in reader.connections}
        counts: dict[str, int] = {}
        for c in reader.connections:
            counts[c.topic] = counts.get(c.topic, 0) + c.msgcount
        start_ns, end_ns = reader.start_time, reader.end_time
    finally:
        reader.close()
    return BagInfo(path, types, counts, start_ns, end_ns, _custom_data(path))


def _salvage_info(path: Path, err: BagError, on_damage: OnDamage | None) -> BagInfo | None:
    """
    Return the BagInfo of a damaged mcap bag's readable part.

    None when it is not one, or nothing is readable.
    """
    from guidance_nodes.bag_salvage import scan_mcap
    mcap = _mcap_file(path) if on_damage is not None and path.exists() else None
    if mcap is None:
        return None
    salvage = scan_mcap(mcap)
    if not salvage.message_count:
        raise BagError(f'{err}; its mcap file holds no complete message'
                       + (f' ({salvage.damage})' if salvage.damage else '')) from None
    types = {t.name: t.msgtype for t in salvage.topics.values()}
    counts: dict[str, int] = {}
    for topic_id, n in salvage.counts.items():
        counts[salvage.topics[topic_id].name] = counts.get(salvage.topics[topic_id].name, 0) + n
    on_damage(
        f'{err}; reading its mcap file record by record: {salvage.message_count} messages readable'
        + (f', then {salvage.damage}' if salvage.damage else ''))
    return BagInfo(path, types, counts, salvage.start_ns, salvage.end_ns + 1, _custom_data(path))


def _custom_data(path: Path) -> dict[str, str]:
    meta = path / 'metadata.yaml' if path.is_dir() else path.parent / 'metadata.yaml'
    try:
        info = yaml.safe_load(meta.read_text())['rosbag2_bagfile_information']
    except (OSError, KeyError, TypeError, yaml.YAMLError):
        return {}
    return {str(k): str(v) for k, v in (info.get('custom_data') or {}).items()}


def messages(path: Path | str, topics: Iterable[str] | None = None, *,
             deserialise: bool = True, on_damage: OnDamage | None = None) -> Iterator[BagMessage]:
    """
    Yield the messages of the given topics (every topic when None), in the bag's order.

    With on_damage, those of a damaged bag's readable part (see the module's text).
    """
    path = Path(path)
    wanted = None if topics is None else set(topics)
    try:
        reader = _open_reader(path)
    except BagError as err:
        mcap = _mcap_file(path) if on_damage is not None and path.exists() else None
        if mcap is None:
            raise
        yield from _salvaged_messages(path, mcap, wanted, deserialise, on_damage, err)
        return
    try:
        connections = [c for c in reader.connections if wanted is None or c.topic in wanted]
        if not connections:   # rosbags reads every topic when given no connection
            return
        stamped = {c.msgtype: _starts_with_header(reader.typestore, c.msgtype)
                   for c in connections}
        read = 0
        try:
            for conn, log_ns, raw in reader.messages(connections=connections):
                data = raw if isinstance(raw, bytes) else bytes(raw)
                stamp_ns = _stamp(path, conn.topic, data, log_ns, stamped[conn.msgtype])
                message = BagMessage(conn.topic, conn.msgtype, stamp_ns, data, log_ns,
                                     reader.deserialize(data,
                                                        conn.msgtype) if deserialise else None)
                read += 1
                yield message
        except BagError:
            raise
        except Exception as err:   # damage past the index shows only while reading
            why = f'{path}: cannot read the bag ({type(err).__name__}: {err})'
            if on_damage is None:
                raise BagError(why) from None
            on_damage(f'{why}: stopped after {read} messages')
    finally:
        reader.close()


def _salvaged_messages(path: Path, mcap: Path, wanted: set[str] | None, deserialise: bool,
                       on_damage: OnDamage,
                       err: BagError) -> Iterator[BagMessage]:
    """Yield the readable messages of an mcap file rosbags cannot open, in file order."""
    from guidance_nodes.bag_salvage import read_mcap
    from guidance_nodes.bag_salvage import Salvage
    salvage = Salvage('mcap', mcap)
    for topic, log_ns, data in read_mcap(mcap, salvage):
        if wanted is not None and topic.name not in wanted:
            continue
        try:
            stamp_ns = (
                header_stamp_ns(data) if _jazzy_starts_with_header(topic.msgtype) else log_ns
            )
            msg = deserialise_cdr(data, topic.msgtype) if deserialise else None
        except Exception as bad:   # noqa: BLE001 - a garbled record: the readable part ends here
            salvage.damage = f'a {topic.name} message cannot be read ({type(bad).__name__}: {bad})'
            break
        yield BagMessage(topic.name, topic.msgtype, stamp_ns, data, log_ns, msg)
    on_damage(f'{err}; read its mcap file record by record: {salvage.message_count} messages'
              + (f', then {salvage.damage}' if salvage.damage else ''))


def _stamp(path: Path, topic: str, data: bytes, log_ns: int, has_header: bool) -> int:
    if not has_header:
        return log_ns
    try:
        return header_stamp_ns(data)
    except (ValueError, struct.error):
        raise BagError(f'{path}: a {topic} message has no readable header') from None


def _starts_with_header(typestore: Any, msgtype: str) -> bool:
    fields = typestore.fielddefs[msgtype][1]
    return bool(fields) and fields[0][1][1] == HEADER_TYPE


def read_topics(path: Path | str, topics: Iterable[str], *,
                deserialise: bool = True) -> dict[str, list[BagMessage]]:
    """{topic: [BagMessage, ...]} in bag order, with an (empty) list for every wanted topic."""
    wanted = tuple(topics)
    out: dict[str, list[BagMessage]] = {t: [] for t in wanted}
    for message in messages(path, wanted, deserialise=deserialise):
        out[message.topic].append(message)
    return out


def by_stamp(bag_messages: Iterable[BagMessage]) -> dict[int, Any]:
    """{stamp_ns: deserialised message}; a later message at the same stamp wins."""
    return {m.stamp_ns: m.msg for m in bag_messages}


@functools.lru_cache(maxsize=None)
def _jazzy_starts_with_header(msgtype: str) -> bool:
    try:
        return _starts_with_header(_jazzy_typestore(), msgtype)
    except KeyError:
        return False


@functools.lru_cache(maxsize=1)
def _jazzy_typestore() -> Any:
    from rosbags.typesys import get_typestore
    from rosbags.typesys import Stores
    return get_typestore(Stores.ROS2_JAZZY)


def deserialise_cdr(data: bytes, msgtype: str) -> Any:
    """Return a raw message's CDR bytes as a rosbags message of ROS 2 Jazzy's type msgtype."""
    return _jazzy_typestore().deserialize_cdr(data, msgtype)


__all__ = ['BagError', 'BagInfo', 'BagMessage', 'bag_info', 'by_stamp', 'deserialise_cdr',
           'header_stamp_ns',
           'messages', 'open_bag', 'read_topics', 'with_header_stamp']
