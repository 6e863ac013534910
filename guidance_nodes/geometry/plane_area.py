# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Floor area seen by camera rays: the footprint of a ray cast onto the floor plane, written once.

A ray v of solid angle omega meets the plane n . p + d = 0 (d > 0 is the camera's height) at
range d |v| / -(n . v); there it covers d^2 omega |v|^3 / |n . v|^3 of floor (range^2 omega over
the cosine of incidence). For unit rays |v| = 1; for a pinhole's rays v = (x, y, 1) through the
z = 1 image plane a pixel's solid angle is 1 / (fx fy |v|^3), so its footprint is
d^2 / (fx fy |n . v|^3). Rays that miss the floor (n . v >= 0) or meet it beyond max_range_m
count nothing: near the horizon a footprint grows without bound.
"""
from __future__ import annotations

import functools

from guidance_nodes.geometry.camera_models import CameraModel
from guidance_nodes.geometry.camera_models import PinholeModel
from guidance_nodes.geometry.floor_frame import FloorPlane
import numpy as np


def area_on_plane_m2(cos_n: np.ndarray, omega: np.ndarray | float, height_m: float, *,
                     max_range_m: float,
                     ray_norm: np.ndarray | float = 1.0) -> float:
    """
    Floor area (m^2) of rays with n .

    V = cos_n and solid-angle weights omega (per ray, or one for all).

    ray_norm: |v| of the rays when they are not unit (a pinhole's (x, y, 1)); omega is then the
    weight of the formula above (1 / (fx fy) for a pinhole pixel), not a solid angle.
    """
    with np.errstate(invalid='ignore'):
        counted = (cos_n < 0) & (-cos_n * max_range_m >= height_m * ray_norm)
    c = cos_n[counted].astype(np.float64)
    weights = omega if np.isscalar(omega) else np.asarray(omega)[counted]
    return float(height_m ** 2 * np.sum(weights / -(c * c * c)))


def pinhole_floor_area_m2(mask: np.ndarray, model: PinholeModel, plane: FloorPlane, *,
                          max_range_m: float = 20.0, stride_px: int = 2) -> float:
    """
    Floor area (m^2) of a pinhole's mask pixels (A1 of the depth floor).

    Plane in the camera's frame.

    Every stride_px-th pixel stands for stride_px^2 pixels: the footprint varies smoothly over
    the image, so a strided sample gives the same area for a fraction of the work.
    """
    rows, cols = np.nonzero(mask[::stride_px, ::stride_px])
    centre = (stride_px - 1) / 2.0   # of the stride_px^2 block each sample stands for
    x = ((cols * stride_px + centre - model.cx) / model.fx).astype(np.float32)
    y = ((rows * stride_px + centre - model.cy) / model.fy).astype(np.float32)
    n = plane.normal.astype(np.float32)
    cos_n = n[0] * x + n[1] * y + n[2]
    return area_on_plane_m2(cos_n, stride_px * stride_px / (model.fx * model.fy), plane.offset,
                            max_range_m=max_range_m, ray_norm=np.sqrt(x * x + y * y + 1))


def solid_angles(rays: np.ndarray, valid: np.ndarray) -> np.ndarray:
    """
    Solid angle (sr) of each cell of a grid of unit rays (H, W, 3); 0 where invalid.

    From central differences of the rays along both grid axes, so a grid of every 2nd pixel
    gives the solid angle of 2x2 pixels.
    """
    r = np.nan_to_num(rays.astype(np.float64))
    omega = np.abs(np.einsum('hwc,hwc->hw', r, np.cross(np.gradient(r, axis=1),
                                                        np.gradient(r, axis=0))))
    omega[~valid] = 0.0
    # Next to the image circle a neighbour's ray is missing: use the median of the interior.
    border = valid & ~_interior(valid)
    interior = valid & ~border
    if np.any(border):
        omega[border] = np.median(omega[interior]) if np.any(interior) else 0.0
    return omega.astype(np.float32)


@functools.lru_cache(maxsize=16)
def pixel_solid_angles(model: CameraModel) -> np.ndarray:
    """Solid angle (sr) of every pixel (H, W) float32 of a camera model, read-only, cached."""
    rays, valid = model.pixel_rays()
    out = solid_angles(rays, valid)
    out.setflags(write=False)
    return out


def model_floor_area_m2(mask: np.ndarray, model: CameraModel, plane: FloorPlane, *,
                        max_range_m: float = 20.0) -> float:
    """Floor area (m^2) seen by any camera model's mask pixels (plane in the camera's frame)."""
    rays, valid = model.pixel_rays()
    sel = mask.astype(bool) & valid
    r = rays[sel].astype(np.float64)
    cos_n = r @ plane.normal
    return area_on_plane_m2(cos_n, pixel_solid_angles(model)[sel], plane.offset,
                            max_range_m=max_range_m)


def points_floor_area_m2(points: np.ndarray, model: PinholeModel, plane: FloorPlane,
                         stride_px: int) -> float:
    """
    Return the floor area (m^2) of a pinhole's strided floor points (N, 3).

    Each stands for stride_px^2 pixels: the footprints of the rays through them, cast onto the
    plane.
    """
    p = np.asarray(points, np.float64)
    z = np.maximum(p[:, 2], 1e-6)
    rays = p / z[:, None]                      # through the z = 1 image plane
    cos_n = rays @ plane.normal
    return area_on_plane_m2(cos_n, stride_px * stride_px / (model.fx * model.fy), plane.offset,
                            max_range_m=np.inf, ray_norm=np.linalg.norm(rays, axis=1))


def _interior(valid: np.ndarray) -> np.ndarray:
    inner = valid.copy()
    inner[1:, :] &= valid[:-1, :]
    inner[:-1, :] &= valid[1:, :]
    inner[:, 1:] &= valid[:, :-1]
    inner[:, :-1] &= valid[:, 1:]
    return inner


__all__ = ['area_on_plane_m2', 'model_floor_area_m2', 'pinhole_floor_area_m2',
           'pixel_solid_angles',
           'points_floor_area_m2', 'solid_angles']
