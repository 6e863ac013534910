# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The floor plane as its /floor/plane message, both ways.

The message is a TransformStamped depth -> user_footprint.
"""
from __future__ import annotations

from typing import Any

from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.geometry.floor_frame import footprint_transform
from guidance_nodes.geometry.floor_frame import plane_from_footprint
from msg_adapters import matrix_to_transform
from msg_adapters import MessageError
from msg_adapters import MessageTypes
from msg_adapters import RCLPY
from msg_adapters import transform_to_matrix


def floor_plane_to_transform(plane: FloorPlane, header: Any, child_frame_id: str, *,
                             types: MessageTypes = RCLPY) -> Any:
    """
    /floor/plane of a plane in the depth frame.

    header.frame_id the depth frame, child user_footprint.
    """
    return matrix_to_transform(footprint_transform(plane), header, child_frame_id, types=types)


def transform_to_floor_plane(msg: Any) -> FloorPlane:
    """
    Read /floor/plane (depth -> user_footprint) as a FloorPlane.

    MessageError when it is not a floor.
    """
    try:
        return plane_from_footprint(transform_to_matrix(msg))
    except ValueError as err:
        raise MessageError(f'the transform is not a floor plane: {err}') from None


__all__ = ['floor_plane_to_transform', 'transform_to_floor_plane']
