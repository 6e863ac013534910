"""fisheye_driver: V4L2 or uEye camera -> /fisheye/image_raw (bgr8) or its /compressed, + camera_info.

A capture thread reads the camera and publishes each frame with a CameraInfo from the rig file
carrying the same host-clock stamp. A missing camera, library or SDK at start-up ends the node
with one line; a camera lost while running is retried. Parameters (read-only): rig_file and
FisheyeDriverOptions.
"""
from __future__ import annotations

import sys
import time

import numpy as np
from rclpy.node import Node
from sensor_msgs.msg import CameraInfo, CompressedImage, Image

from guidance_nodes import paths, topics
from guidance_nodes.drivers import CaptureLoop, FrameSource, frame_mismatch
from guidance_nodes.drivers.driver_options import FisheyeDriverOptions
from guidance_nodes.drivers.reporting import DriverReporter
from guidance_nodes.rig import load_rig
from guidance_nodes.ros_support.diagnostics import NodeHealth
from guidance_nodes.ros_support.parameters import RIG_FILE, declare_options, declare_parameters
from guidance_nodes.ros_support.qos import CAPTURE_QOS
from guidance_nodes.ros_support.runner import run_node
from msg_adapters import array_to_image, bgr_to_compressed, camera_info_from_rig, make_header

PARAMS = (RIG_FILE,)   # node wiring; the rest are options (declare_options)


class FisheyeDriver(Node):
    NODE_NAME = 'fisheye_driver'

    def __init__(self, *, source: FrameSource | None = None) -> None:
        super().__init__(self.NODE_NAME)
        self.rig = load_rig(declare_parameters(self, PARAMS).rig_file or paths.default_rig_file())
        self.options = declare_options(self, FisheyeDriverOptions())
        self.health = NodeHealth(self, 'fisheye')
        self.report = DriverReporter(self.health, self.get_logger())
        self.source = source or self.options.make_source(self.rig.fisheye)
        self.source.open()   # a DriverError here ends the node with one line (run_node)
        topic, kind = ((topics.FISHEYE_COMPRESSED, CompressedImage) if self.options.compressed
                       else (topics.FISHEYE_IMAGE, Image))
        self.image_pub = self.create_publisher(kind, topics.relative(topic), CAPTURE_QOS)
        self.info_pub = self.create_publisher(CameraInfo, topics.relative(topics.FISHEYE_INFO), CAPTURE_QOS)
        self.report.opened(self.source)
        self.capture = CaptureLoop(self.source, on_frame=self._publish, on_status=self.report.capture_status,
                                   policy=self.options.reconnect_policy(), name='fisheye-capture')
        self.capture.start()

    def _publish(self, stamp_ns: int, bgr: np.ndarray) -> None:
        self.health.frame_in()
        fisheye = self.rig.fisheye
        reason = frame_mismatch(bgr, width=fisheye.width, height=fisheye.height, channels=3,
                                dtype='uint8', camera='fisheye')
        if reason:
            self.report.mismatch(reason)
            return
        header = make_header(stamp_ns, fisheye.frame_id)
        self.image_pub.publish(bgr_to_compressed(bgr, header, quality=self.options.jpeg_quality) if self.options.compressed
                               else array_to_image(bgr, 'bgr8', header))
        self.info_pub.publish(camera_info_from_rig(fisheye, header))
        self.report.published((time.time_ns() - stamp_ns) * 1e-9)

    def destroy_node(self) -> None:
        if hasattr(self, 'capture'):
            self.capture.stop()
        super().destroy_node()


def main(args=None) -> int:
    return run_node(FisheyeDriver, args)


if __name__ == '__main__':
    sys.exit(main())
