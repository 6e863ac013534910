# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
fisheye_driver.

V4L2 or uEye camera -> /fisheye/image_raw (bgr8) or its /compressed, + camera_info.

A capture thread reads the camera and publishes each frame with a CameraInfo from the rig file
carrying the same host-clock stamp. A missing camera, library or SDK at start-up ends the node
with one line; a camera lost while running is retried. Parameters (read-only): rig_file and
FisheyeDriverOptions.
"""
from __future__ import annotations

import sys

from guidance_nodes import topics
from guidance_nodes.drivers import FrameSource
from guidance_nodes.drivers.driver_options import FisheyeDriverOptions
from guidance_nodes.ros_support.camera_driver import CameraDriverNode
from guidance_nodes.ros_support.camera_driver import PARAMS
from guidance_nodes.ros_support.runner import run_node
from msg_adapters import array_to_image
from msg_adapters import bgr_to_compressed
import numpy as np
from sensor_msgs.msg import CompressedImage
from sensor_msgs.msg import Image

__all__ = ['FisheyeDriver', 'PARAMS', 'main']


class FisheyeDriver(CameraDriverNode):
    NODE_NAME = 'fisheye_driver'
    CAMERA = 'fisheye'
    CHANNELS = 3
    DTYPE = 'uint8'
    INFO_TOPIC = topics.FISHEYE_INFO

    def __init__(self, *, source: FrameSource | None = None) -> None:
        super().__init__(FisheyeDriverOptions(), source=source)

    def image_topic(self) -> tuple[str, type]:
        return ((topics.FISHEYE_COMPRESSED, CompressedImage) if self.options.compressed
                else (topics.FISHEYE_IMAGE, Image))

    def image_message(self, frame: np.ndarray, header) -> Image | CompressedImage:
        """bgr8, or JPEG at the options' quality when compressed."""
        if self.options.compressed:
            return bgr_to_compressed(frame, header, quality=self.options.jpeg_quality)
        return array_to_image(frame, 'bgr8', header)


def main(args=None) -> int:
    return run_node(FisheyeDriver, args)


if __name__ == '__main__':
    sys.exit(main())
