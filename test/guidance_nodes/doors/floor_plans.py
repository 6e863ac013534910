# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Floor plans for the hypothesis and wall-check tests (not a test module itself).

A plan is a list of wall segments on the floor (user_footprint x forward, y left); the camera
stands at the origin, CAMERA_HEIGHT_M above the floor. Its floor boundary is ray-cast per view
column in 2-D (the nearest segment a column's bearing meets; NaN where it meets none), and a
jamb is a VerticalLine at a floor point with the boundary distances beside it given (or its own
distance), as the line stage would measure them.
"""
from __future__ import annotations

import math

from guidance_nodes.doors.floor_boundary import FloorBoundary
from guidance_nodes.doors.lines import VerticalLine
from guidance_nodes.doors.options import ViewSpec
from guidance_nodes.doors.vertical_view import VerticalView
import numpy as np

CAMERA_HEIGHT_M = 1.3
Segment = tuple[tuple[float, float], tuple[float, float]]


def plan_view(spec: ViewSpec = ViewSpec()) -> VerticalView:
    """
    Return a vertical view of a camera at the origin looking along +x.

    Only its geometry: no tables.
    """
    T = np.eye(4)
    T[2, 3] = CAMERA_HEIGHT_M
    return VerticalView(spec, T, np.empty(0), np.empty(0), np.empty(0))


def plan_boundary(view: VerticalView, segments: list[Segment]) -> FloorBoundary:
    """
    Return the floor boundary of the plan.

    Per column, the distance to the nearest segment its bearing meets.
    """
    rays = view.column_rays
    best = np.full(len(rays), np.inf)
    for p, q in segments:
        p, q = np.asarray(p, float), np.asarray(q, float)
        edge = q - p
        den = rays[:, 0] * edge[1] - rays[:, 1] * edge[0]
        with np.errstate(divide='ignore', invalid='ignore'):
            t = (p[0] * edge[1] - p[1] * edge[0]) / den                   # along the ray
            u = (p[0] * rays[:, 1] - p[1] * rays[:, 0]) / den             # along the segment
        hit = (t > 0) & (u >= 0) & (u <= 1)
        best = np.where(hit & (t < best), t, best)
    distance = np.where(np.isfinite(best), best, np.nan)
    row = view.row_of_elevation(np.arctan2(-CAMERA_HEIGHT_M, distance))
    return FloorBoundary(row=row, distance_m=distance, foot_xy=distance[:, None] * rays)


def jamb(view: VerticalView, xy: tuple[float, float], *, left_m: float | None = None,
         right_m: float | None = None, distance_m: float | None = None,
         score: float = 0.9) -> VerticalLine:
    """
    Return a vertical line standing at floor point xy.

    The boundary distances just left and right of it (in the view) default to the point's own
    distance.
    """
    own = math.hypot(*xy)
    azimuth = math.atan2(xy[1], xy[0])
    return VerticalLine(col=int(round(float(view.col_of_azimuth(azimuth)))), azimuth_rad=azimuth,
                        distance_m=own if distance_m is None else distance_m,
                        distance_left_m=own if left_m is None else left_m,
                        distance_right_m=own if right_m is None else right_m, score=score)


def wall(x_m: float, y0: float = -4.0, y1: float = 4.0) -> Segment:
    """Return a wall across the view at x = x_m from y0 to y1."""
    return (x_m, y0), (x_m, y1)
