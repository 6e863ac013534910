# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Camera drivers without ROS.

Frame sources (OpenNI2, V4L2, uEye), capture thread, reconnection.
"""
from guidance_nodes.drivers.capture import CaptureLoop
from guidance_nodes.drivers.frame_check import depth_in_rig_units
from guidance_nodes.drivers.frame_check import frame_mismatch
from guidance_nodes.drivers.reconnect import ReconnectPolicy
from guidance_nodes.drivers.source import DriverError
from guidance_nodes.drivers.source import DriverMissing
from guidance_nodes.drivers.source import FrameSource
from guidance_nodes.drivers.source import host_stamp_ns
from guidance_nodes.drivers.source import SourceUnavailable

__all__ = ['CaptureLoop', 'ReconnectPolicy', 'FrameSource', 'DriverError', 'DriverMissing',
           'SourceUnavailable', 'host_stamp_ns', 'frame_mismatch', 'depth_in_rig_units']
