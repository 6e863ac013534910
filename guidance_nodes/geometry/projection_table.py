# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
A camera model's projection tabulated once: rays -> pixels by a bilinear lookup, for any model.

The model's own ``project`` (trigonometry, an odd polynomial, for the ocam model a root search)
costs more per frame than anything done with its answer. Tabulated once per model over the
stereographic coordinates (x, y) / (|v| + z) of a ray v, which map every direction within 175 deg
of the axis onto a bounded square without the pole at 90 deg that (x/z, y/z) has, projecting a
million rays is one cv2.remap: within a few hundredths of a pixel of ``project`` (it is smooth),
and invalid (never claimed in view) within one table step of the rim of the field of view.
"""
from __future__ import annotations

import functools
import math

import cv2
from guidance_nodes.geometry.camera_models import CameraModel
import numpy as np

RAY_TABLE_STEP = 0.003     # grid step (stereographic units, ~0.17 deg at 90 deg off the axis)
# projection of a ray outside the image: interpolating with it stays outside
FAR_OUTSIDE_PX = -1e5
_INSIDE = 0.999            # the looked-up validity: all four table entries are in the image


def _table_extent(model: CameraModel) -> float:
    """
    Return half the side of the stereographic square the table covers.

    It covers the field of view and a margin.
    """
    return math.tan(min(model.max_angle_rad, math.radians(175.0)) / 2) + 4 * RAY_TABLE_STEP


@functools.lru_cache(maxsize=4)
def ray_table(model: CameraModel) -> np.ndarray:
    """
    float32 (N, N, 3).

    Fisheye pixel (u, v) of the ray whose stereographic coordinates are (col, row) * RAY_TABLE_STEP
    - extent, and 1 where it is in the image (else 0, u = v = FAR_OUTSIDE_PX).
    """
    extent = _table_extent(model)
    grid = np.arange(-extent, extent + RAY_TABLE_STEP / 2, RAY_TABLE_STEP)
    a, b = np.meshgrid(grid, grid)                       # a: x direction (columns), b: y (rows)
    r2 = a * a + b * b
    rays = np.stack([2 * a, 2 * b, 1 - r2], axis=-1).reshape(-1, 3) / (1 + r2).reshape(-1, 1)
    uv, ok = model.project(rays)
    table = np.concatenate([np.where(ok[:, None], uv, FAR_OUTSIDE_PX), ok[:, None]], axis=1)
    table = table.astype(np.float32).reshape(len(grid), len(grid), 3)
    table.setflags(write=False)
    return table


def table_coordinates(model: CameraModel, x: np.ndarray, y: np.ndarray,
                      z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """
    Return float32 (column, row) in the model's ray_table of directions (x, y, z).

    The directions may be of any length and shape.
    """
    extent = _table_extent(model)
    # In the precision given (float32 grids of cells, float64 rays of a view), cast at the end.
    x, y, z = np.asarray(x), np.asarray(y), np.asarray(z)
    dtype = np.result_type(x, y, z, np.float32)
    step, tiny = dtype.type(RAY_TABLE_STEP), dtype.type(1e-6)
    norm = np.sqrt(x * x + y * y + z * z)
    # Behind the camera |v| + z -> 0: the coordinates run far off the table (clipped: invalid).
    scale = 1 / (np.maximum(norm + z, tiny * norm) * step)
    offset, limit = dtype.type(extent / RAY_TABLE_STEP), dtype.type(len(ray_table(model)) + 10.0)
    cols = np.clip(x * scale + offset, dtype.type(-10.0), limit).astype(np.float32)
    rows = np.clip(y * scale + offset, dtype.type(-10.0), limit).astype(np.float32)
    return cols, rows


def look_up(model: CameraModel, cols: np.ndarray,
            rows: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """
    (u, v, in view) of table coordinates (any 2-D shape, or 1-D).

    U = v = FAR_OUTSIDE_PX where not in view.
    """
    flat = cols.ndim == 1
    c, r = (cols[None, :], rows[None, :]) if flat else (cols, rows)
    looked_up = cv2.remap(ray_table(model), c, r, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT,
                          borderValue=(FAR_OUTSIDE_PX, FAR_OUTSIDE_PX, 0.0))
    if flat:
        looked_up = looked_up[0]
    inside = looked_up[..., 2] > _INSIDE
    far = np.float32(FAR_OUTSIDE_PX)
    return np.where(inside, looked_up[..., 0], far), np.where(inside, looked_up[..., 1],
                                                              far), inside


def project_by_table(model: CameraModel, rays: np.ndarray) -> np.ndarray:
    """
    Return float32 (N, 2) fisheye pixels of (N, 3) rays in the camera frame.

    FAR_OUTSIDE_PX where not in view.
    """
    rays = np.asarray(rays, np.float64)
    u, v, _inside = look_up(model, *table_coordinates(model, rays[:, 0], rays[:, 1], rays[:, 2]))
    return np.stack([u, v], axis=1)


__all__ = ['FAR_OUTSIDE_PX', 'RAY_TABLE_STEP', 'look_up', 'project_by_table', 'ray_table',
           'table_coordinates']
