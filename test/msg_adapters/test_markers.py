# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""MarkerArray -> its stamp and CUBEs: the doors as door_detection publishes them."""
from __future__ import annotations

from guidance_nodes.doors.detector import Door
from guidance_nodes.nodes.door_detection_node import door_markers
from msg_adapters import make_header
from msg_adapters import marker_array_cubes
from msg_adapters import marker_array_stamp
from msg_adapters import MessageError
import numpy as np
import pytest

DOORS = [Door((3.0, 1.0, 0.0), 0.3, 1.82, 2.05, 0.1, 1.0),
         Door((5.5, -2.0, 0.0), -2.9, 0.9, 2.0, 0.08, 0.7)]


def test_cubes_keep_each_doors_pose_width_and_height(types, transport):
    msg = transport(door_markers(DOORS, make_header(8, 'user_footprint', types=types),
                                 types=types, ids=[4, 9]), types)
    stamp, cubes = marker_array_cubes(msg)
    assert stamp == 8 == marker_array_stamp(msg) and [c.marker_id for c in cubes] == [4, 9]
    for cube, door in zip(cubes, DOORS):
        np.testing.assert_allclose(cube.pose, door.pose_matrix(), atol=1e-9)
        np.testing.assert_allclose(cube.scale, (door.thickness_m, door.width_m, door.height_m),
                                   rtol=1e-6)


def test_no_doors_is_a_deleteall_alone_and_no_markers_is_malformed(types):
    msg = door_markers([], make_header(8, 'user_footprint', types=types), types=types)
    assert marker_array_cubes(msg) == (8, [])
    msg.markers = []
    with pytest.raises(MessageError):
        marker_array_stamp(msg)


def test_only_the_cubes_after_the_last_deleteall_count(types):
    header = make_header(8, 'user_footprint', types=types)
    first = door_markers(DOORS[:1], header, types=types)
    second = door_markers(DOORS[1:], header, types=types)
    first.markers = list(first.markers) + list(second.markers)
    _stamp, cubes = marker_array_cubes(first)
    assert len(cubes) == 1 and cubes[0].scale[1] == pytest.approx(0.9)
