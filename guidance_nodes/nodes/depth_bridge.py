# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
depth_bridge: OpenNI2 depth (Xtion or .oni recording) -> /depth/image_raw + /depth/camera_info.

A capture thread reads the device and publishes each frame as 16UC1 in the rig's depth_scale
units, with a CameraInfo from the rig file carrying the same host-clock stamp. A device that is
missing at start-up ends the node with one line; one lost while running is retried.
Parameters (read-only): rig_file and DepthDriverOptions.
"""
from __future__ import annotations

import sys

from guidance_nodes import topics
from guidance_nodes.drivers import depth_in_rig_units
from guidance_nodes.drivers import FrameSource
from guidance_nodes.drivers.driver_options import DepthDriverOptions
from guidance_nodes.ros_support.camera_driver import CameraDriverNode
from guidance_nodes.ros_support.camera_driver import PARAMS
from guidance_nodes.ros_support.runner import run_node
from msg_adapters import array_to_image
import numpy as np
from sensor_msgs.msg import Image

__all__ = ['DepthBridge', 'PARAMS', 'main']


class DepthBridge(CameraDriverNode):
    NODE_NAME = 'depth_bridge'
    CAMERA = 'depth'
    CHANNELS = 1
    DTYPE = 'uint16'
    INFO_TOPIC = topics.DEPTH_INFO

    def __init__(self, *, source: FrameSource | None = None) -> None:
        super().__init__(DepthDriverOptions(), source=source)

    def image_topic(self) -> tuple[str, type]:
        return topics.DEPTH_IMAGE, Image

    def image_message(self, frame: np.ndarray, header) -> Image:
        """Millimetres from the device in the rig's depth_scale units, 16UC1."""
        return array_to_image(depth_in_rig_units(frame, self.camera.depth_scale), '16UC1', header)


def main(args=None) -> int:
    return run_node(DepthBridge, args)


if __name__ == '__main__':
    sys.exit(main())
