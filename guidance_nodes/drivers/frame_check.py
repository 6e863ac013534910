# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Does a captured frame fit the rig's calibration? And depth in the rig's units."""
from __future__ import annotations

import numpy as np
from numpy.typing import DTypeLike

MILLIMETRE_M = 0.001


def frame_mismatch(array: np.ndarray, *, width: int, height: int, channels: int,
                   dtype: DTypeLike, camera: str) -> str | None:
    """None when the frame has the rig's size and layout, else a sentence saying how it differs."""
    arr = np.asarray(array)
    got_channels = 1 if arr.ndim == 2 else (arr.shape[2] if arr.ndim == 3 else 0)
    if arr.ndim not in (2, 3) or got_channels != channels or arr.dtype != np.dtype(dtype):
        return (f'{camera} frame is {arr.dtype.name} {arr.shape}, expected {np.dtype(dtype).name} '
                f'with {channels} channel(s); frame dropped')
    got_h, got_w = arr.shape[:2]
    if (got_w, got_h) != (width, height):
        return (f'{camera} frame is {got_w}x{got_h} but the rig file calibrates {width}x{height}; '
                f'frame dropped (set the camera mode or calibrate this size)')
    return None


def depth_in_rig_units(depth_mm: np.ndarray, depth_scale: float) -> np.ndarray:
    """
    uint16 millimetres as uint16 units of depth_scale (metres per unit).

    0 (no return) stays 0 and a return never rounds down to 0; values saturate at 65535.
    """
    if abs(depth_scale - MILLIMETRE_M) < 1e-12:
        return depth_mm
    scaled = np.rint(depth_mm.astype(np.float64) * (MILLIMETRE_M / depth_scale))
    scaled = np.where(depth_mm > 0, np.maximum(scaled, 1), 0)
    return np.clip(scaled, 0, np.iinfo(np.uint16).max).astype(np.uint16)
