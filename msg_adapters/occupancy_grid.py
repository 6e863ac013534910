# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
nav_msgs/OccupancyGrid <-> int8 cells.

Convention (INTERFACE.md, as map_server): cells[row, col], row index along +y, column along +x
of the grid's frame; origin = pose of cell (0, 0)'s outer corner (unrotated here); data
row-major. Values: 0 free, 100 occupied, -1 unknown (0..100 are occupancy probabilities).
"""
from __future__ import annotations

import math
from typing import Any

from msg_adapters._buffers import as_array
from msg_adapters.errors import MessageError
from msg_adapters.factories import MessageTypes
from msg_adapters.factories import RCLPY
from msg_adapters.stamps import stamp_to_ns
import numpy as np


def grid_to_occupancy(cells: np.ndarray, resolution_m: float, origin_xy: tuple[float, float],
                      header: Any, *, types: MessageTypes = RCLPY) -> Any:
    """
    Build an OccupancyGrid of (H, W) cells (int8, or integers in -1..100).

    map_load_time = stamp.
    """
    arr = np.asarray(cells)
    if arr.ndim != 2 or arr.dtype.kind not in 'iu':
        raise MessageError(f'occupancy cells must be an (H, W) integer array, got '
                           f'{arr.dtype.name} {arr.shape}')
    if arr.size and (int(arr.min()) < -1 or int(arr.max()) > 100):
        raise MessageError(
            f'occupancy cells must lie in -1..100, got {int(arr.min())}..{int(arr.max())}'
        )
    if not (math.isfinite(resolution_m) and resolution_m > 0):
        raise MessageError(
            f'grid resolution must be a positive number of metres, got {resolution_m}'
        )
    ox, oy = (float(v) for v in origin_xy)
    if not (math.isfinite(ox) and math.isfinite(oy)):
        raise MessageError(f'grid origin must be finite, got ({ox}, {oy})')
    height, width = arr.shape
    origin = types.new('geometry_msgs/msg/Pose',
                       position=types.new('geometry_msgs/msg/Point', x=ox, y=oy, z=0.0),
                       orientation=types.new('geometry_msgs/msg/Quaternion', x=0.0, y=0.0, z=0.0,
                                             w=1.0))
    info = types.new('nav_msgs/msg/MapMetaData', map_load_time=header.stamp,
                     resolution=float(resolution_m), width=width, height=height, origin=origin)
    return types.new('nav_msgs/msg/OccupancyGrid', header=header, info=info,
                     data=types.sequence(arr.astype(np.int8, copy=False), np.int8))


def occupancy_to_grid(msg: Any) -> tuple[np.ndarray, float, tuple[float, float]]:
    """(cells int8 (H, W) read-only view, resolution_m, origin_xy) of an OccupancyGrid."""
    info = msg.info
    height, width = int(info.height), int(info.width)
    data = as_array(msg.data, np.int8)
    if data.size != height * width:
        raise MessageError(f'occupancy grid {width}x{height}: data has {data.size} cells, '
                           f'expected {width * height}')
    resolution_m = float(info.resolution)
    if not (math.isfinite(resolution_m) and resolution_m > 0):
        raise MessageError(
            f'occupancy grid {width}x{height}: resolution {resolution_m} is not positive'
        )
    q = info.origin.orientation
    if abs(q.x) > 1e-6 or abs(q.y) > 1e-6 or abs(q.z) > 1e-6:
        raise MessageError(f'occupancy grid {width}x{height}: rotated origins are not supported '
                           f'(orientation x={q.x} y={q.y} z={q.z} w={q.w})')
    origin_xy = (float(info.origin.position.x), float(info.origin.position.y))
    if not all(math.isfinite(v) for v in origin_xy):
        raise MessageError(f'occupancy grid {width}x{height}: origin {origin_xy} is not finite')
    return data.reshape(height, width), resolution_m, origin_xy


def grid_stamp_ns(msg: Any) -> int:
    """Stamp of the grid's header in nanoseconds."""
    return stamp_to_ns(msg.header.stamp)
