# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""visualization_msgs/MarkerArray -> its stamp and its CUBEs (the doors of /doors/markers)."""
from __future__ import annotations

from typing import Any, NamedTuple

from msg_adapters.errors import MessageError
from msg_adapters.stamps import stamp_to_ns
from msg_adapters.transform import pose_to_matrix
import numpy as np

# visualization_msgs/Marker type and actions
CUBE = 1
ADD = 0
DELETEALL = 3


class Cube(NamedTuple):
    """One CUBE marker: its id, pose (4x4) and scale (x, y, z; m)."""

    marker_id: int
    pose: np.ndarray
    scale: tuple[float, float, float]


def marker_array_stamp(msg: Any) -> int:
    """Return the stamp (ns) of a MarkerArray: its markers' header stamp (the last marker's)."""
    if not msg.markers:
        raise MessageError('MarkerArray without markers (a DELETEALL comes first, even for none)')
    return stamp_to_ns(msg.markers[-1].header.stamp)


def marker_array_cubes(msg: Any) -> tuple[int, list[Cube]]:
    """(stamp_ns, CUBEs added after the last DELETEALL) of a MarkerArray."""
    stamp = marker_array_stamp(msg)
    cubes: list[Cube] = []
    for marker in msg.markers:
        if marker.action == DELETEALL:
            cubes = []
        elif marker.type == CUBE and marker.action == ADD:
            scale = (float(marker.scale.x), float(marker.scale.y), float(marker.scale.z))
            cubes.append(Cube(int(marker.id), pose_to_matrix(marker.pose), scale))
    return stamp, cubes
