"""depth_bridge: OpenNI2 depth (Xtion or .oni recording) -> /depth/image_raw + /depth/camera_info.

A capture thread reads the device and publishes each frame as 16UC1 in the rig's depth_scale
units, with a CameraInfo from the rig file carrying the same host-clock stamp. A device that is
missing at start-up ends the node with one line; one lost while running is retried.
"""
from __future__ import annotations

import sys
import time

import numpy as np
from rclpy.node import Node
from sensor_msgs.msg import CameraInfo, Image

from guidance_nodes import paths, topics
from guidance_nodes.drivers import (CaptureLoop, FrameSource, ReconnectPolicy, depth_in_rig_units,
                                    frame_mismatch)
from guidance_nodes.drivers.bag_frames import BagFrameSource
from guidance_nodes.drivers.openni_source import OpenNISource
from guidance_nodes.drivers.reporting import DriverReporter
from guidance_nodes.rig import load_rig
from guidance_nodes.ros_support.diagnostics import NodeHealth
from guidance_nodes.ros_support.parameters import ParamSpec, declare_parameters
from guidance_nodes.ros_support.qos import STREAM_QOS
from guidance_nodes.ros_support.runner import run_node
from msg_adapters import array_to_image, camera_info_from_rig, make_header

PARAMS = (
    ParamSpec('rig_file', '', 'rig.yaml whose depth intrinsics fix the frame size and CameraInfo '
                              '(empty: config/rig.yaml)'),
    ParamSpec('uri', '', 'OpenNI2 device URI, or an .oni recording to replay; empty: the first device'),
    ParamSpec('replay_bag', '', 'a rosbag2 folder whose /depth/image_raw replaces the device, looped '
                                '(to run live without cameras)'),
    ParamSpec('library_dir', '', 'folder of libOpenNI2.so (empty: OPENNI2_REDIST64 or the system folders)'),
    ParamSpec('fps', 30, 'depth frames per second asked of the device'),
    ParamSpec('read_timeout_s', 2.0, 'a device that sends no frame for this long counts as lost'),
    ParamSpec('reconnect_initial_s', 0.5, 'first wait before reopening a lost device'),
    ParamSpec('reconnect_max_s', 5.0, 'longest wait between attempts (the wait doubles up to it)'),
)


class DepthBridge(Node):
    NODE_NAME = 'depth_bridge'

    def __init__(self, *, source: FrameSource | None = None) -> None:
        super().__init__(self.NODE_NAME)
        self.p = declare_parameters(self, PARAMS)
        self.rig = load_rig(self.p.rig_file or paths.default_rig_file())
        self.health = NodeHealth(self, 'depth')
        self.report = DriverReporter(self.health, self.get_logger())
        self.source = source or self._make_source()
        self.source.open()   # a DriverError here ends the node with one line (run_node)
        self.image_pub = self.create_publisher(Image, topics.DEPTH_IMAGE, STREAM_QOS)
        self.info_pub = self.create_publisher(CameraInfo, topics.DEPTH_INFO, STREAM_QOS)
        self.report.opened(self.source)
        policy = ReconnectPolicy(initial_delay_s=self.p.reconnect_initial_s, max_delay_s=self.p.reconnect_max_s)
        self.capture = CaptureLoop(self.source, on_frame=self._publish, on_status=self.report.capture_status,
                                   policy=policy, name='depth-capture')
        self.capture.start()

    def _make_source(self) -> FrameSource:
        if self.p.replay_bag:
            return BagFrameSource(self.p.replay_bag, camera='depth')
        return OpenNISource(uri=self.p.uri, library_dir=self.p.library_dir, width=self.rig.depth.width,
                            height=self.rig.depth.height, fps=self.p.fps, read_timeout_s=self.p.read_timeout_s)

    def _publish(self, stamp_ns: int, depth_mm: np.ndarray) -> None:
        self.health.frame_in()
        depth = self.rig.depth
        reason = frame_mismatch(depth_mm, width=depth.width, height=depth.height, channels=1,
                                dtype='uint16', camera='depth')
        if reason:
            self.report.mismatch(reason)
            return
        header = make_header(stamp_ns, depth.frame_id)
        self.image_pub.publish(array_to_image(depth_in_rig_units(depth_mm, depth.depth_scale), '16UC1', header))
        self.info_pub.publish(camera_info_from_rig(depth, header))
        self.report.published((time.time_ns() - stamp_ns) * 1e-9)

    def destroy_node(self) -> None:
        if hasattr(self, 'capture'):
            self.capture.stop()
        super().destroy_node()


def main(args=None) -> int:
    return run_node(DepthBridge, args)


if __name__ == '__main__':
    sys.exit(main())
