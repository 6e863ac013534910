# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Line correspondences with a known answer, as the fisheye would measure them (tests, benchmarks).

Random 3-D segments in front of the depth camera; each one's fisheye normal n^F is fitted to the
segment's pixels (one per pixel of its image, with Gaussian pixel noise) lifted back to rays, as
fisheye_lines does, with the fit's covariance; the depth side is exact.
"""
from __future__ import annotations

import math

from guidance_nodes.calibration.correspondences import expected_residual_sigmas
from guidance_nodes.calibration.correspondences import LineCorrespondences
from guidance_nodes.calibration.fisheye_lines import fit_great_circle
from guidance_nodes.calibration.fisheye_lines import normal_covariance
from guidance_nodes.calibration.fisheye_lines import pixels_per_radian
from guidance_nodes.calibration.rotations import exp_so3
import numpy as np


def random_lines(rng: np.random.Generator, count: int) -> tuple[np.ndarray, np.ndarray]:
    """Segments' middles (N, 3) in front of the depth camera (1-3 m) and unit directions (N, 3)."""
    points = rng.uniform([-1.2, -0.9, 1.0], [1.2, 0.9, 3.0], (count, 3))
    directions = rng.normal(size=(count, 3))
    return points, directions / np.linalg.norm(directions, axis=1, keepdims=True)


def seen_normals(points: np.ndarray, directions: np.ndarray, R: np.ndarray, t: np.ndarray, model,
                 rng: np.random.Generator, *, noise_px: float,
                 length_m: float = 0.5) -> tuple[np.ndarray, np.ndarray]:
    """
    Measure n^F of each line as the fisheye would, with the fit's covariance (N, 3, 3).

    One edge pixel per pixel of the segment's image, noisy, lifted, fitted.
    """
    normals, covariances = [], []
    floor = 0.15 / pixels_per_radian(model)
    for p, v in zip(points, directions):
        dense, ok = model.project((p + np.outer(np.linspace(-0.5, 0.5, 200) * length_m, v)) @ R.T
                                  + t)
        length_px = float(np.linalg.norm(np.diff(dense[ok], axis=0),
                                         axis=1).sum()) if ok.sum() > 1 else 0.0
        s = np.linspace(-0.5, 0.5, max(10, int(length_px))) * length_m
        uv, ok = model.project((p + np.outer(s, v)) @ R.T + t)
        uv = uv[ok] + rng.normal(scale=noise_px, size=(int(ok.sum()), 2))
        rays, good = model.unproject(uv)
        n = fit_great_circle(rays[good])
        normals.append(n)
        covariances.append(normal_covariance(n, rays[good], floor))
    return np.array(normals), np.array(covariances)


def synthetic_correspondences(rng: np.random.Generator, count: int, model, R: np.ndarray,
                              t: np.ndarray, *,
                              noise_px: float) -> LineCorrespondences:
    """Draw count correspondences of random lines, the fisheye's normals measured at noise_px."""
    points, directions = random_lines(rng, count)
    normals, covariances = seen_normals(points, directions, R, t, model, rng, noise_px=noise_px)
    # The depth lines are exact here; their sigmas only floor the weights.
    s_rot, s_t = expected_residual_sigmas(points, directions, covariances, np.full(count, 1e-4),
                                          np.full(count, 1e-4), R, t)
    return LineCorrespondences.of(points, directions, normals, rotation_sigma=s_rot,
                                  translation_sigma=s_t)


def start_off(R: np.ndarray, t: np.ndarray, rng: np.random.Generator, *, deg: float = 5.0,
              m: float = 0.05) -> tuple[np.ndarray, np.ndarray]:
    """Extrinsics exactly deg and m away from (R, t), in random directions."""
    axis, shift = rng.normal(size=3), rng.normal(size=3)
    return (exp_so3(math.radians(deg) * axis / np.linalg.norm(axis)) @ R,
            t + m * shift / np.linalg.norm(shift))
