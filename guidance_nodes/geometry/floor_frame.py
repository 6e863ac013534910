# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The floor plane and the user_footprint frame it defines.

A plane n . p + d = 0 in the depth camera's optical frame, with n the unit normal pointing
up (towards the camera, so d > 0 is the camera's height above the floor). user_footprint has
its origin at the foot of the camera on the floor, z along n, x along the depth camera's
optical axis projected onto the floor, y = z x x (to the left).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class FloorPlane:
    normal: np.ndarray   # (3,) unit, pointing from the floor up towards the camera
    offset: float        # d in n . p + d = 0; the camera's height above the floor, metres

    @staticmethod
    def from_coefficients(a: float, b: float, c: float, d: float) -> 'FloorPlane':
        """From any a x + b y + c z + d = 0: normalised and oriented so the camera is above it."""
        n = np.array([a, b, c], dtype=float)
        scale = np.linalg.norm(n)
        if not np.isfinite(scale) or scale < 1e-12 or not np.isfinite(d):
            raise ValueError(f'not a plane: {a}, {b}, {c}, {d}')
        n, d = n / scale, d / scale
        if d < 0:   # the camera (origin) must be on the positive side
            n, d = -n, -d
        return FloorPlane(normal=n, offset=float(d))

    @property
    def height_m(self) -> float:
        return self.offset

    def signed_distance(self, points: np.ndarray) -> np.ndarray:
        """Height of each point (N, 3) above the floor, metres (negative below)."""
        return np.asarray(points) @ self.normal + self.offset

    def transformed(self, T_b_a: np.ndarray) -> 'FloorPlane':
        """Express the same plane in frame b, given T_b_a mapping frame-a points into frame b."""
        R, t = T_b_a[:3, :3], T_b_a[:3, 3]
        n_b = R @ self.normal
        return FloorPlane.from_coefficients(*n_b, self.offset - n_b @ t)


def footprint_transform(plane: FloorPlane) -> np.ndarray:
    """T_depth_footprint (4x4): maps user_footprint coordinates into the depth frame."""
    z = plane.normal
    forward = np.array([0.0, 0.0, 1.0])
    x = forward - (forward @ z) * z
    if np.linalg.norm(x) < 1e-6:   # looking straight down: use the image's up direction
        up_in_image = np.array([0.0, -1.0, 0.0])
        x = up_in_image - (up_in_image @ z) * z
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    T = np.eye(4)
    T[:3, :3] = np.stack([x, y, z], axis=1)
    T[:3, 3] = -plane.offset * z
    return T


def plane_from_footprint(T_depth_footprint: np.ndarray) -> FloorPlane:
    """Inverse of footprint_transform: the floor is z = 0 of user_footprint."""
    z = T_depth_footprint[:3, 2]
    origin = T_depth_footprint[:3, 3]
    return FloorPlane.from_coefficients(*z, -float(z @ origin))


def invert_transform(T: np.ndarray) -> np.ndarray:
    R, t = T[:3, :3], T[:3, 3]
    inv = np.eye(4)
    inv[:3, :3] = R.T
    inv[:3, 3] = -R.T @ t
    return inv


def transform_points(T: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Apply a 4x4 transform to (N, 3) points."""
    p = np.asarray(points, dtype=np.float64)
    return p @ T[:3, :3].T + T[:3, 3]
