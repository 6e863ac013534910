# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""PoseArray <-> (N, 4, 4): door poses, empty arrays."""
from __future__ import annotations

import math

from msg_adapters import make_header
from msg_adapters import pose_array_to_matrices
from msg_adapters import poses_to_pose_array
import numpy as np


def door(x: float, y: float, yaw_rad: float) -> np.ndarray:
    T = np.eye(4)
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    T[:2, :2] = [[c, -s], [s, c]]
    T[:2, 3] = x, y
    return T


def test_roundtrip(types, transport):
    poses = [door(3.0, 1.0, 0.3), door(5.5, -2.0, -2.9)]
    msg = transport(poses_to_pose_array(poses, make_header(8, 'user_footprint', types=types),
                                        types=types), types)
    assert len(msg.poses) == 2
    np.testing.assert_allclose(pose_array_to_matrices(msg), np.stack(poses), atol=1e-12)


def test_empty(types, transport):
    msg = transport(poses_to_pose_array([], make_header(8, 'user_footprint', types=types),
                                        types=types), types)
    assert len(msg.poses) == 0 and pose_array_to_matrices(msg).shape == (0, 4, 4)
