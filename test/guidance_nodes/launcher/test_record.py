# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""BagRecorder: real rclpy messages over DDS, written byte for byte into a new rosbag2 folder."""
from __future__ import annotations

import threading
import time

from guidance_nodes import paths
from guidance_nodes.bag_reading import bag_info
from guidance_nodes.bag_reading import messages
from guidance_nodes.launcher.record import BagRecorder
from guidance_nodes.launcher.record import check_new_bag_path
from guidance_nodes.launcher.record import INPUT_TYPES
from guidance_nodes.launcher.record import OUTPUT_TYPES
from guidance_nodes.launcher.record import RecordError
from guidance_nodes.rig import load_rig
import numpy as np
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy


@pytest.fixture
def ros_node():
    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node('test_recorder', context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    try:
        yield node
    finally:
        executor.shutdown(timeout_sec=2.0)
        node.destroy_node()
        rclpy.shutdown(context=context)


def _wait(predicate, timeout_s=10.0):
    deadline = time.monotonic() + timeout_s
    while not predicate() and time.monotonic() < deadline:
        time.sleep(0.02)
    return predicate()


def test_outputs_are_recorded_exactly_with_their_types_and_the_rig(tmp_path, ros_node):
    from nav_msgs.msg import OccupancyGrid
    from sensor_msgs.msg import LaserScan
    from std_msgs.msg import String
    out = tmp_path / 'out_bag'
    recorder = BagRecorder(out, OUTPUT_TYPES, rig_file=paths.default_rig_file())
    recorder.attach(ros_node)
    reliable = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
    latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
    scan_pub = ros_node.create_publisher(LaserScan, '/guidance/sectors', reliable)
    cmd_pub = ros_node.create_publisher(String, '/guidance/command', reliable)
    # as map_server
    grid_pub = ros_node.create_publisher(OccupancyGrid, '/free_space/grid', latched)
    assert _wait(lambda: all(recorder.matched()[t] for t in ('/guidance/sectors',
                                                             '/guidance/command',
                                                             '/free_space/grid')))
    for i in range(5):
        scan = LaserScan()
        scan.header.stamp.sec, scan.header.stamp.nanosec = 100 + i, 7
        scan.header.frame_id = 'user_footprint'
        scan.ranges = [float(i), 1.0, 2.0, 3.0, 4.0]
        scan_pub.publish(scan)
        grid = OccupancyGrid()
        grid.header.stamp.sec = 100 + i
        grid.info.width, grid.info.height, grid.info.resolution = 4, 3, 0.05
        grid.data = [0, 100, -1, 0] * 3
        grid_pub.publish(grid)
        # keep-last-1 grid: the next only once this one is recorded (the graph publishes one per
        # capture)
        assert _wait(lambda: recorder.counts['/free_space/grid'] == i + 1)
    cmd_pub.publish(String(data='Front 7'))
    assert _wait(lambda: recorder.counts['/guidance/sectors'] == 5
                 and recorder.counts['/guidance/command'] == 1
                 and recorder.counts['/free_space/grid'] == 5)
    counts = recorder.close()
    assert counts['/guidance/sectors'] == 5 and counts['/floor/plane'] == 0

    assert (out / 'rig.yaml').read_bytes() == paths.default_rig_file().read_bytes()
    # ... so the recording states how the rig was worn: replayed, floor_plane takes that mount as
    # its prior.
    assert load_rig(out / 'rig.yaml').mount == load_rig(paths.default_rig_file()).mount is not None
    # every output has its connection, even when silent
    assert bag_info(out).topics == OUTPUT_TYPES
    msgs = {}
    for message in messages(out):
        msgs.setdefault(message.topic, []).append(message.msg)
    scans = msgs['/guidance/sectors']
    assert [s.header.stamp.sec for s in scans] == [100, 101, 102, 103, 104]
    assert np.allclose(scans[3].ranges, [3.0, 1.0, 2.0, 3.0,
                                         4.0]) and scans[3].header.frame_id == 'user_footprint'
    assert msgs['/guidance/command'][0].data == 'Front 7'
    assert msgs['/free_space/grid'][-1].data.tolist() == [0, 100, -1, 0] * 3


def test_an_existing_folder_is_never_overwritten(tmp_path):
    existing = tmp_path / 'mine'
    existing.mkdir()
    (existing / 'precious.txt').write_text('keep me')
    with pytest.raises(RecordError, match='exists already'):
        check_new_bag_path(existing)
    with pytest.raises(RecordError, match='exists already'):
        BagRecorder(existing, INPUT_TYPES)
    assert (existing / 'precious.txt').read_text() == 'keep me'
    assert sorted(p.name for p in existing.iterdir()) == ['precious.txt']


def test_writes_from_many_threads_end_up_in_the_bag(tmp_path):
    """Callbacks of a multi-threaded executor write concurrently; the bag gets every message."""
    from rclpy.serialization import serialize_message
    from std_msgs.msg import String
    recorder = BagRecorder(tmp_path / 'b', {'/guidance/command': 'std_msgs/msg/String'})
    data = serialize_message(String(data='Left 3'))
    threads = [threading.Thread(target=lambda: [recorder.write('/guidance/command',
                                                               data) for _ in range(50)])
               for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert recorder.close() == {'/guidance/command': 200}
    texts = [m.msg.data for m in messages(tmp_path / 'b')]
    assert texts == ['Left 3'] * 200
