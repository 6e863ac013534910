# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
floor_drops.DropEdge <-> /floor/drops.

/floor/drops is a sensor_msgs/LaserScan in user_footprint, stamped by the depth frame. One beam
per bearing bin (-90..90 deg, 0.5 deg): the distance along the floor to where it drops away, +inf
where no drop is known (REP 117: nothing detected), intensity 1 where depth saw the edge and 0.5
where a straight edge was extended along its line. The frame is the capture's own user_footprint
(its /floor/plane); without a plane every range is NaN (no information).
"""
from __future__ import annotations

import math
from typing import Any

from guidance_nodes import topics
from guidance_nodes.floor_drops import BEARING_MIN_DEG
from guidance_nodes.floor_drops import BEARING_STEP_DEG
from guidance_nodes.floor_drops import BEARINGS
from guidance_nodes.floor_drops import DropEdge
from guidance_nodes.floor_drops import EXTENDED
from guidance_nodes.floor_drops import SEEN
from msg_adapters import make_header
from msg_adapters import MessageError
from msg_adapters import ranges_to_scan
from msg_adapters import scan_to_ranges
from msg_adapters.factories import MessageTypes
from msg_adapters.factories import RCLPY
import numpy as np

RANGE_MAX_M = 100.0


def drops_to_scan(edge: DropEdge | None, stamp_ns: int, *, types: MessageTypes = RCLPY) -> Any:
    """Build the /floor/drops message of one depth frame (edge None: no plane, every range NaN)."""
    if edge is None:
        ranges, intensities = np.full(BEARINGS, np.nan, np.float32), np.zeros(BEARINGS, np.float32)
    else:
        ranges = edge.ranges_m
        intensities = np.where(edge.seen, SEEN, np.where(np.isfinite(edge.ranges_m), EXTENDED,
                                                         0.0))
    header = make_header(stamp_ns, topics.FOOTPRINT_FRAME, types=types)
    return ranges_to_scan(ranges, math.radians(BEARING_MIN_DEG), math.radians(BEARING_STEP_DEG),
                          RANGE_MAX_M,
                          header, intensities=intensities, types=types)


def scan_to_drops(msg: Any) -> DropEdge:
    """
    Read the DropEdge of a /floor/drops message (NaN ranges read as no drop).

    MessageError if not its layout.
    """
    ranges = np.array(scan_to_ranges(msg), np.float32)
    if len(ranges) != BEARINGS or not math.isclose(float(msg.angle_increment),
                                                   math.radians(BEARING_STEP_DEG),
                                                   rel_tol=1e-4):
        raise MessageError(
            f'/floor/drops has {len(ranges)} beams {math.degrees(msg.angle_increment):.3f} deg '
            f'apart, expected {BEARINGS} {BEARING_STEP_DEG} deg apart')
    intensities = np.array(msg.intensities, np.float32) if len(msg.intensities) == BEARINGS else \
        np.zeros(BEARINGS, np.float32)
    ranges[~np.isfinite(ranges)] = np.inf
    return DropEdge(ranges, intensities >= SEEN)


__all__ = ['drops_to_scan', 'scan_to_drops']
