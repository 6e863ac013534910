# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Options of the two camera drivers and the frame source each makes.

The drivers are depth_bridge and fisheye_driver. The one source of the drivers' parameter
defaults, descriptions and ranges (guidance_nodes.options). They are read-only at runtime: a
device is opened with them.
"""
from __future__ import annotations

from dataclasses import dataclass

from guidance_nodes.drivers.bag_frames import BagFrameSource
from guidance_nodes.drivers.openni_source import OpenNISource
from guidance_nodes.drivers.reconnect import ReconnectPolicy
from guidance_nodes.drivers.source import DriverError
from guidance_nodes.drivers.source import FrameSource
from guidance_nodes.drivers.ueye_source import UEyeSource
from guidance_nodes.drivers.v4l2_source import V4L2Source
from guidance_nodes.errors import GuidanceError
from guidance_nodes.options import option
from guidance_nodes.rig import DepthIntrinsics
from guidance_nodes.rig import FisheyeIntrinsics

_REPLAY_BAG = (
    'a rosbag2 folder whose {} frames replace the {}, looped (to run live without cameras)'
)


@dataclass(frozen=True)
class CaptureOptions:
    """When a camera counts as lost, and how its reopening is paced."""

    read_timeout_s: float = option(2.0,
                                   'a camera that sends no frame for this long counts as lost (s)',
                                   low=0.1, high=60.0)
    reconnect_initial_s: float = option(
        ReconnectPolicy.initial_delay_s, 'first wait before reopening a lost camera (s)', low=0.01,
        high=60.0)
    reconnect_max_s: float = option(ReconnectPolicy.max_delay_s,
                                    'longest wait between attempts: the wait doubles up to it (s)',
                                    low=0.01, high=600.0)

    def __post_init__(self) -> None:
        if self.reconnect_initial_s > self.reconnect_max_s:
            raise GuidanceError(
                f'reconnect_initial_s ({self.reconnect_initial_s}) must not exceed '
                f'reconnect_max_s ({self.reconnect_max_s})')

    def reconnect_policy(self) -> ReconnectPolicy:
        return ReconnectPolicy(initial_delay_s=self.reconnect_initial_s,
                               max_delay_s=self.reconnect_max_s)


@dataclass(frozen=True)
class DepthDriverOptions(CaptureOptions):
    """The depth camera (OpenNI2): which device, how fast."""

    uri: str = option(
        '', 'OpenNI2 device URI (1d27/0601@1/5), or an .oni recording to replay; empty: the first '
        'device')
    replay_bag: str = option('', _REPLAY_BAG.format('/depth/image_raw', 'device'))
    library_dir: str = option(
        '', 'folder of libOpenNI2.so (empty: OPENNI2_REDIST64 or the system folders)'
    )
    fps: int = option(30, 'depth frames per second asked of the device', low=1, high=120)

    def make_source(self, depth: DepthIntrinsics) -> FrameSource:
        """Make the frame source these options name, of the rig's depth size (not opened yet)."""
        if self.replay_bag:
            return BagFrameSource(self.replay_bag, camera='depth')
        return OpenNISource(uri=self.uri, library_dir=self.library_dir, width=depth.width,
                            height=depth.height,
                            fps=self.fps, read_timeout_s=self.read_timeout_s)


@dataclass(frozen=True)
class FisheyeDriverOptions(CaptureOptions):
    """The fisheye camera (V4L2 or uEye): which device, how it is set up, how it is published."""

    source: str = option('v4l2',
                         'camera interface: v4l2 (OpenCV CAP_V4L2) or ueye (pyueye + IDS SDK)')
    replay_bag: str = option('', _REPLAY_BAG.format('fisheye', 'camera'))
    device: str = option('/dev/video0',
                         'V4L2 device path (a /dev/v4l/by-id/... link survives replugging) or '
                         'index')
    camera_id: int = option(0, 'uEye camera id (0: the first camera found)', low=0, high=254)
    fps: float = option(15.0, 'frames per second asked of the camera', low=0.1, high=240.0)
    exposure_us: float = option(0.0, 'exposure time (us); 0: automatic exposure', low=0.0,
                                high=10_000_000.0)
    fourcc: str = option('MJPG', 'V4L2 pixel format asked for first (empty: the camera default)')
    binning: int = option(2,
                          'uEye sensor binning (2: the UI-3580CP 2560x1920 sensor gives 1280x960)',
                          low=1, high=8)
    compressed: bool = option(
        False, 'publish /fisheye/image_raw/compressed (jpeg) instead of /fisheye/image_raw'
    )
    jpeg_quality: int = option(90, 'JPEG quality of the compressed topic', low=0, high=100)

    def make_source(self, fisheye: FisheyeIntrinsics) -> FrameSource:
        """Make the frame source these options name, of the rig's fisheye size (not opened yet)."""
        if self.replay_bag:
            return BagFrameSource(self.replay_bag, camera='fisheye')
        size = {'width': fisheye.width, 'height': fisheye.height, 'fps': self.fps,
                'exposure_us': self.exposure_us, 'read_timeout_s': self.read_timeout_s}
        if self.source == 'v4l2':
            return V4L2Source(device=self.device, fourcc=self.fourcc, **size)
        if self.source == 'ueye':
            return UEyeSource(camera_id=self.camera_id, binning=self.binning, **size)
        raise DriverError(f'parameter source must be v4l2 or ueye, got {self.source!r}')


__all__ = ['CaptureOptions', 'DepthDriverOptions', 'FisheyeDriverOptions']
