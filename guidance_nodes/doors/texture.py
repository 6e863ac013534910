# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The wall through a Two-line pair resampled fronto-parallel, in CIE Lab, and its blocks' colours.

Columns are metres along the wall from the first jamb's foot (s), rows metres above the floor
(z, from texture_top_m down to 0); a strip of the floor in front of the wall comes with it (the
floor-wall junction). Verification (verification.py) reads row profiles and blocks of it.
"""
from __future__ import annotations

from dataclasses import dataclass

import cv2
from guidance_nodes.doors.hypotheses import DoorHypothesis
from guidance_nodes.doors.medians import fast_median
from guidance_nodes.doors.options import VerifyOptions
from guidance_nodes.doors.vertical_view import VerticalView
import numpy as np

MIN_BLOCK_PIXELS = 10      # a block's colour needs at least this many (seen) pixels ...
MIN_BLOCK_SEEN = 0.8       # ... and this share of it inside the fisheye
RANGE_END = 1e-9           # np.arange's stop, nudged so that the last step is included


@dataclass(frozen=True)
class WallTexture:
    """Fronto-parallel resampling of a wall: rows from texture_top_m down to 0, cols along it."""

    lab: np.ndarray       # (Z, S, 3) float32 CIE Lab
    seen: np.ndarray      # (Z, S) bool
    z_m: np.ndarray       # (Z,) height of each row
    s_m: np.ndarray       # (S,) position along the wall from the first foot
    floor_lab: np.ndarray  # (F, S, 3) the floor in front of the wall (floor_strip_m), same columns


def wall_texture(view: VerticalView, fisheye_bgr: np.ndarray, hypothesis: DoorHypothesis, *,
                 options: VerifyOptions = VerifyOptions()) -> WallTexture:
    """
    Resample the wall plane through the jambs, and the floor strip in front of it.

    The pixels come from the fisheye image (full size or reduced) through the vertical view's
    tables (no camera model needed: the view's geometry is analytic; on the vertical wall a column
    is one bearing and one horizontal distance).
    """
    step = options.texture_step_m
    s_m = np.arange(-options.margin_m, hypothesis.width_m + options.margin_m + RANGE_END, step)
    z_m = np.arange(options.texture_top_m, -RANGE_END, -step)
    near, far = options.floor_strip_m
    depth = np.arange(near, far + RANGE_END, step)
    rel = hypothesis.foot_a_xy - view.camera_xy + s_m[:, None] * hypothesis.along_xy     # (S, 2)
    towards = -hypothesis.normal_xy                             # from the wall towards the wearer
    floor = rel[None, :, :] + depth[:, None, None] * towards    # (F, S, 2)
    wall_cols = view.col_of_azimuth(np.arctan2(rel[:, 1], rel[:, 0]))
    wall_rows = view.row_of_elevation(
        np.arctan2(
            (z_m - view.camera_height_m).astype(np.float32)[:, None],
            np.hypot(rel[:, 0], rel[:, 1]).astype(np.float32)[None, :])
    )
    floor_cols = view.col_of_azimuth(np.arctan2(floor[..., 1], floor[..., 0]))
    floor_rows = view.row_of_elevation(np.arctan2(-view.camera_height_m,
                                                  np.hypot(floor[..., 0], floor[..., 1])))
    map_u = np.concatenate([np.broadcast_to(wall_cols, wall_rows.shape),
                            floor_cols]).astype(np.float32)
    map_v = np.concatenate([wall_rows, floor_rows]).astype(np.float32)
    bgr = view.sample_at(fisheye_bgr, map_u, map_v)
    lab = bgr_to_lab(bgr)
    seen = cv2.remap(view.valid_u8, map_u[:len(z_m)], map_v[:len(z_m)], cv2.INTER_NEAREST,
                     # the nearest view pixel is seen
                     borderMode=cv2.BORDER_CONSTANT, borderValue=0) > 0
    return WallTexture(lab=lab[:len(z_m)], seen=seen, z_m=z_m, s_m=s_m, floor_lab=lab[len(z_m):])


_SRGB_LINEAR = np.where(np.arange(256) <= 10.31475, np.arange(256) / 255.0 / 12.92,
                        ((np.arange(256) / 255.0 + 0.055) / 1.055) ** 2.4).astype(np.float32)
# sRGB (D65) -> XYZ over the white point, as (B, G, R) columns: cv2.transform gives X, Y, Z.
_BGR_TO_XYZ = (np.array([[0.412453, 0.357580, 0.180423], [0.212671, 0.715160, 0.072169],
                         [0.019334, 0.119193, 0.950227]]) / np.array([[0.950456], [1.0],
                                                                      [1.088754]]))[:, ::-1]
_BGR_TO_XYZ = _BGR_TO_XYZ.astype(np.float32)
_LAB_EPSILON = 216.0 / 24389.0


def bgr_to_lab(bgr: np.ndarray) -> np.ndarray:
    """
    Convert a uint8 BGR image to float32 CIE Lab (L 0..100), exactly and cheaply.

    As cv2.cvtColor of bgr / 255 to Lab (within 0.35) but exact: the sRGB curve by a table of the
    256 levels, the cube root by cv2.pow (several times cheaper than OpenCV's float conversion on
    the small textures here).
    """
    xyz = cv2.transform(_SRGB_LINEAR[bgr], _BGR_TO_XYZ)
    f = cv2.pow(xyz, 1.0 / 3.0)
    low = xyz <= _LAB_EPSILON
    if low.any():   # the linear part near black
        f = np.where(low, xyz * np.float32(24389.0 / 27.0 / 116.0) + np.float32(16.0 / 116.0), f)
    fx, fy, fz = cv2.split(f)
    return cv2.merge([116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)])


def rows_between(z_m: np.ndarray, low: float, high: float) -> np.ndarray:
    """Boolean mask of the rows whose height is within [low, high]."""
    return (z_m >= low) & (z_m <= high)


def median_colour(lab: np.ndarray, rows: np.ndarray) -> np.ndarray | None:
    """Median colour of the rows' pixels (every column), None when fewer than MIN_BLOCK_PIXELS."""
    values = lab[rows].reshape(-1, 3)
    return fast_median(values, axis=0) if len(values) >= MIN_BLOCK_PIXELS else None


def block(rows: np.ndarray, cols: np.ndarray) -> tuple:
    """
    Return the index of the rows x cols block of a (Z, S, ...) texture array.

    For boolean row and column masks: two slices (a view) when both are one run, as they usually
    are, else np.ix_.
    """
    r, c = _span(rows), _span(cols)
    return (r, c) if r is not None and c is not None else np.ix_(np.flatnonzero(rows),
                                                                 np.flatnonzero(cols))


def _span(mask: np.ndarray) -> slice | None:
    """
    Return the slice of a boolean mask that is one run, else None.

    Rows and columns usually are one run.
    """
    idx = np.flatnonzero(mask)
    if len(idx) == 0:
        return slice(0, 0)
    return slice(int(idx[0]), int(idx[-1]) + 1) if idx[-1] - idx[0] + 1 == len(idx) else None


def block_colour(texture: WallTexture, rows: np.ndarray, cols: np.ndarray) -> np.ndarray | None:
    """
    Return the median colour of the seen pixels of a rows x cols block.

    None when it has fewer than MIN_BLOCK_PIXELS pixels, or less than MIN_BLOCK_SEEN of it is seen,
    or too few are seen.
    """
    index = block(rows, cols)
    seen = texture.seen[index]
    if seen.size < MIN_BLOCK_PIXELS or seen.sum() < MIN_BLOCK_SEEN * seen.size:
        return None
    values = texture.lab[index][seen]
    return fast_median(values, axis=0) if len(values) >= MIN_BLOCK_PIXELS else None


def seen_row_medians(lab: np.ndarray, seen: np.ndarray) -> np.ndarray:
    """
    Return the (Z, 3) median colour of each row's seen pixels (NaN for a row without any).

    As np.nanmedian would give, by one sort: unseen pixels are NaN and sort last.
    """
    values = np.sort(np.where(seen[..., None], lab, np.nan), axis=1)
    count = seen.sum(axis=1)[:, None, None]                       # (Z, 1, 1)
    last = values.shape[1] - 1
    low = np.take_along_axis(values, np.clip((count - 1) // 2, 0, last), axis=1)[:, 0]
    high = np.take_along_axis(values, np.clip(count // 2, 0, last), axis=1)[:, 0]
    return np.where(count[:, 0] > 0, (low + high) / 2, np.nan)


def fill_rows(profile: np.ndarray) -> np.ndarray:
    """Rows without a seen pixel take the nearest seen row's colour."""
    ok = np.isfinite(profile[:, 0])
    if ok.all() or not ok.any():
        return np.nan_to_num(profile)
    idx = np.arange(len(profile))
    nearest = np.interp(idx, idx[ok], idx[ok]).round().astype(int)
    return profile[nearest]
