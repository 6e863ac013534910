# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""TransformStamped / Pose <-> 4x4: round trips, quaternion conventions, malformed transforms."""
from __future__ import annotations

import math

from msg_adapters import make_header
from msg_adapters import matrix_to_pose
from msg_adapters import matrix_to_transform
from msg_adapters import MessageError
from msg_adapters import pose_to_matrix
from msg_adapters import quaternion_to_rotation
from msg_adapters import rotation_to_quaternion
from msg_adapters import stamp_to_ns
from msg_adapters import transform_to_matrix
import numpy as np
import pytest


def random_rotation(rng) -> np.ndarray:
    q = rng.normal(size=4)
    return quaternion_to_rotation(q / np.linalg.norm(q))


def rigid(R, t) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, t
    return T


def test_roundtrip_many(types, transport):
    rng = np.random.default_rng(11)
    special = [np.eye(3), np.diag([1.0, -1, -1]), np.diag([-1.0, 1, -1]), np.diag([-1.0, -1, 1])]
    for R in special + [random_rotation(rng) for _ in range(200)]:
        T = rigid(R, rng.normal(size=3))
        msg = matrix_to_transform(T, make_header(99, 'camera_depth_optical_frame', types=types),
                                  'user_footprint', types=types)
        back = transform_to_matrix(transport(msg, types))
        np.testing.assert_allclose(back, T, atol=1e-12)
    assert msg.child_frame_id == 'user_footprint'
    assert stamp_to_ns(msg.header.stamp) == 99


def test_quaternion_convention():
    # 90 deg about z: x axis -> y axis; ROS (x, y, z, w) = (0, 0, sin 45, cos 45)
    R = np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]])
    np.testing.assert_allclose(rotation_to_quaternion(R), [0, 0, math.sqrt(0.5), math.sqrt(0.5)])


def test_pose(types):
    T = rigid(np.diag([1.0, -1, -1]), [1, 2, 3])
    np.testing.assert_allclose(pose_to_matrix(matrix_to_pose(T, types=types)), T, atol=1e-12)


def _msg(types, **rotation):
    q = {'x': 0.0, 'y': 0.0, 'z': 0.0, 'w': 1.0}
    q.update(rotation)
    msg = matrix_to_transform(np.eye(4), make_header(0, 'a', types=types), 'b', types=types)
    for k, v in q.items():
        setattr(msg.transform.rotation, k, v)
    return msg


def test_malformed(types):
    with pytest.raises(MessageError, match='non-finite values: qw=nan'):
        transform_to_matrix(_msg(types, w=float('nan')))
    msg = _msg(types)
    msg.transform.translation.y = float('inf')
    with pytest.raises(MessageError, match='non-finite values: y=inf'):
        transform_to_matrix(msg)
    with pytest.raises(MessageError, match=r'not unit length \(norm 0.5\)'):
        transform_to_matrix(_msg(types, w=0.5))
    with pytest.raises(MessageError, match=r'not unit length \(norm 0\)'):
        transform_to_matrix(_msg(types, w=0.0))
    # Near-unit (rounded) quaternions are normalised, not refused.
    T = transform_to_matrix(_msg(types, w=1.0004))
    np.testing.assert_allclose(T, np.eye(4), atol=1e-12)


def test_bad_matrices(types):
    header = make_header(0, 'a', types=types)
    with pytest.raises(MessageError, match='NaN'):
        matrix_to_transform(np.full((4, 4), np.nan), header, 'b', types=types)
    with pytest.raises(MessageError, match='4x4'):
        matrix_to_transform(np.eye(3), header, 'b', types=types)
    with pytest.raises(MessageError, match='not a rotation'):
        matrix_to_transform(np.diag([1.0, 1, -1, 1]), header, 'b', types=types)
    with pytest.raises(MessageError, match=r'\[0 0 0 1\]'):
        bad = np.eye(4)
        bad[3, 0] = 1
        matrix_to_transform(bad, header, 'b', types=types)
