# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The floor boundary of the vertical view: per column, where the floor seen from below ends.

The boundary row of a column is the foot of whatever stands there (a wall, a jamb, a box); with
the camera's height above the floor its elevation gives the foot's horizontal distance, hence its
position on the floor (user_footprint axes).
"""
from __future__ import annotations

from dataclasses import dataclass
import math

import cv2
from guidance_nodes.doors.options import BoundaryOptions
from guidance_nodes.doors.vertical_view import VerticalView
import numpy as np


@dataclass(frozen=True)
class FloorBoundary:
    """Per view column: the row where the floor seen from below ends, and its foot on the floor."""

    row: np.ndarray          # (W,) float, the last floor row (NaN where no usable boundary)
    distance_m: np.ndarray   # (W,) horizontal distance from the camera to the foot (NaN if none)
    foot_xy: np.ndarray      # (W, 2) foot in user_footprint (NaN if none)
    # (W,) how far the floor's colour runs on unbroken beyond distance_m (wall_foot; >= it, inf:
    # to the horizon); None: the foot is where distance_m says
    reach_m: np.ndarray | None = None


def floor_boundary(view: VerticalView, floor_view: np.ndarray, *,
                   options: BoundaryOptions = BoundaryOptions(),
                   first_row: int = 0) -> FloorBoundary:
    """
    Return the top of the floor run that starts at the lowest floor pixel of each column.

    Only rows from first_row on are looked at: the rest of floor_view may be left unsampled.
    """
    below = floor_view[first_row:]
    # bridge small holes (markers, reflections) so a run does not stop early
    if options.close_px > 1:
        below = cv2.morphologyEx(below, cv2.MORPH_CLOSE, np.ones((options.close_px, 1), np.uint8))
    floor = below > 0
    h, w = floor_view.shape
    row1 = np.arange(first_row + 1, h + 1, dtype=np.int16)[:, None]   # row index + 1 (0: none)
    lowest = np.max(floor * row1, axis=0) - 1                     # lowest floor row, -1 if none
    any_floor = lowest >= 0
    # non-floor above the lowest floor
    gap = ~floor & (row1 <= lowest[None, :])
    above_gap = np.max(gap * row1, axis=0) - 1
    above_gap[any_floor & (above_gap < first_row)] = first_row - 1   # the run reaches first_row
    top = (above_gap + 1).astype(float)
    top[~any_floor] = np.nan
    # The boundary must lie inside the fisheye: the pixel above it must be a seen non-floor pixel.
    seen_above = np.zeros(w, bool)
    idx = np.nan_to_num(top, nan=0).astype(int)
    has_above = np.isfinite(top) & (idx >= 1)
    seen_above[has_above] = view.valid[idx[has_above] - 1, np.nonzero(has_above)[0]]
    top[~seen_above] = np.nan
    return boundary_at_rows(view, top, options)


def boundary_at_rows(view: VerticalView, rows: np.ndarray,
                     options: BoundaryOptions = BoundaryOptions()
                     ) -> FloorBoundary:
    """
    Return the boundary whose last floor row of each column is `rows` (NaN: none).

    Rows too near the horizon or too far away are left out.
    """
    top = np.array(rows, float)
    depression = -view.elevation_of_row(top)
    distance = distance_of_row(view, top)
    usable = np.isfinite(top) & (depression > math.radians(options.min_depression_deg)) \
        & (distance <= options.max_distance_m)
    top[~usable] = np.nan
    distance = np.where(usable, distance, np.nan)
    foot = view.camera_xy[None, :] + distance[:, None] * view.column_rays
    return FloorBoundary(row=top, distance_m=distance, foot_xy=foot)


def distance_of_row(view: VerticalView, rows: np.ndarray) -> np.ndarray:
    """Return the horizontal distance of the floor at float view rows (inf from the horizon up)."""
    depression = -view.elevation_of_row(np.asarray(rows, float))
    with np.errstate(invalid='ignore', divide='ignore'):
        return np.where(depression > 0, view.camera_height_m / np.tan(depression), np.inf)


def row_of_distance(view: VerticalView, distance_m: np.ndarray) -> np.ndarray:
    """Float view row of the floor at a horizontal distance (NaN stays NaN)."""
    return view.row_of_elevation(-np.arctan2(view.camera_height_m, distance_m))


def nearest_foot_distance(boundary: FloorBoundary, window_px: int) -> np.ndarray:
    """
    Per column.

    The distance of the nearest boundary foot within +-window columns (NaN if none), by one minimum
    filter.
    """
    dist = np.nan_to_num(boundary.distance_m, nan=np.inf).astype(np.float32)[None, :]
    near = cv2.erode(dist, np.ones((1, 2 * window_px + 1), np.uint8),
                     borderType=cv2.BORDER_REPLICATE)[0]
    return np.where(np.isfinite(near), near, np.nan).astype(float)
