# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
CameraDriverNode.

The part both camera drivers share (source, capture thread, checks, publishing).

A frame source is opened at start-up (a DriverError ends the node with one line, run_node), a
capture thread reads it, and each frame is checked against the rig's size and type before it is
published with a CameraInfo from the rig file carrying the same host-clock stamp. A subclass names
its camera, its image topic and type, and turns a frame into the image message.
"""
from __future__ import annotations

import time

from guidance_nodes import paths
from guidance_nodes import topics
from guidance_nodes.drivers import CaptureLoop
from guidance_nodes.drivers import frame_mismatch
from guidance_nodes.drivers import FrameSource
from guidance_nodes.drivers.driver_options import CaptureOptions
from guidance_nodes.drivers.reporting import DriverReporter
from guidance_nodes.rig import DepthIntrinsics
from guidance_nodes.rig import FisheyeIntrinsics
from guidance_nodes.rig import load_rig
from guidance_nodes.ros_support.diagnostics import NodeHealth
from guidance_nodes.ros_support.parameters import declare_options
from guidance_nodes.ros_support.parameters import declare_parameters
from guidance_nodes.ros_support.parameters import RIG_FILE
from guidance_nodes.ros_support.qos import CAPTURE_QOS
from msg_adapters import camera_info_from_rig
from msg_adapters import make_header
import numpy as np
from rclpy.node import Node
from sensor_msgs.msg import CameraInfo

PARAMS = (RIG_FILE,)   # node wiring; the rest are options (declare_options)


class CameraDriverNode(Node):
    """One camera of the rig published from a frame source; subclasses fill in the class fields."""

    NODE_NAME = ''
    CAMERA = ''            # the rig's camera: 'depth' or 'fisheye'
    CHANNELS = 1
    DTYPE = 'uint8'
    INFO_TOPIC = ''

    def __init__(self, options: CaptureOptions, *, source: FrameSource | None) -> None:
        super().__init__(self.NODE_NAME)
        self.rig = load_rig(declare_parameters(self, PARAMS).rig_file or paths.default_rig_file())
        self.options = declare_options(self, options)
        self.camera: DepthIntrinsics | FisheyeIntrinsics = getattr(self.rig, self.CAMERA)
        self.health = NodeHealth(self, self.CAMERA)
        self.report = DriverReporter(self.health, self.get_logger())
        self.source = source or self.options.make_source(self.camera)
        self.source.open()   # a DriverError here ends the node with one line (run_node)
        image_topic, image_type = self.image_topic()
        self.image_pub = self.create_publisher(image_type, topics.relative(image_topic),
                                               CAPTURE_QOS)
        self.info_pub = self.create_publisher(CameraInfo, topics.relative(self.INFO_TOPIC),
                                              CAPTURE_QOS)
        self.report.opened(self.source)
        self.capture = CaptureLoop(self.source, on_frame=self._publish,
                                   on_status=self.report.capture_status,
                                   policy=self.options.reconnect_policy(),
                                   name=f'{self.CAMERA}-capture')
        self.capture.start()

    def image_topic(self) -> tuple[str, type]:
        """Return the image topic and its message type."""
        raise NotImplementedError

    def image_message(self, frame: np.ndarray, header):
        """Build the image message of a checked frame."""
        raise NotImplementedError

    def _publish(self, stamp_ns: int, frame: np.ndarray) -> None:
        self.health.frame_in()
        reason = frame_mismatch(frame, width=self.camera.width, height=self.camera.height,
                                channels=self.CHANNELS, dtype=self.DTYPE, camera=self.CAMERA)
        if reason:
            self.report.mismatch(reason)
            return
        header = make_header(stamp_ns, self.camera.frame_id)
        self.image_pub.publish(self.image_message(frame, header))
        self.info_pub.publish(camera_info_from_rig(self.camera, header))
        self.report.published((time.time_ns() - stamp_ns) * 1e-9)

    def destroy_node(self) -> None:
        if hasattr(self, 'capture'):
            self.capture.stop()
        super().destroy_node()
