# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Record topics of a running graph, byte for byte, into a NEW rosbag2 folder.

    check_new_bag_path(out)              # GuidanceError (RecordError) if it exists; do it first
    recorder = BagRecorder(out, {'/guidance/sectors': 'sensor_msgs/msg/LaserScan', ...},
                           rig_file=rig_path)     # creates the folder, copies rig.yaml into it
    recorder.attach(node)                 # one raw subscription per topic on an rclpy node
    ... spin the node (any executor, any thread) ...
    counts = recorder.close()             # {topic: messages written}; finishes metadata.yaml

Messages arrive serialized (`create_subscription(..., raw=True)`) and go straight to the rosbags
Writer with the Jazzy message definition of their type, so nothing is converted and nothing is
lost. `OUTPUT_TYPES` (the contract's outputs) and `INPUT_TYPES` (the sensor inputs) are ready-made
maps. Recorded log time is the wall-clock receive time; a nothing-recorded topic still gets its
connection. Latched topics (/tf_static) are subscribed transient-local, so the one message sent
before the recording began still arrives (as rosbag2 records /tf_static). One writer thread owns
the bag, so callbacks only queue; close() writes what is queued, then returns. The database is
committed at least every COMMIT_EVERY_S: a recorder killed with SIGKILL (or a power cut) loses at
most the last second; `guidance-launch reindex OUT_BAG` then writes the metadata.yaml that close()
would have written (launcher/reindex.py).
"""

from __future__ import annotations

import importlib
from pathlib import Path
import queue
import shutil
import threading
import time

from guidance_nodes import topics
from guidance_nodes.errors import GuidanceError
from rosbags.rosbag2 import StoragePlugin
from rosbags.rosbag2 import Writer
from rosbags.typesys import get_typestore
from rosbags.typesys import Stores

OUTPUT_TYPES = {
    topics.FLOOR_PLANE: 'geometry_msgs/msg/TransformStamped',
    topics.FLOOR_DEPTH_MASK: 'sensor_msgs/msg/Image',
    topics.FLOOR_POINTS: 'sensor_msgs/msg/PointCloud2',
    topics.OBSTACLE_POINTS: 'sensor_msgs/msg/PointCloud2',
    topics.FLOOR_EXPANDED_MASK: 'sensor_msgs/msg/Image',
    topics.FLOOR_DROPS: 'sensor_msgs/msg/LaserScan',   # internal, recorded for replays and scoring
    topics.FREE_SPACE_SCAN: 'sensor_msgs/msg/LaserScan',
    topics.FREE_SPACE_GRID: 'nav_msgs/msg/OccupancyGrid',
    topics.DOOR_POSES: 'geometry_msgs/msg/PoseArray',
    topics.DOOR_MARKERS: 'visualization_msgs/msg/MarkerArray',
    topics.GUIDANCE_SECTORS: 'sensor_msgs/msg/LaserScan',
    topics.GUIDANCE_COMMAND: 'std_msgs/msg/String',
    topics.GUIDANCE_OVERLAY: 'sensor_msgs/msg/Image',
    topics.TF: 'tf2_msgs/msg/TFMessage',
    topics.TF_STATIC: 'tf2_msgs/msg/TFMessage',
}
LATCHED_TOPICS = frozenset({topics.TF_STATIC})   # published once, transient local
DIAGNOSTICS_TYPES = {topics.DIAGNOSTICS: 'diagnostic_msgs/msg/DiagnosticArray'}
INPUT_TYPES = {
    topics.DEPTH_IMAGE: 'sensor_msgs/msg/Image', topics.DEPTH_INFO: 'sensor_msgs/msg/CameraInfo',
    topics.FISHEYE_IMAGE: 'sensor_msgs/msg/Image',
    topics.FISHEYE_COMPRESSED: 'sensor_msgs/msg/CompressedImage',
    topics.FISHEYE_INFO: 'sensor_msgs/msg/CameraInfo'}
_TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
COMMIT_EVERY_S = 1.0   # a crash loses at most this much of the recording


class RecordError(GuidanceError):
    """The output bag cannot be written (it exists already, or its folder cannot be created)."""


def check_new_bag_path(path: Path | str) -> Path:
    """
    Return the path as a Path if nothing is there yet.

    RecordError otherwise (nothing is ever overwritten).
    """
    path = Path(path)
    if path.exists() or path.is_symlink():
        raise RecordError(
            f'{path} exists already; choose a new folder (recordings are never overwritten)'
        )
    if path.parent.exists() and not path.parent.is_dir():
        raise RecordError(f'{path.parent} is not a folder')
    return path


def message_class(msgtype: str) -> type:
    """'sensor_msgs/msg/Image' -> the rclpy message class."""
    package, _msg, name = msgtype.split('/')
    return getattr(importlib.import_module(f'{package}.msg'), name)


def recording_qos(topic: str = ''):
    """
    Reliable, deep enough for bursts.

    Volatile (matches volatile and transient-local publishers) except for a latched topic, whose
    last message is only delivered to a transient-local reader.
    """
    from rclpy.qos import DurabilityPolicy
    from rclpy.qos import HistoryPolicy
    from rclpy.qos import QoSProfile
    from rclpy.qos import ReliabilityPolicy

    durability = (
        DurabilityPolicy.TRANSIENT_LOCAL if topic in LATCHED_TOPICS else DurabilityPolicy.VOLATILE
    )
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=200,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=durability)


def _commit(writer: Writer) -> None:
    """
    Make what was written so far durable.

    rosbags' sqlite3 writer commits only when it closes (its `storage.conn`, a sqlite3 connection:
    rosbags 0.11); an mcap writer has nothing to commit.
    """
    conn = getattr(writer.storage, 'conn', None)
    if conn is not None:
        conn.commit()


class BagRecorder:
    """
    Writes every message of `topics_and_types` ({topic: 'pkg/msg/Type'}) to a new rosbag2 folder.

    One writer thread owns the bag (sqlite objects must stay in their thread); write() only queues,
    so subscription callbacks never wait for the disk.
    """

    def __init__(self, path: Path | str, topics_and_types: dict[str, str], *, rig_file: Path | str
                 | None = None,
                 storage: StoragePlugin = StoragePlugin.SQLITE3):
        self.path = check_new_bag_path(path)
        self._types = dict(topics_and_types)
        self._lock = threading.Lock()
        self._subscriptions: list = []
        self._node = None
        self.counts = dict.fromkeys(self._types, 0)
        self.error: str | None = None
        self._queue: queue.SimpleQueue = queue.SimpleQueue()
        opened: queue.SimpleQueue = queue.SimpleQueue()
        self._thread = threading.Thread(target=self._write_loop, args=(storage, rig_file, opened),
                                        name=f'record-{self.path.name}', daemon=True)
        self._thread.start()
        failure = opened.get()
        if failure is not None:
            self._thread.join()
            raise RecordError(f'cannot create {self.path}: {failure}')
        self._open = True

    def attach(self, node) -> None:
        """
        Subscribe (raw) to every topic on an rclpy node.

        Messages are written from its callbacks.
        """
        self._node = node
        for topic, msgtype in self._types.items():
            self._subscriptions.append(node.create_subscription(
                message_class(msgtype), topic, self._writer_for(topic), recording_qos(topic),
                raw=True))

    def matched(self) -> dict[str, int]:
        """{topic: publishers matched so far} (to wait until the graph's outputs are connected)."""
        return {sub.topic_name: sub.get_publisher_count() for sub in self._subscriptions}

    def write(self, topic: str, data: bytes, *, timestamp_ns: int | None = None) -> None:
        """Queue one serialized (CDR) message of a recorded topic for the writer thread."""
        with self._lock:
            if self._open and self.error is None:
                self.counts[topic] += 1
                self._queue.put((topic, timestamp_ns or time.time_ns(), data))

    def close(self) -> dict[str, int]:
        """Unsubscribe, write what is queued, finish the bag (metadata.yaml); {topic: messages}."""
        if self._node is not None:
            for sub in self._subscriptions:
                self._node.destroy_subscription(sub)
            self._subscriptions, self._node = [], None
        with self._lock:
            was_open, self._open = self._open, False
        if was_open:
            self._queue.put(None)
            self._thread.join()
        if self.error:
            raise RecordError(f'{self.path}: {self.error}')
        return dict(self.counts)

    def _write_loop(self, storage: StoragePlugin, rig_file, opened: queue.SimpleQueue) -> None:
        try:
            writer = Writer(self.path, version=9, storage_plugin=storage)
            writer.open()
            connections = {topic: writer.add_connection(topic, msgtype, typestore=_TYPESTORE)
                           for topic, msgtype in self._types.items()}
            if rig_file is not None:
                shutil.copyfile(rig_file, self.path / 'rig.yaml')
        except Exception as err:   # rosbags' WriterError, OSError, ...
            opened.put(f'{type(err).__name__}: {err}')
            return
        opened.put(None)
        uncommitted, committed_at = 0, time.monotonic()
        try:
            while True:
                try:
                    item = self._queue.get(timeout=COMMIT_EVERY_S / 2)
                except queue.Empty:
                    item = ()
                if item is None:
                    break
                if item:
                    topic, timestamp_ns, data = item
                    writer.write(connections[topic], timestamp_ns, data)
                    uncommitted += 1
                if uncommitted and time.monotonic() - committed_at >= COMMIT_EVERY_S:
                    _commit(writer)
                    uncommitted, committed_at = 0, time.monotonic()
        except Exception as err:   # a full disk: keep what was written, say why
            self.error = f'recording stopped: {type(err).__name__}: {err}'
        finally:
            writer.close()

    def __enter__(self) -> 'BagRecorder':
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def _writer_for(self, topic: str):
        def on_message(data: bytes) -> None:
            self.write(topic, data)
        return on_message
