# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
sensor_msgs/LaserScan <-> float32 ranges.

Bearing i is angle_min + i * angle_increment (counter-clockwise, radians); angle_max is the
last bearing. time_increment and scan_time are 0 (the scans here are computed, not swept).
"""
from __future__ import annotations

import math
from typing import Any

from msg_adapters._buffers import as_array
from msg_adapters.errors import MessageError
from msg_adapters.factories import MessageTypes
from msg_adapters.factories import RCLPY
import numpy as np


def ranges_to_scan(ranges: np.ndarray, angle_min: float, angle_increment: float, range_max: float,
                   header: Any, *, range_min: float = 0.0, intensities: np.ndarray | None = None,
                   types: MessageTypes = RCLPY) -> Any:
    """Build a LaserScan of 1-D ranges (metres) at bearings angle_min + i * angle_increment."""
    r = np.asarray(ranges, dtype=np.float32)
    if r.ndim != 1:
        raise MessageError(f'scan ranges must be 1-D, got shape {r.shape}')
    for name, value in (('angle_min', angle_min), ('angle_increment', angle_increment),
                        ('range_max', range_max), ('range_min', range_min)):
        if not math.isfinite(value):
            raise MessageError(f'scan {name} must be finite, got {value}')
    inten = np.zeros(0, np.float32) if intensities is None else np.asarray(intensities, np.float32)
    if inten.size not in (0, r.size):
        raise MessageError(f'scan has {r.size} ranges but {inten.size} intensities')
    angle_max = angle_min + (r.size - 1) * angle_increment if r.size else angle_min
    return types.new('sensor_msgs/msg/LaserScan', header=header, angle_min=float(angle_min),
                     angle_max=float(angle_max), angle_increment=float(angle_increment),
                     time_increment=0.0, scan_time=0.0, range_min=float(range_min),
                     range_max=float(range_max), ranges=types.sequence(r, np.float32),
                     intensities=types.sequence(inten, np.float32))


def scan_to_ranges(msg: Any) -> np.ndarray:
    """float32 ranges of a LaserScan (read-only view of the message when possible)."""
    return as_array(msg.ranges, np.float32)


def scan_angles(msg: Any) -> np.ndarray:
    """float64 bearing (radians) of each range of a LaserScan."""
    n = len(msg.ranges)
    return float(msg.angle_min) + float(msg.angle_increment) * np.arange(n, dtype=np.float64)
