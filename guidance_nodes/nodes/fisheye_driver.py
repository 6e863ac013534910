"""fisheye_driver: V4L2 or uEye camera -> /fisheye/image_raw (bgr8) or its /compressed, + camera_info.

A capture thread reads the camera and publishes each frame with a CameraInfo from the rig file
carrying the same host-clock stamp. A missing camera, library or SDK at start-up ends the node
with one line; a camera lost while running is retried.
"""
from __future__ import annotations

import sys
import time

import numpy as np
from rclpy.node import Node
from sensor_msgs.msg import CameraInfo, CompressedImage, Image

from guidance_nodes import paths, topics
from guidance_nodes.drivers import CaptureLoop, DriverError, FrameSource, ReconnectPolicy, frame_mismatch
from guidance_nodes.drivers.bag_frames import BagFrameSource
from guidance_nodes.drivers.reporting import DriverReporter
from guidance_nodes.drivers.ueye_source import UEyeSource
from guidance_nodes.drivers.v4l2_source import V4L2Source
from guidance_nodes.rig import load_rig
from guidance_nodes.ros_support.diagnostics import NodeHealth
from guidance_nodes.ros_support.parameters import ParamSpec, declare_parameters
from guidance_nodes.ros_support.qos import STREAM_QOS
from guidance_nodes.ros_support.runner import run_node
from msg_adapters import array_to_image, bgr_to_compressed, camera_info_from_rig, make_header

PARAMS = (
    ParamSpec('rig_file', '', 'rig.yaml whose fisheye intrinsics fix the frame size and CameraInfo '
                              '(empty: config/rig.yaml)'),
    ParamSpec('source', 'v4l2', 'camera interface: v4l2 (OpenCV CAP_V4L2) or ueye (pyueye + IDS SDK)'),
    ParamSpec('replay_bag', '', 'a rosbag2 folder whose fisheye images replace the camera, looped '
                                '(to run live without cameras)'),
    ParamSpec('device', '/dev/video0', 'V4L2 device path (a /dev/v4l/by-id/... link survives replugging) or index'),
    ParamSpec('camera_id', 0, 'uEye camera id (0: the first camera found)'),
    ParamSpec('fps', 15.0, 'frames per second asked of the camera'),
    ParamSpec('exposure_us', 0.0, 'exposure time in microseconds; 0: automatic exposure'),
    ParamSpec('fourcc', 'MJPG', 'V4L2 pixel format asked for first (empty: the camera default)'),
    ParamSpec('binning', 2, 'uEye sensor binning (2: the UI-3580CP 2560x1920 sensor gives 1280x960)'),
    ParamSpec('compressed', False, 'publish /fisheye/image_raw/compressed (jpeg) instead of /fisheye/image_raw'),
    ParamSpec('jpeg_quality', 90, 'JPEG quality of the compressed topic (0-100)'),
    ParamSpec('read_timeout_s', 2.0, 'a camera that sends no frame for this long counts as lost'),
    ParamSpec('reconnect_initial_s', 0.5, 'first wait before reopening a lost camera'),
    ParamSpec('reconnect_max_s', 5.0, 'longest wait between attempts (the wait doubles up to it)'),
)


class FisheyeDriver(Node):
    NODE_NAME = 'fisheye_driver'

    def __init__(self, *, source: FrameSource | None = None) -> None:
        super().__init__(self.NODE_NAME)
        self.p = declare_parameters(self, PARAMS)
        self.rig = load_rig(self.p.rig_file or paths.default_rig_file())
        self.health = NodeHealth(self, 'fisheye')
        self.report = DriverReporter(self.health, self.get_logger())
        self.source = source or self._make_source()
        self.source.open()   # a DriverError here ends the node with one line (run_node)
        topic, kind = ((topics.FISHEYE_COMPRESSED, CompressedImage) if self.p.compressed
                       else (topics.FISHEYE_IMAGE, Image))
        self.image_pub = self.create_publisher(kind, topic, STREAM_QOS)
        self.info_pub = self.create_publisher(CameraInfo, topics.FISHEYE_INFO, STREAM_QOS)
        self.report.opened(self.source)
        policy = ReconnectPolicy(initial_delay_s=self.p.reconnect_initial_s, max_delay_s=self.p.reconnect_max_s)
        self.capture = CaptureLoop(self.source, on_frame=self._publish, on_status=self.report.capture_status,
                                   policy=policy, name='fisheye-capture')
        self.capture.start()

    def _make_source(self) -> FrameSource:
        size = dict(width=self.rig.fisheye.width, height=self.rig.fisheye.height, fps=self.p.fps,
                    exposure_us=self.p.exposure_us, read_timeout_s=self.p.read_timeout_s)
        if self.p.replay_bag:
            return BagFrameSource(self.p.replay_bag, camera='fisheye')
        if self.p.source == 'v4l2':
            return V4L2Source(device=self.p.device, fourcc=self.p.fourcc, **size)
        if self.p.source == 'ueye':
            return UEyeSource(camera_id=self.p.camera_id, binning=self.p.binning, **size)
        raise DriverError(f'parameter source must be v4l2 or ueye, got {self.p.source!r}')

    def _publish(self, stamp_ns: int, bgr: np.ndarray) -> None:
        self.health.frame_in()
        fisheye = self.rig.fisheye
        reason = frame_mismatch(bgr, width=fisheye.width, height=fisheye.height, channels=3,
                                dtype='uint8', camera='fisheye')
        if reason:
            self.report.mismatch(reason)
            return
        header = make_header(stamp_ns, fisheye.frame_id)
        self.image_pub.publish(bgr_to_compressed(bgr, header, quality=self.p.jpeg_quality) if self.p.compressed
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
