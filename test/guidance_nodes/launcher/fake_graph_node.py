# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
A test-only node standing in for the graph: answers every fisheye frame on /guidance/sectors.

Parameters: drop_every (0: answer all; k: leave every k-th frame unanswered), die_after (exit 3
after that many frames; 0 never; only once when die_once_file is set: the file marks it done),
fail_at_start (log a reason and exit 1 before spinning), rig_file (required, like every graph
node).
"""
from __future__ import annotations

import math
from pathlib import Path
import sys

import rclpy
from rclpy.node import Node
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from sensor_msgs.msg import CompressedImage
from sensor_msgs.msg import Image
from sensor_msgs.msg import LaserScan
from std_msgs.msg import String


class FakeGraph(Node):

    def __init__(self):
        super().__init__('fake_graph', automatically_declare_parameters_from_overrides=True)
        self.params = {name: self.get_parameter_or(name,
                                                   rclpy.Parameter(name, value=default)).value
                       for name, default in (('drop_every', 0), ('die_after', 0),
                                             ('die_once_file', ''),
                                             ('fail_at_start', False))}
        rig = self.get_parameter_or('rig_file', rclpy.Parameter('rig_file', value='')).value
        if self.params['fail_at_start'] or not rig:
            raise RuntimeError(f'fake graph cannot start: rig_file={rig!r}')
        qos = QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE)
        self.sectors = self.create_publisher(LaserScan, '/guidance/sectors', qos)
        self.command = self.create_publisher(String, '/guidance/command', qos)
        self.frames = 0
        self.create_subscription(Image, '/fisheye/image_raw', self.on_frame, qos)
        self.create_subscription(CompressedImage, '/fisheye/image_raw/compressed', self.on_frame,
                                 qos)
        self.get_logger().info('fake graph up')

    def on_frame(self, msg) -> None:
        self.frames += 1
        once = self.params['die_once_file']
        if (self.params['die_after'] and self.frames >= self.params['die_after']
                and not (once and Path(once).exists())):
            if once:
                Path(once).touch()
            self.get_logger().error('fake graph dies on purpose')
            sys.exit(3)
        drop = self.params['drop_every']
        if drop and self.frames % drop == 0:
            return
        scan = LaserScan()
        scan.header.stamp, scan.header.frame_id = msg.header.stamp, 'user_footprint'
        scan.angle_min, scan.angle_increment = -math.radians(72), math.radians(36)
        scan.angle_max, scan.range_max = math.radians(72), 20.0
        scan.ranges = [1.0, 2.0, 7.5, 2.0, 1.0]
        self.sectors.publish(scan)
        self.command.publish(String(data='Front 15'))


def main() -> int:
    rclpy.init()
    try:
        try:
            node = FakeGraph()
        except RuntimeError as err:
            print(err, file=sys.stderr, flush=True)
            return 1
        try:
            rclpy.spin(node)
        except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
            pass
        return 0
    finally:
        rclpy.try_shutdown()


if __name__ == '__main__':
    sys.exit(main())
