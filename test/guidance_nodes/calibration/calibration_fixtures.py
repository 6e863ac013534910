"""Synthetic data with known answers for the calibration tests: line correspondences seen through
the fisheye model with pixel noise, fisheye images of great circles, depth images of a box room."""
from __future__ import annotations

import math

import numpy as np

from guidance_nodes.calibration.correspondences import LineCorrespondences, expected_residual_sigmas
from guidance_nodes.calibration.fisheye_lines import fit_great_circle, normal_covariance
from guidance_nodes.calibration.rotations import exp_so3
from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.paths import default_rig_file
from guidance_nodes.rig import load_rig

TRUE_R = exp_so3(np.radians([1.5, -2.0, 0.8]))
TRUE_T = np.array([0.012, -0.058, 0.015])


def default_rig():
    return load_rig(default_rig_file())


def random_lines(rng: np.random.Generator, count: int) -> tuple[np.ndarray, np.ndarray]:
    """Segments' middles (N, 3) in front of the depth camera (1-3 m) and unit directions (N, 3)."""
    points = rng.uniform([-1.2, -0.9, 1.0], [1.2, 0.9, 3.0], (count, 3))
    directions = rng.normal(size=(count, 3))
    return points, directions / np.linalg.norm(directions, axis=1, keepdims=True)


def seen_normals(points: np.ndarray, directions: np.ndarray, R: np.ndarray, t: np.ndarray, model,
                 rng: np.random.Generator, *, noise_px: float, length_m: float = 0.5,
                 samples: int = 60) -> tuple[np.ndarray, np.ndarray]:
    """n^F of each line as the fisheye would measure it (the segment's pixels, noisy, lifted, fitted)
    and the fit's covariance (N, 3, 3)."""
    normals, covariances = [], []
    for p, v in zip(points, directions):
        s = np.linspace(-0.5 * length_m, 0.5 * length_m, samples)
        world = (p + np.outer(s, v)) @ R.T + t
        uv, ok = model.project(world)
        uv = uv[ok] + rng.normal(scale=noise_px, size=(int(ok.sum()), 2))
        rays, good = model.unproject(uv)
        n = fit_great_circle(rays[good])
        normals.append(n)
        covariances.append(normal_covariance(n, rays[good], 0.15 / 330.0))
    return np.array(normals), np.array(covariances)


def synthetic_correspondences(rng: np.random.Generator, count: int, *, noise_px: float,
                              R: np.ndarray = TRUE_R, t: np.ndarray = TRUE_T) -> LineCorrespondences:
    """count correspondences of random lines with the fisheye's normals measured at noise_px."""
    model = fisheye_model(default_rig().fisheye)
    points, directions = random_lines(rng, count)
    normals, covariances = seen_normals(points, directions, R, t, model, rng, noise_px=noise_px)
    # The depth lines are exact here; their sigmas only floor the weights.
    s_rot, s_t = expected_residual_sigmas(points, directions, covariances, np.full(count, 1e-4),
                                          np.full(count, 1e-4), R, t)
    return LineCorrespondences.of(points, directions, normals, rotation_sigma=s_rot, translation_sigma=s_t)


def start_off(R: np.ndarray, t: np.ndarray, rng: np.random.Generator, *, deg: float = 5.0,
              m: float = 0.05) -> tuple[np.ndarray, np.ndarray]:
    """Extrinsics exactly deg and m away from (R, t), in random directions."""
    axis, shift = rng.normal(size=3), rng.normal(size=3)
    return (exp_so3(math.radians(deg) * axis / np.linalg.norm(axis)) @ R,
            t + m * shift / np.linalg.norm(shift))


def great_circle_image(model, normals: np.ndarray, *, levels: tuple[float, ...], noise: float = 2.0,
                       rng: np.random.Generator | None = None) -> np.ndarray:
    """A grey fisheye picture whose only edges are the given great circles (anti-aliased steps)."""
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
