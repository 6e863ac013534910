# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""geometry_msgs/PoseArray <-> a stack of 4x4 matrices."""
from __future__ import annotations

from typing import Any, Iterable

from msg_adapters.factories import MessageTypes
from msg_adapters.factories import RCLPY
from msg_adapters.transform import matrix_to_pose
from msg_adapters.transform import pose_to_matrix
import numpy as np


def poses_to_pose_array(poses: Iterable[np.ndarray], header: Any, *,
                        types: MessageTypes = RCLPY) -> Any:
    """Build a PoseArray of 4x4 matrices (an empty list gives an empty array)."""
    return types.new('geometry_msgs/msg/PoseArray', header=header,
                     poses=[matrix_to_pose(T, types=types) for T in poses])


def pose_array_to_matrices(msg: Any) -> np.ndarray:
    """(N, 4, 4) float64 of a PoseArray; (0, 4, 4) when empty."""
    mats = [pose_to_matrix(p) for p in msg.poses]
    return np.stack(mats) if mats else np.zeros((0, 4, 4))
