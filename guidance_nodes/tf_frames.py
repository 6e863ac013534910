# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The rig's tf tree as messages (no rclpy): what /tf_static and /tf carry.

    camera_depth_optical_frame --(/tf_static, the rig file's extrinsics)--> fisheye_optical_frame
    camera_depth_optical_frame --(/tf, per capture, the floor plane)------> user_footprint

A TransformStamped maps child coordinates into its parent's (p_parent = T p_child), as tf2 does.
The rig file's extrinsics map the other way (p_fisheye = R p_depth + t), so the static transform
is their inverse. The per-capture one is the very message /floor/plane carries.
"""
from __future__ import annotations

from typing import Any, Iterable

from guidance_nodes.geometry.floor_frame import invert_transform
from guidance_nodes.rig import Rig
from msg_adapters import make_header
from msg_adapters import matrix_to_transform
from msg_adapters import MessageTypes
from msg_adapters import RCLPY

TF_MESSAGE_TYPE = 'tf2_msgs/msg/TFMessage'


def rig_static_transform(rig: Rig, stamp_ns: int, *, types: MessageTypes = RCLPY) -> Any:
    """
    Build the static transform depth optical frame (parent) -> fisheye optical frame (child).

    A TransformStamped, from the rig file.
    """
    header = make_header(stamp_ns, rig.depth.frame_id, types=types)
    return matrix_to_transform(invert_transform(rig.T_fisheye_depth), header, rig.fisheye.frame_id,
                               types=types)


def tf_message(transforms: Iterable[Any], *, types: MessageTypes = RCLPY) -> Any:
    """tf2_msgs/msg/TFMessage holding these TransformStamped messages."""
    return types.new(TF_MESSAGE_TYPE, transforms=list(transforms))


__all__ = ['TF_MESSAGE_TYPE', 'rig_static_transform', 'tf_message']
