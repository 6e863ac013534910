# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
bag_reading.

Messages with their header stamps, deserialised or raw; one clear BagError for a bad bag.
"""
from __future__ import annotations

from pathlib import Path

from guidance_nodes.bag_reading import bag_info
from guidance_nodes.bag_reading import BagError
from guidance_nodes.bag_reading import by_stamp
from guidance_nodes.bag_reading import deserialise_cdr
from guidance_nodes.bag_reading import header_stamp_ns
from guidance_nodes.bag_reading import messages
from guidance_nodes.bag_reading import read_topics
import numpy as np
import pytest
from rosbags.rosbag2 import StoragePlugin
from rosbags.rosbag2 import Writer
from rosbags.typesys import get_typestore
from rosbags.typesys import Stores

TS = get_typestore(Stores.ROS2_JAZZY)
S = 1_000_000_000


def _image(stamp_ns: int, value: int) -> bytes:
    Image, Header, Time = (TS.types[t] for t in ('sensor_msgs/msg/Image', 'std_msgs/msg/Header',
                                                 'builtin_interfaces/msg/Time'))
    sec, nanosec = divmod(stamp_ns, S)
    msg = Image(header=Header(stamp=Time(sec=sec, nanosec=nanosec), frame_id='cam'), height=1,
                width=2,
                encoding='mono8', is_bigendian=0, step=2, data=np.array([value, value], np.uint8))
    return TS.serialize_cdr(msg, 'sensor_msgs/msg/Image')


def _write(path: Path, *, storage: StoragePlugin = StoragePlugin.SQLITE3,
           broken_image: bool = False) -> None:
    """Images stamped 10 s, 11 s, 12 s (logged 5 ms later) and Strings between them (no header)."""
    writer = Writer(path, version=9, storage_plugin=storage)
    writer.set_custom_data('guidance_sim.case', 'tiny')
    writer.open()
    image = writer.add_connection('/camera', 'sensor_msgs/msg/Image', typestore=TS)
    text = writer.add_connection('/said', 'std_msgs/msg/String', typestore=TS)
    writer.add_connection('/silent', 'std_msgs/msg/String', typestore=TS)
    for k in range(3):
        stamp = (10 + k) * S
        writer.write(image, stamp + 5_000_000, b'\x00\x01' if broken_image else _image(stamp, k))
        writer.write(text, stamp + 7_000_000,
                     TS.serialize_cdr(TS.types['std_msgs/msg/String'](data=f'n{k}'),
                                      'std_msgs/msg/String'))
    writer.close()


def test_messages_come_with_their_header_stamps_deserialised_or_raw(tmp_path):
    _write(tmp_path / 'bag')
    got = list(messages(tmp_path / 'bag', ('/camera', '/said')))
    assert [(m.topic, m.stamp_ns) for m in got] == [('/camera', 10 * S),
                                                    ('/said', 10 * S + 7_000_000),
                                                    ('/camera', 11 * S),
                                                    ('/said', 11 * S + 7_000_000),
                                                    ('/camera', 12 * S),
                                                    ('/said', 12 * S + 7_000_000)]
    images = [m for m in got if m.topic == '/camera']
    # stamps are not log times
    assert [m.log_ns for m in images] == [(10 + k) * S + 5_000_000 for k in range(3)]
    assert [int(m.msg.data[0]) for m in images] == [0, 1, 2] and images[
        0
    ].msgtype == 'sensor_msgs/msg/Image'
    assert [m.msg.data for m in got if m.topic == '/said'] == ['n0', 'n1', 'n2']
    raw = list(messages(tmp_path / 'bag', ('/camera',), deserialise=False))
    assert all(m.msg is None for m in raw) and [m.data for m in raw] == [m.data for m in images]
    assert header_stamp_ns(raw[1].data) == 11 * S
    assert deserialise_cdr(raw[2].data, raw[2].msgtype).header.frame_id == 'cam'
    assert len(list(messages(tmp_path / 'bag'))) == 6                     # None: every topic
    by_topic = read_topics(tmp_path / 'bag', ('/said', '/silent', '/absent'))
    assert [len(by_topic[t]) for t in ('/said', '/silent', '/absent')] == [3, 0, 0]
    assert sorted(by_stamp(images)) == [10 * S, 11 * S, 12 * S]


def test_bag_info_reads_the_index_and_custom_data(tmp_path):
    _write(tmp_path / 'bag', storage=StoragePlugin.MCAP)
    info = bag_info(tmp_path / 'bag')
    assert info.topics == {'/camera': 'sensor_msgs/msg/Image', '/said': 'std_msgs/msg/String',
                           '/silent': 'std_msgs/msg/String'}
    assert (info.count('/camera'), info.count('/silent'), info.count('/absent')) == (3, 0, 0)
    # end: just after
    assert (info.start_ns, info.end_ns) == (10 * S + 5_000_000, 12 * S + 7_000_000 + 1)
    assert info.custom_data == {'guidance_sim.case': 'tiny'}


def test_a_missing_or_broken_bag_is_one_bag_error_naming_it(tmp_path):
    with pytest.raises(BagError, match='no such bag'):
        bag_info(tmp_path / 'missing')
    with pytest.raises(BagError, match='no such bag'):
        list(messages(tmp_path / 'missing'))
    (tmp_path / 'folder').mkdir()
    with pytest.raises(BagError, match='not a rosbag2 folder'):
        bag_info(tmp_path / 'folder')
    _write(tmp_path / 'corrupt')
    [db] = list((tmp_path / 'corrupt').glob('*.db3'))
    db.write_bytes(b'this is not an sqlite database' * 100)
    with pytest.raises(BagError, match=f'{tmp_path / "corrupt"}: cannot open the bag'):
        list(messages(tmp_path / 'corrupt'))
    _write(tmp_path / 'cut', storage=StoragePlugin.MCAP)
    [mcap] = list((tmp_path / 'cut').glob('*.mcap'))
    mcap.write_bytes(mcap.read_bytes()[:len(mcap.read_bytes()) // 2])
    with pytest.raises(BagError, match='cannot'):
        list(messages(tmp_path / 'cut'))
    _write(tmp_path / 'short', broken_image=True)
    with pytest.raises(BagError, match='a /camera message has no readable header'):
        list(messages(tmp_path / 'short', deserialise=False))
