# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Line correspondences L_i = {p_i, v_i, n_i} and their residuals.

The residuals are those of the paper's equations (1) and (2).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class LineCorrespondences:
    """
    N line correspondences.

    `groups` (optional) marks candidates that are alternatives for one line.
    """

    points: np.ndarray              # (N, 3) p_i, depth frame, metres
    directions: np.ndarray          # (N, 3) v_i, unit, depth frame
    normals: np.ndarray             # (N, 3) n_i, unit, fisheye frame
    groups: np.ndarray | None = None   # (N,) int; at most one candidate of a group is a true match
    # (N,) rad: expected spread of the eq. (1) residual
    rotation_sigma: np.ndarray | None = None
    # (N,) rad: of the eq. (2) residual (None: all alike)
    translation_sigma: np.ndarray | None = None

    @staticmethod
    def of(points, directions, normals, groups=None, rotation_sigma=None,
           translation_sigma=None) -> 'LineCorrespondences':
        """Arrays as float64 (N, 3) with unit directions and normals."""
        p = np.asarray(points, np.float64).reshape(-1, 3)
        v = np.asarray(directions, np.float64).reshape(-1, 3)
        n = np.asarray(normals, np.float64).reshape(-1, 3)
        v = v / np.linalg.norm(v, axis=1, keepdims=True)
        n = n / np.linalg.norm(n, axis=1, keepdims=True)
        g = None if groups is None else np.asarray(groups, np.int64).reshape(-1)
        rs = None if rotation_sigma is None else np.asarray(rotation_sigma, np.float64).reshape(-1)
        ts = None if translation_sigma is None else np.asarray(translation_sigma,
                                                               np.float64).reshape(-1)
        return LineCorrespondences(p, v, n, g, rs, ts)

    def __len__(self) -> int:
        return len(self.points)

    def group_ids(self) -> np.ndarray:
        """(N,) group of every correspondence (its own index without groups)."""
        return np.arange(len(self)) if self.groups is None else self.groups

    def subset(self, index: np.ndarray) -> 'LineCorrespondences':
        def pick(a: np.ndarray | None) -> np.ndarray | None:
            return None if a is None else a[index]
        return LineCorrespondences(self.points[index], self.directions[index], self.normals[index],
                                   pick(self.groups), pick(self.rotation_sigma),
                                   pick(self.translation_sigma))

    def sigmas(self, default_rad: float) -> tuple[np.ndarray, np.ndarray]:
        """
        Return the (rotation, translation) residual sigmas in rad.

        They are default_rad where none are given.
        """
        n = len(self)
        rs = np.full(n, default_rad) if self.rotation_sigma is None else self.rotation_sigma
        ts = np.full(n, default_rad) if self.translation_sigma is None else self.translation_sigma
        return rs, ts


def residual_angles(R: np.ndarray, t: np.ndarray,
                    corr: LineCorrespondences) -> tuple[np.ndarray, np.ndarray]:
    """
    Return the residual angles (rad) of eq. (1) and eq. (2) of every correspondence.

    As (rotation, translation).
    """
    rv = corr.directions @ R.T
    rot = np.arcsin(np.clip(np.einsum('ij,ij->i', corr.normals, rv), -1.0, 1.0))
    q = corr.points @ R.T + t
    trans = np.einsum('ij,ij->i', corr.normals, q) / np.maximum(np.linalg.norm(q, axis=1), 1e-9)
    return rot, np.arcsin(np.clip(trans, -1.0, 1.0))


def expected_residual_sigmas(points: np.ndarray, directions: np.ndarray,
                             normal_covariances: np.ndarray,
                             position_sigma_m: np.ndarray, direction_sigma_rad: np.ndarray,
                             R: np.ndarray,
                             t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """
    Return the expected spread (rad) of eq. (1) and eq. (2) residuals.

    It comes from both measurements' uncertainty. The fisheye normal's covariance (N, 3, 3) moves
    n . R v and n . q (q the unit ray to the line's point) along those directions; the depth line's
    direction and position errors move them by the half of their variance that lies out of the
    plane (one of the two axes across the line).
    """
    rv = directions @ R.T
    q = points @ R.T + t
    dist = np.linalg.norm(q, axis=1)
    qhat = q / dist[:, None]
    var_rot = np.einsum('ni,nij,nj->n', rv, normal_covariances,
                        rv) + 0.5 * np.asarray(direction_sigma_rad) ** 2
    var_t = np.einsum('ni,nij,nj->n', qhat, normal_covariances,
                      qhat) + 0.5 * (np.asarray(position_sigma_m) / dist) ** 2
    return np.sqrt(var_rot), np.sqrt(var_t)
