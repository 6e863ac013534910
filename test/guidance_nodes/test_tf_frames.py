# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""tf_frames: the rig's static transform and the TFMessage, for rclpy and rosbags alike."""
from __future__ import annotations

from guidance_nodes import paths
from guidance_nodes.geometry.floor_frame import transform_points
from guidance_nodes.rig import load_rig
from guidance_nodes.rig import with_extrinsics
from guidance_nodes.tf_frames import rig_static_transform
from guidance_nodes.tf_frames import tf_message
from guidance_nodes.tf_frames import TF_MESSAGE_TYPE
from msg_adapters import ROSBAGS
from msg_adapters import stamp_to_ns
from msg_adapters import transform_to_matrix
import numpy as np
import pytest


def _turned_rig():
    angle = np.radians(30.0)
    R = np.array([[np.cos(angle), 0, np.sin(angle)], [0, 1, 0], [-np.sin(angle), 0,
                                                                 np.cos(angle)]])
    return with_extrinsics(load_rig(paths.default_rig_file()), R, np.array([0.02, -0.06, 0.01]))


def test_the_static_transform_maps_fisheye_points_into_the_depth_frame():
    rig = _turned_rig()
    msg = rig_static_transform(rig, 1_500_000_000, types=ROSBAGS)
    assert (msg.header.frame_id, msg.child_frame_id) == (rig.depth.frame_id, rig.fisheye.frame_id)
    assert stamp_to_ns(msg.header.stamp) == 1_500_000_000
    points_depth = np.array([[0.0, 0.0, 1.0], [0.5, -0.2, 2.0], [-1.0, 1.0, 0.3]])
    points_fisheye = points_depth @ rig.R.T + rig.t           # the rig file's direction
    back = transform_points(transform_to_matrix(msg), points_fisheye)
    np.testing.assert_allclose(back, points_depth, atol=1e-9)


def test_tf_message_serializes_as_jazzy_tf2_msgs():
    rig = _turned_rig()
    msg = tf_message([rig_static_transform(rig, 7, types=ROSBAGS)], types=ROSBAGS)
    data = ROSBAGS.typestore.serialize_cdr(msg, TF_MESSAGE_TYPE)
    again = ROSBAGS.typestore.deserialize_cdr(data, TF_MESSAGE_TYPE)
    assert [t.child_frame_id for t in again.transforms] == [rig.fisheye.frame_id]


def test_tf_message_with_rclpy_classes():
    pytest.importorskip('tf2_msgs.msg',
                        reason='tf2_msgs is not built (./setup.sh builds it into .venv)')
    from rclpy.serialization import deserialize_message
    from rclpy.serialization import serialize_message
    from tf2_msgs.msg import TFMessage
    rig = _turned_rig()
    msg = tf_message([rig_static_transform(rig, 7)])
    again = deserialize_message(serialize_message(msg), TFMessage)
    np.testing.assert_allclose(transform_to_matrix(again.transforms[0]) @ rig.T_fisheye_depth,
                               np.eye(4), atol=1e-9)
