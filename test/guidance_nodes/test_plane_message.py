# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""/floor/plane messages <-> FloorPlane."""
from __future__ import annotations

from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.plane_message import floor_plane_to_transform
from guidance_nodes.plane_message import transform_to_floor_plane
from msg_adapters import make_header
from msg_adapters import MessageError
import numpy as np
import pytest


def test_a_floor_plane_round_trips_and_a_broken_message_is_refused():
    plane = FloorPlane(normal=np.array([0.0, -np.cos(0.8), -np.sin(0.8)]), offset=1.3)
    msg = floor_plane_to_transform(plane, make_header(5, 'camera_depth_optical_frame'),
                                   'user_footprint')
    assert msg.child_frame_id == 'user_footprint'
    back = transform_to_floor_plane(msg)
    np.testing.assert_allclose(back.normal, plane.normal, atol=1e-9)
    assert abs(back.offset - 1.3) < 1e-9
    msg.transform.rotation.w = float('nan')
    with pytest.raises(MessageError):
        transform_to_floor_plane(msg)
