"""Camera drivers without ROS: frame sources (OpenNI2, V4L2, uEye), capture thread, reconnection."""
from guidance_nodes.drivers.capture import CaptureLoop
from guidance_nodes.drivers.frame_check import depth_in_rig_units, frame_mismatch
from guidance_nodes.drivers.reconnect import ReconnectPolicy
from guidance_nodes.drivers.source import (DriverError, DriverMissing, FrameSource,
                                           SourceUnavailable, host_stamp_ns)

__all__ = ['CaptureLoop', 'ReconnectPolicy', 'FrameSource', 'DriverError', 'DriverMissing',
           'SourceUnavailable', 'host_stamp_ns', 'frame_mismatch', 'depth_in_rig_units']
