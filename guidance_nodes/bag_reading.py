"""Read rosbag2 folders: the one place that opens a bag (rosbags' AnyReader, sqlite3 or mcap, compressed or not).

    info = bag_info(path)                          # topics, types, counts, times, custom_data
    for m in messages(path, (topics.DEPTH_IMAGE,)):    # BagMessage, in the bag's (log time) order
        m.topic, m.msgtype, m.stamp_ns, m.log_ns, m.data, m.msg
    by_topic = read_topics(path, wanted)           # {topic: [BagMessage, ...]} for every wanted topic

Every message comes with its header stamp (`stamp_ns`; the log time for a type without a
std_msgs/Header first) and its CDR bytes (`data`); `msg` is the deserialised message (rosbags
types, which msg_adapters reads like rclpy ones) unless `deserialise=False`. A missing, empty
or corrupt bag is one BagError with the path and what is wrong, raised when the bag is opened
or, for damage further in, while it is read.
"""
from __future__ import annotations

import contextlib
import functools
import struct
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from guidance_nodes.errors import GuidanceError

HEADER_TYPE = 'std_msgs/msg/Header'


class BagError(GuidanceError):
    """The bag cannot be read: missing, not a rosbag2 folder, corrupt, or without what is needed."""


@dataclass(frozen=True)
class BagMessage:
    topic: str
    msgtype: str
    stamp_ns: int                 # header stamp (log time when the type has no header)
    data: bytes                   # CDR, as it travels over DDS
    log_ns: int = 0               # the bag's receive time
    msg: Any = field(default=None, compare=False)   # deserialised (rosbags type), None when not asked for


@dataclass(frozen=True)
class BagInfo:
    path: Path
    topics: dict[str, str]        # topic -> message type
    counts: dict[str, int]        # topic -> messages
    start_ns: int                 # log time of the first message
    end_ns: int                   # just after the log time of the last one
    custom_data: dict[str, str]   # metadata.yaml's custom_data (the simulator names its case there)

    def count(self, topic: str) -> int:
        return self.counts.get(topic, 0)


def header_stamp_ns(data: bytes) -> int:
    """Stamp of a serialized message that starts with std_msgs/Header (CDR, either endianness)."""
    if len(data) < 12:
        raise ValueError('message too short for a header')
    order = '<' if data[1] == 1 else '>'
    sec, nanosec = struct.unpack_from(f'{order}iI', data, 4)
    return sec * 1_000_000_000 + nanosec


def _check_folder(path: Path) -> None:
    if not path.exists():
        raise BagError(f'{path}: no such bag')
    if path.is_dir() and not (path / 'metadata.yaml').is_file():
        raise BagError(f'{path}: not a rosbag2 folder (no metadata.yaml)')


@contextlib.contextmanager
def open_bag(path: Path | str):
    """An open rosbags AnyReader of the bag; BagError instead of rosbags' own errors."""
    from rosbags.highlevel import AnyReader   # only reading bags needs rosbags
    path = Path(path)
    _check_folder(path)
    reader = AnyReader([path])
    try:
        reader.open()
    except Exception as err:   # rosbags, sqlite3, mcap and zstd raise many kinds
        raise BagError(f'{path}: cannot open the bag ({type(err).__name__}: {err})') from None
    try:
        yield reader
    finally:
        reader.close()


def bag_info(path: Path | str) -> BagInfo:
    """What the bag holds, from its index (no message is read)."""
    path = Path(path)
    with open_bag(path) as reader:
        types = {c.topic: c.msgtype for c in reader.connections}
        counts: dict[str, int] = {}
        for c in reader.connections:
            counts[c.topic] = counts.get(c.topic, 0) + c.msgcount
        start_ns, end_ns = reader.start_time, reader.end_time
    return BagInfo(path, types, counts, start_ns, end_ns, _custom_data(path))


def _custom_data(path: Path) -> dict[str, str]:
    meta = path / 'metadata.yaml' if path.is_dir() else path.parent / 'metadata.yaml'
    try:
        info = yaml.safe_load(meta.read_text())['rosbag2_bagfile_information']
    except (OSError, KeyError, TypeError, yaml.YAMLError):
        return {}
    return {str(k): str(v) for k, v in (info.get('custom_data') or {}).items()}


def messages(path: Path | str, topics: Iterable[str] | None = None, *,
             deserialise: bool = True) -> Iterator[BagMessage]:
    """The messages of the given topics (every topic when None), in the bag's order."""
    path = Path(path)
    wanted = None if topics is None else set(topics)
    with open_bag(path) as reader:
        connections = [c for c in reader.connections if wanted is None or c.topic in wanted]
        if not connections:   # rosbags reads every topic when given no connection
            return
        stamped = {c.msgtype: _starts_with_header(reader.typestore, c.msgtype) for c in connections}
        try:
            for conn, log_ns, raw in reader.messages(connections=connections):
                data = raw if isinstance(raw, bytes) else bytes(raw)
                stamp_ns = _stamp(path, conn.topic, data, log_ns, stamped[conn.msgtype])
                yield BagMessage(conn.topic, conn.msgtype, stamp_ns, data, log_ns,
                                 reader.deserialize(data, conn.msgtype) if deserialise else None)
        except BagError:
            raise
        except Exception as err:   # damage past the index shows only while reading
            raise BagError(f'{path}: cannot read the bag ({type(err).__name__}: {err})') from None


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


def read_topics(path: Path | str, topics: Iterable[str], *, deserialise: bool = True) -> dict[str, list[BagMessage]]:
    """{topic: [BagMessage, ...]} in bag order, with an (empty) list for every wanted topic."""
    wanted = tuple(topics)
    out: dict[str, list[BagMessage]] = {t: [] for t in wanted}
    for message in messages(path, wanted, deserialise=deserialise):
        out[message.topic].append(message)
    return out


def by_stamp(bag_messages: Iterable[BagMessage]) -> dict[int, Any]:
    """{stamp_ns: deserialised message}; a later message at the same stamp wins."""
    return {m.stamp_ns: m.msg for m in bag_messages}


@functools.lru_cache(maxsize=1)
def _jazzy_typestore() -> Any:
    from rosbags.typesys import Stores, get_typestore
    return get_typestore(Stores.ROS2_JAZZY)


def deserialise_cdr(data: bytes, msgtype: str) -> Any:
    """A raw message's CDR bytes as a rosbags message of ROS 2 Jazzy's type msgtype."""
    return _jazzy_typestore().deserialize_cdr(data, msgtype)


__all__ = ['BagError', 'BagInfo', 'BagMessage', 'bag_info', 'by_stamp', 'deserialise_cdr', 'header_stamp_ns',
           'messages', 'open_bag', 'read_topics']
