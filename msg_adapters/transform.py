# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
4x4 homogeneous matrices <-> geometry_msgs Transform(Stamped), Pose and quaternions.

Quaternions are (x, y, z, w) as in ROS. A transform message with NaN/inf values or a quaternion
whose norm is not 1 (beyond 1e-3) is malformed (MessageError); near-unit ones are normalised.
"""
from __future__ import annotations

import math
from typing import Any

from msg_adapters.errors import MessageError
from msg_adapters.factories import MessageTypes
from msg_adapters.factories import RCLPY
import numpy as np

QUATERNION_NORM_TOLERANCE = 1e-3
ROTATION_TOLERANCE = 1e-4


def rotation_to_quaternion(R: np.ndarray) -> np.ndarray:
    """(x, y, z, w), w >= 0, of a 3x3 rotation (numerically stable branch per largest diagonal)."""
    R = np.asarray(R, dtype=np.float64)
    trace = R[0, 0] + R[1, 1] + R[2, 2]
    if trace > 0:
        s = 2.0 * math.sqrt(trace + 1.0)
        q = [(R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s, 0.25 * s]
    elif R[0, 0] >= R[1, 1] and R[0, 0] >= R[2, 2]:
        s = 2.0 * math.sqrt(max(1.0 + R[0, 0] - R[1, 1] - R[2, 2], 0.0))
        q = [0.25 * s, (R[0, 1] + R[1, 0]) / s, (R[0, 2] + R[2, 0]) / s, (R[2, 1] - R[1, 2]) / s]
    elif R[1, 1] >= R[2, 2]:
        s = 2.0 * math.sqrt(max(1.0 + R[1, 1] - R[0, 0] - R[2, 2], 0.0))
        q = [(R[0, 1] + R[1, 0]) / s, 0.25 * s, (R[1, 2] + R[2, 1]) / s, (R[0, 2] - R[2, 0]) / s]
    else:
        s = 2.0 * math.sqrt(max(1.0 + R[2, 2] - R[0, 0] - R[1, 1], 0.0))
        q = [(R[0, 2] + R[2, 0]) / s, (R[1, 2] + R[2, 1]) / s, 0.25 * s, (R[1, 0] - R[0, 1]) / s]
    q = np.array(q)
    q /= np.linalg.norm(q)
    return -q if q[3] < 0 else q


def quaternion_to_rotation(q: np.ndarray) -> np.ndarray:
    """3x3 rotation of a unit quaternion (x, y, z, w)."""
    x, y, z, w = (float(v) for v in q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def check_matrix(T: np.ndarray) -> np.ndarray:
    """T as float64 4x4 if it is a finite rigid transform, else MessageError."""
    M = np.asarray(T, dtype=np.float64)
    if M.shape != (4, 4):
        raise MessageError(f'a transform must be a 4x4 matrix, got shape {M.shape}')
    if not np.all(np.isfinite(M)):
        raise MessageError('a transform matrix has NaN or infinite entries')
    if not np.allclose(M[3], [0, 0, 0, 1]):
        raise MessageError(
            f'a transform matrix must end in the row [0 0 0 1], got {M[3].tolist()}'
        )
    R = M[:3, :3]
    if not np.allclose(R.T @ R, np.eye(3), atol=ROTATION_TOLERANCE) or np.linalg.det(R) < 0:
        raise MessageError('a transform matrix has a 3x3 part that is not a rotation '
                           '(orthonormal, det +1)')
    return M


def _values(*pairs: tuple[str, float]) -> np.ndarray:
    values = np.array([float(v) for _, v in pairs])
    if not np.all(np.isfinite(values)):
        bad = ', '.join(f'{n}={v}' for n, v in pairs if not math.isfinite(float(v)))
        raise MessageError(f'transform has non-finite values: {bad}')
    return values


def _matrix(translation: Any, rotation: Any) -> np.ndarray:
    t = _values(('x', translation.x), ('y', translation.y), ('z', translation.z))
    q = _values(('qx', rotation.x), ('qy', rotation.y), ('qz', rotation.z), ('qw', rotation.w))
    norm = float(np.linalg.norm(q))
    if abs(norm - 1.0) > QUATERNION_NORM_TOLERANCE:
        raise MessageError(f'transform quaternion is not unit length (norm {norm:.6g})')
    T = np.eye(4)
    T[:3, :3] = quaternion_to_rotation(q / norm)
    T[:3, 3] = t
    return T


def transform_to_matrix(msg: Any) -> np.ndarray:
    """4x4 of a TransformStamped or Transform (p_parent = T p_child)."""
    tf = getattr(msg, 'transform', msg)
    return _matrix(tf.translation, tf.rotation)


def pose_to_matrix(pose: Any) -> np.ndarray:
    """4x4 of a geometry_msgs Pose (or PoseStamped)."""
    pose = getattr(pose, 'pose', pose)
    return _matrix(pose.position, pose.orientation)


def _quaternion_msg(R: np.ndarray, types: MessageTypes) -> Any:
    x, y, z, w = (float(v) for v in rotation_to_quaternion(R))
    return types.new('geometry_msgs/msg/Quaternion', x=x, y=y, z=z, w=w)


def matrix_to_transform(T: np.ndarray, header: Any, child_frame_id: str, *,
                        types: MessageTypes = RCLPY) -> Any:
    """Build a TransformStamped of a 4x4 (header.frame_id = parent, child_frame_id = child)."""
    M = check_matrix(T)
    x, y, z = (float(v) for v in M[:3, 3])
    transform = types.new('geometry_msgs/msg/Transform',
                          translation=types.new('geometry_msgs/msg/Vector3', x=x, y=y, z=z),
                          rotation=_quaternion_msg(M[:3, :3], types))
    return types.new('geometry_msgs/msg/TransformStamped', header=header,
                     child_frame_id=str(child_frame_id), transform=transform)


def matrix_to_pose(T: np.ndarray, *, types: MessageTypes = RCLPY) -> Any:
    """geometry_msgs Pose of a 4x4."""
    M = check_matrix(T)
    x, y, z = (float(v) for v in M[:3, 3])
    return types.new('geometry_msgs/msg/Pose', position=types.new('geometry_msgs/msg/Point', x=x,
                                                                  y=y, z=z),
                     orientation=_quaternion_msg(M[:3, :3], types))
