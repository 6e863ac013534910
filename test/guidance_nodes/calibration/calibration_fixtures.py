# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Synthetic data with known answers for the calibration tests.

Line correspondences seen through the fisheye model with pixel noise, fisheye images of great
circles, depth images of a box room.
"""
from __future__ import annotations

from guidance_nodes.calibration import synthetic
from guidance_nodes.calibration.correspondences import LineCorrespondences
from guidance_nodes.calibration.rotations import exp_so3
from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.paths import default_rig_file
from guidance_nodes.rig import load_rig
import numpy as np

TRUE_R = exp_so3(np.radians([1.5, -2.0, 0.8]))
TRUE_T = np.array([0.012, -0.058, 0.015])


def default_rig():
    return load_rig(default_rig_file())


def synthetic_correspondences(rng: np.random.Generator, count: int, *, noise_px: float,
                              R: np.ndarray = TRUE_R,
                              t: np.ndarray = TRUE_T) -> LineCorrespondences:
    """Make `count` correspondences of random lines the default rig's fisheye sees at noise_px."""
    return synthetic.synthetic_correspondences(rng, count, fisheye_model(default_rig().fisheye), R,
                                               t,
                                               noise_px=noise_px)


def great_circle_image(model, normals: np.ndarray, *, levels: tuple[float, ...],
                       noise: float = 2.0,
                       rng: np.random.Generator | None = None) -> np.ndarray:
    """Draw a grey fisheye picture whose only edges are the great circles (anti-aliased steps)."""
    rays, valid = model.pixel_rays()
    image = np.full(valid.shape, 60.0, np.float32)
    px_per_rad = 330.0
    for n, level in zip(normals, levels):
        side = np.clip(0.5 + (rays @ n.astype(np.float32)) * px_per_rad, 0.0, 1.0)
        image += level * side
    if rng is not None:
        image += rng.normal(scale=noise, size=image.shape).astype(np.float32)
    image[~valid] = 0
    return np.clip(image, 0, 255).astype(np.uint8)
