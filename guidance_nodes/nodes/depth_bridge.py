"""depth_bridge: OpenNI2 depth (Xtion or .oni recording) -> /depth/image_raw + /depth/camera_info.

A capture thread reads the device and publishes each frame as 16UC1 in the rig's depth_scale
units, with a CameraInfo from the rig file carrying the same host-clock stamp. A device that is
missing at start-up ends the node with one line; one lost while running is retried.
Parameters (read-only): rig_file and DepthDriverOptions.
"""
from __future__ import annotations

import sys
import time

import numpy as np
from rclpy.node import Node
from sensor_msgs.msg import CameraInfo, Image

from guidance_nodes import paths, topics
from guidance_nodes.drivers import CaptureLoop, FrameSource, depth_in_rig_units, frame_mismatch
from guidance_nodes.drivers.driver_options import DepthDriverOptions
from guidance_nodes.drivers.reporting import DriverReporter
from guidance_nodes.rig import load_rig
from guidance_nodes.ros_support.diagnostics import NodeHealth
from guidance_nodes.ros_support.parameters import RIG_FILE, declare_options, declare_parameters
from guidance_nodes.ros_support.qos import CAPTURE_QOS
from guidance_nodes.ros_support.runner import run_node
from msg_adapters import array_to_image, camera_info_from_rig, make_header

PARAMS = (RIG_FILE,)   # node wiring; the rest are options (declare_options)


class DepthBridge(Node):
    NODE_NAME = 'depth_bridge'

    def __init__(self, *, source: FrameSource | None = None) -> None:
        super().__init__(self.NODE_NAME)
        self.rig = load_rig(declare_parameters(self, PARAMS).rig_file or paths.default_rig_file())
        self.options = declare_options(self, DepthDriverOptions())
        self.health = NodeHealth(self, 'depth')
        self.report = DriverReporter(self.health, self.get_logger())
        self.source = source or self.options.make_source(self.rig.depth)
        self.source.open()   # a DriverError here ends the node with one line (run_node)
        self.image_pub = self.create_publisher(Image, topics.relative(topics.DEPTH_IMAGE), CAPTURE_QOS)
        self.info_pub = self.create_publisher(CameraInfo, topics.relative(topics.DEPTH_INFO), CAPTURE_QOS)
        self.report.opened(self.source)
        self.capture = CaptureLoop(self.source, on_frame=self._publish, on_status=self.report.capture_status,
                                   policy=self.options.reconnect_policy(), name='depth-capture')
        self.capture.start()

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
