# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Rotations as the solver updates them: the exponential map of so(3) and its inverse (batched)."""
from __future__ import annotations

import math

import numpy as np


def skew(w: np.ndarray) -> np.ndarray:
    """Return [w]x of rotation vectors (..., 3) -> (..., 3, 3): [w]x @ x = w x x."""
    w = np.asarray(w, dtype=np.float64)
    out = np.zeros(w.shape[:-1] + (3, 3))
    out[..., 0, 1], out[..., 0, 2] = -w[..., 2], w[..., 1]
    out[..., 1, 0], out[..., 1, 2] = w[..., 2], -w[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -w[..., 1], w[..., 0]
    return out


def exp_so3(w: np.ndarray) -> np.ndarray:
    """Rodrigues' formula: rotation matrices (..., 3, 3) of rotation vectors (..., 3) (radians)."""
    w = np.asarray(w, dtype=np.float64)
    theta = np.linalg.norm(w, axis=-1)[..., None, None]
    K = skew(w)
    small = theta < 1e-8
    safe = np.where(small, 1.0, theta)
    # Taylor terms near zero keep the map smooth (and exact to double precision) at the identity.
    a = np.where(small, 1.0 - theta ** 2 / 6.0, np.sin(safe) / safe)
    b = np.where(small, 0.5 - theta ** 2 / 24.0, (1.0 - np.cos(safe)) / safe ** 2)
    return np.eye(3) + a * K + b * (K @ K)


def log_so3(R: np.ndarray) -> np.ndarray:
    """
    Return the rotation vector (3,) of a rotation matrix (inverse of exp_so3).

    Its angle is in [0, pi].
    """
    R = np.asarray(R, dtype=np.float64)
    cos = float(np.clip((np.trace(R) - 1.0) / 2.0, -1.0, 1.0))
    angle = math.acos(cos)
    axis = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    if angle < 1e-8:
        return 0.5 * axis
    if math.pi - angle < 1e-6:   # near pi the antisymmetric part vanishes: use the symmetric part
        k = int(np.argmax(np.diag(R)))
        v = (R[:, k] + np.eye(3)[k]) / math.sqrt(2.0 * (1.0 + R[k, k]))
        return angle * v / np.linalg.norm(v)
    return angle * axis / (2.0 * math.sin(angle))


def rotation_angle_deg(R_a: np.ndarray, R_b: np.ndarray) -> float:
    """Return the angle of the rotation that takes R_b to R_a (degrees)."""
    return math.degrees(float(np.linalg.norm(log_so3(np.asarray(R_a) @ np.asarray(R_b).T))))


def nearest_rotation(M: np.ndarray) -> np.ndarray:
    """Return the rotation closest to a 3x3 matrix (Frobenius norm; det +1)."""
    u, _s, vt = np.linalg.svd(np.asarray(M, dtype=np.float64))
    d = np.sign(np.linalg.det(u @ vt))
    return u @ np.diag([1.0, 1.0, d]) @ vt
