# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Whether a camera_info message fits the rig file (no rclpy).

The rig file is the one source of calibration: the nodes compute with it, never with camera_info.
A camera_info that disagrees (another size, a negative or NaN focal length, NaN distortion, other
intrinsics: a driver with another calibration, a bag replayed with another rig) means the images
are not what the rig file describes, so it is said on /diagnostics, with what differs.
"""
from __future__ import annotations

from typing import Any

from guidance_nodes.failure import Failure
from guidance_nodes.failure import Reason
from msg_adapters import camera_info_from_rig
from msg_adapters import make_header
import numpy as np

K_RTOL = 1e-3        # focal lengths and centre: 0.1 % (a rig file rounded to 0.1 px passes) ...
K_ATOL_PX = 0.5      # ... or half a pixel
D_ATOL = 1e-4        # distortion coefficients


class CameraInfoCheck:
    """Compare camera_info messages with one camera of the rig (rig.depth or rig.fisheye)."""

    def __init__(self, intrinsics: Any) -> None:
        expected = camera_info_from_rig(intrinsics, make_header(0, ''))
        self.width, self.height = int(expected.width), int(expected.height)
        self.distortion_model = str(expected.distortion_model)
        self.k = np.asarray(expected.k, np.float64)
        self.d = np.asarray(expected.d, np.float64)

    def check(self, msg: Any) -> Failure | None:
        """Why msg does not fit the rig (None when it does)."""
        why = self._difference(msg)
        return Failure(Reason.BAD_CAMERA_INFO, f'camera_info does not fit the rig file: {why} '
                       f'(the rig file is used)') if why else None

    def _difference(self, msg: Any) -> str:
        width, height = int(msg.width), int(msg.height)
        if (width, height) != (self.width, self.height):
            return f'{width}x{height} px, the rig says {self.width}x{self.height}'
        k = np.asarray(msg.k, np.float64).reshape(-1)
        d = np.asarray(msg.d, np.float64).reshape(-1)
        if k.size != 9 or not np.isfinite(k).all():
            return f'K is not nine finite numbers ({k.tolist()})'
        if not np.isfinite(d).all():
            return f'distortion has NaN or inf ({d.tolist()})'
        if self.k[0] > 0 and not (k[0] > 0 and k[4] > 0):
            return f'focal lengths fx {k[0]:g}, fy {k[4]:g} (must be positive)'
        if str(msg.distortion_model) != self.distortion_model:
            return (
                f'distortion model {msg.distortion_model!r}, the rig says'
                f' {self.distortion_model!r}')
        if not np.allclose(k, self.k, rtol=K_RTOL, atol=K_ATOL_PX):
            return (f'fx fy cx cy {k[0]:g} {k[4]:g} {k[2]:g} {k[5]:g}, the rig says '
                    f'{self.k[0]:g} {self.k[4]:g} {self.k[2]:g} {self.k[5]:g}')
        if d.size != self.d.size or not np.allclose(d, self.d, rtol=K_RTOL, atol=D_ATOL):
            return f'distortion {d.tolist()}, the rig says {self.d.tolist()}'
        return ''


__all__ = ['CameraInfoCheck']
