# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The downscaled fisheye pixel grid stage 2 works on.

Rays, the horizon, distances along the floor.
"""
from __future__ import annotations

from dataclasses import dataclass
import functools
import math

import cv2
from guidance_nodes.floor_expansion.expansion_options import FarAheadOptions
from guidance_nodes.geometry.camera_models import CameraModel
from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.geometry.plane_area import solid_angles
import numpy as np

Box = tuple[slice, slice]
# The far-ahead region's box is found on every 4th working pixel (it is a coarse wedge).
FAR_BOX_STEP_PX = 4


@dataclass(frozen=True, eq=False)
class WorkingGrid:
    """Rays, validity and solid angles of the downscaled fisheye pixel grid."""

    scale: int
    # (3, h, w) float32 unit rays, fisheye frame, one contiguous plane per axis
    rays: np.ndarray
    valid: np.ndarray       # (h, w) inside the image circle
    omega: np.ndarray       # (h, w) solid angle of each working pixel (scale^2 pixels)

    @property
    def shape(self) -> tuple[int, int]:
        return self.valid.shape


@functools.lru_cache(maxsize=8)
def working_grid(model: CameraModel, scale: int) -> WorkingGrid:
    """
    Return the working grid of a fisheye model.

    Pixel (i, j) covers full pixels scale*i .. scale*i+scale-1.
    """
    h, w = model.height // scale, model.width // scale
    v, u = np.mgrid[0:h, 0:w]
    centre = (scale - 1) / 2.0
    uv = np.stack([u.ravel() * scale + centre, v.ravel() * scale + centre],
                  axis=1).astype(np.float64)
    rays, valid = model.unproject(uv)
    rays = rays.reshape(h, w, 3).astype(np.float32)
    valid = valid.reshape(h, w)
    return WorkingGrid(scale=scale, rays=np.ascontiguousarray(rays.transpose(2, 0, 1)),
                       valid=valid,
                       omega=solid_angles(rays, valid))


def ray_plane_cosines(grid: WorkingGrid, plane_fisheye: FloorPlane) -> np.ndarray:
    """Return n . v of every working pixel's ray (negative: below the horizon; NaN outside)."""
    n = plane_fisheye.normal.astype(np.float32)
    x, y, z = grid.rays
    return x * n[0] + y * n[1] + z * n[2]


def below_horizon(cos_n: np.ndarray, valid: np.ndarray, margin_deg: float) -> np.ndarray:
    """Pixels inside the circle whose ray points below the horizon by margin_deg (v.n < -sin)."""
    with np.errstate(invalid='ignore'):
        return valid & (cos_n < -math.sin(math.radians(margin_deg)))


def within_m(cos_n: np.ndarray, height_m: float, distance_m: float) -> np.ndarray:
    """
    Mark the pixels whose ray meets the floor at most distance_m from the camera's foot.

    The distance is along the floor.
    """
    with np.errstate(invalid='ignore'):
        return -cos_n >= height_m / math.hypot(height_m, distance_m)


def to_working_pixels(points_fisheye: np.ndarray, model: CameraModel,
                      grid: WorkingGrid) -> np.ndarray:
    """Working-grid (row, col) of fisheye-frame points that project into the image, (N, 2) int."""
    uv, ok = model.project(points_fisheye)
    uv = uv[ok]
    h, w = grid.shape
    col = np.clip(np.floor((uv[:, 0] + 0.5) / grid.scale).astype(np.int64), 0, w - 1)
    row = np.clip(np.floor((uv[:, 1] + 0.5) / grid.scale).astype(np.int64), 0, h - 1)
    return np.stack([row, col], axis=1)


def floor_axes(grid: WorkingGrid, plane_fisheye: FloorPlane, box: Box | None = None,
               step: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """
    Return each working ray's components along and across the view direction on the floor.

    Over box, every step-th pixel: along the camera's view direction laid on the floor and across
    it (to the side). A ray meeting the floor at t = height / -(n . v) lands t * along ahead.
    """
    n = plane_fisheye.normal.astype(np.float32)
    forward = np.array([0.0, 0.0, 1.0], np.float32) - n[2] * n
    forward /= max(float(np.linalg.norm(forward)), 1e-6)
    side = np.cross(n, forward)
    box = box or (slice(None), slice(None))
    x, y, z = (r[box][::step, ::step] for r in grid.rays)
    return (x * forward[0] + y * forward[1] + z * forward[2]), (x * side[0] + y * side[1] + z
                                                                * side[2])


def far_ahead(grid: WorkingGrid, cos_n: np.ndarray, plane_fisheye: FloorPlane,
              options: FarAheadOptions,
              box: Box | None = None, step: int = 1) -> np.ndarray:
    """
    Mark the rays meeting the floor at least min_m ahead, within cone_deg of the view direction.

    The rays are those of cos_n over box, every step-th.
    """
    along, across = floor_axes(grid, plane_fisheye, box, step)
    return (cos_n < 0) & (along * np.float32(plane_fisheye.offset) >= options.min_m * -cos_n) \
        & (np.abs(across) <= along * np.float32(math.tan(math.radians(options.cone_deg))))


def far_ahead_box(grid: WorkingGrid, cos_n: np.ndarray, plane_fisheye: FloorPlane,
                  options: FarAheadOptions,
                  step: int = FAR_BOX_STEP_PX) -> Box | None:
    """
    Find the box (working pixels) of the far-ahead region, on every step-th pixel.

    None when it is empty.
    """
    coarse = far_ahead(grid, cos_n[::step, ::step], plane_fisheye, options, step=step)
    rows, cols = np.flatnonzero(coarse.any(axis=1)), np.flatnonzero(coarse.any(axis=0))
    if len(rows) == 0:
        return None
    h, w = cos_n.shape
    return (slice(max(rows[0] * step - step, 0), min(rows[-1] * step + 2 * step, h)),
            slice(max(cols[0] * step - step, 0), min(cols[-1] * step + 2 * step, w)))


def mask_box(mask: np.ndarray) -> Box | None:
    """Return the bounding box of a mask's pixels (None: empty)."""
    rows, cols = np.flatnonzero(mask.any(axis=1)), np.flatnonzero(mask.any(axis=0))
    if len(rows) == 0:
        return None
    return slice(rows[0], rows[-1] + 1), slice(cols[0], cols[-1] + 1)


def upscale(mask_small: np.ndarray, scale: int, full_valid: np.ndarray) -> np.ndarray:
    """
    Upscale a working-resolution mask to full resolution, inside the image circle.

    Bilinear, cut at one half.
    """
    full_h, full_w = full_valid.shape
    up = cv2.resize(mask_small.view(np.uint8) * np.uint8(255), None, fx=scale, fy=scale,
                    interpolation=cv2.INTER_LINEAR)
    out = np.zeros((full_h, full_w), bool)
    out[:up.shape[0], :up.shape[1]] = up[:full_h, :full_w] >= 128
    return out & full_valid


__all__ = ['Box', 'WorkingGrid', 'below_horizon', 'far_ahead', 'far_ahead_box', 'floor_axes',
           'mask_box',
           'ray_plane_cosines', 'to_working_pixels', 'upscale', 'within_m', 'working_grid']
