# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The tf tree over real DDS: floor_plane (a real process) publishes /tf_static and /tf.

The test feeds depth frames of a bundled bag and checks, as RViz or Foxglove would see it:
a subscriber that joins late gets the rig's extrinsics from /tf_static (transient local),
camera_depth_optical_frame -> fisheye_optical_frame equal to the inverse of the rig file's
depth -> fisheye transform; every /floor/plane has a /tf message with the same stamp and the
same transform camera_depth_optical_frame -> user_footprint; and floor_plane is the one publisher.
"""
from __future__ import annotations

import os
from pathlib import Path
import subprocess
import sys
import time

from geometry_msgs.msg import TransformStamped
from guidance_nodes import paths
from guidance_nodes import topics
from guidance_nodes.rig import load_rig
from msg_adapters import stamp_to_ns
from msg_adapters import transform_to_matrix
import numpy as np
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import Image

tf2_msgs = pytest.importorskip('tf2_msgs.msg',
                               reason='tf2_msgs is not built (./setup.sh builds it into .venv)')

BAG = paths.bags_dir() / 'indoor1_natural'
RELIABLE = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
LATE_STATIC = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
FRAMES = 6


def depth_frames(bag: Path, count: int) -> list[Image]:
    from guidance_nodes.bag_reading import messages
    frames = [deserialize_message(m.data, Image) for m in messages(bag, (topics.DEPTH_IMAGE,),
                                                                   deserialise=False)]
    return frames[:count]


class TfWatcher:
    """floor_plane as a subprocess and a test node feeding it depth, listening to the tf topics."""

    def __init__(self, rig_file: Path) -> None:
        exe = Path(sys.executable).parent / 'floor_plane'
        self.proc = subprocess.Popen([str(exe), '--ros-args', '-p', f'rig_file:={rig_file}'],
                                     stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                     env=dict(os.environ))
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node('tf_tree_test', context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.depth_pub = self.node.create_publisher(Image, topics.DEPTH_IMAGE, RELIABLE)
        self.got: dict[str, list] = {'plane': [], 'tf': [], 'mask': [], 'static': []}
        self.node.create_subscription(TransformStamped, topics.FLOOR_PLANE,
                                      self.got['plane'].append, RELIABLE)
        self.node.create_subscription(tf2_msgs.TFMessage, topics.TF, self.got['tf'].append,
                                      RELIABLE)
        self.node.create_subscription(Image, topics.FLOOR_DEPTH_MASK, self.got['mask'].append,
                                      RELIABLE)

    def join_static_late(self) -> None:
        self.node.create_subscription(tf2_msgs.TFMessage, topics.TF_STATIC,
                                      self.got['static'].append, LATE_STATIC)

    def spin_until(self, predicate, timeout_s: float) -> bool:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if predicate():
                return True
            assert self.proc.poll() is None, f'floor_plane exited: {self.proc.stdout.read()}'
            self.executor.spin_once(timeout_sec=0.05)
        return predicate()

    def close(self) -> str:
        self.proc.terminate()
        try:
            out, _ = self.proc.communicate(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            out, _ = self.proc.communicate()
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)
        return out


def _matrix(transform) -> np.ndarray:
    return transform_to_matrix(transform)


@pytest.mark.skipif(not (BAG / 'metadata.yaml').is_file(), reason=f'bundled bag {BAG} is absent')
def test_floor_plane_publishes_the_tf_tree_to_a_subscriber_over_dds():
    rig = load_rig(BAG / 'rig.yaml')
    frames = depth_frames(BAG, FRAMES)
    watcher = TfWatcher(BAG / 'rig.yaml')
    try:
        assert watcher.spin_until(lambda: watcher.depth_pub.get_subscription_count() > 0
                                  and watcher.node.count_publishers(topics.TF) > 0,
                                  60.0), 'floor_plane did not come up'
        for frame in frames:   # one at a time: the depth mask answers every frame
            stamp = stamp_to_ns(frame.header.stamp)

            def answered():
                return stamp in {stamp_to_ns(m.header.stamp) for m in watcher.got['mask']}

            assert any(watcher.depth_pub.publish(frame) or watcher.spin_until(answered, 3.0)
                       for _ in range(10))
        planes = {stamp_to_ns(m.header.stamp): m for m in watcher.got['plane']}
        assert watcher.spin_until(lambda: len(watcher.got['tf']) >= len(planes), 10.0)
        watcher.join_static_late()   # long after floor_plane published it
        assert watcher.spin_until(lambda: watcher.got['static'], 10.0), '/tf_static is not latched'

        static = watcher.got['static'][-1].transforms
        assert [(t.header.frame_id,
                 t.child_frame_id) for t in static] == [(rig.depth.frame_id, rig.fisheye.frame_id)]
        # p_depth = T p_fisheye is the inverse of the rig file's p_fisheye = R p_depth + t.
        np.testing.assert_allclose(_matrix(static[0]) @ rig.T_fisheye_depth, np.eye(4), atol=1e-9)

        assert len(planes) >= FRAMES - 1, 'too few frames with a floor to test /tf'
        tf = {stamp_to_ns(t.header.stamp): t for m in watcher.got['tf'] for t in m.transforms}
        assert set(tf) == set(planes)
        for stamp, plane in planes.items():
            assert (tf[stamp].header.frame_id, tf[stamp].child_frame_id) == \
                (topics.DEPTH_FRAME, topics.FOOTPRINT_FRAME)
            np.testing.assert_array_equal(_matrix(tf[stamp]), _matrix(plane))

        publishers = {topic: sorted(i.node_name
                                    for i in watcher.node.get_publishers_info_by_topic(topic))
                      for topic in topics.TF_TOPICS}
        assert publishers == {topics.TF_STATIC: ['floor_plane'], topics.TF: ['floor_plane']}
        print(
            f'tf tree: {rig.depth.frame_id} -> {rig.fisheye.frame_id} on /tf_static by '
            f'{publishers[topics.TF_STATIC]}; '
            f'{topics.DEPTH_FRAME} -> {topics.FOOTPRINT_FRAME} on /tf by {publishers[topics.TF]}, '
            f'{len(tf)} of {len(frames)} captures')
    finally:
        log = watcher.close()
    assert 'Traceback' not in log, log
