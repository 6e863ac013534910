# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
sensor_msgs/CameraInfo of the rig's intrinsics (the drivers publish these).

- depth (DepthIntrinsics): distortion_model 'plumb_bob', d = five zeros (the rig's depth
  camera is an undistorted pinhole), k = [fx 0 cx; 0 fy cy; 0 0 1], r = I, p = [k | 0].
- fisheye equidistant: distortion_model 'equidistant' (as ROS and OpenCV fisheye carry
  Kannala-Brandt), d = [k1, k2, k3, k4], k as above, r = I, p = [k | 0].
- fisheye ocam: distortion_model 'ocam'; the model does not fit k/d, so d is empty and k and p
  are zeros (ROS's "uncalibrated" marker): the calibration is the rig file's ocam_file. r = I.
- fisheye ds (double sphere): distortion_model 'ds', d = [xi, alpha]; omni (unified / Mei):
  distortion_model 'omni', d = [xi, k1, k2, p1, p2]; k and p as for equidistant (fx, fy, cx, cy).
"""
from __future__ import annotations

from typing import Any

from msg_adapters.errors import MessageError
from msg_adapters.factories import MessageTypes
from msg_adapters.factories import RCLPY
import numpy as np

_IDENTITY = np.eye(3).reshape(-1)


def _pinhole(fx: float, fy: float, cx: float, cy: float) -> tuple[np.ndarray, np.ndarray]:
    k = np.array([fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0])
    p = np.array([fx, 0.0, cx, 0.0, 0.0, fy, cy, 0.0, 0.0, 0.0, 1.0, 0.0])
    return k, p


def camera_info_from_rig(intrinsics: Any, header: Any, *, types: MessageTypes = RCLPY) -> Any:
    """Build the CameraInfo of rig.depth (DepthIntrinsics) or rig.fisheye (FisheyeIntrinsics)."""
    model = getattr(intrinsics, 'model', None)
    if model is None:                       # DepthIntrinsics: pinhole without distortion
        distortion, d = 'plumb_bob', np.zeros(5)
        k, p = _pinhole(intrinsics.fx, intrinsics.fy, intrinsics.cx, intrinsics.cy)
    elif model == 'equidistant':
        distortion, d = 'equidistant', np.array(intrinsics.k, dtype=np.float64)
        k, p = _pinhole(intrinsics.fx, intrinsics.fy, intrinsics.cx, intrinsics.cy)
    elif model in ('ds', 'omni'):
        distortion = model
        d = np.array([intrinsics.xi, intrinsics.alpha] if model == 'ds'
                     else [intrinsics.xi, *intrinsics.radtan],
                     dtype=np.float64)
        k, p = _pinhole(intrinsics.fx, intrinsics.fy, intrinsics.cx, intrinsics.cy)
    elif model == 'ocam':
        distortion, d = 'ocam', np.zeros(0)
        k, p = np.zeros(9), np.zeros(12)
    else:
        raise MessageError(
            f'no CameraInfo for camera model {model!r} (known: equidistant, ocam, ds, omni)'
        )
    roi = types.new('sensor_msgs/msg/RegionOfInterest', x_offset=0, y_offset=0, height=0,
                    width=0, do_rectify=False)
    return types.new('sensor_msgs/msg/CameraInfo', header=header,
                     height=int(intrinsics.height), width=int(intrinsics.width),
                     distortion_model=distortion, d=types.sequence(d, np.float64),
                     k=types.fixed(k, np.float64), r=types.fixed(_IDENTITY, np.float64),
                     p=types.fixed(p, np.float64), binning_x=0, binning_y=0, roi=roi)
