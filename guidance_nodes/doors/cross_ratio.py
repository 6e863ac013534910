# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The height of a point on a vertical line from its image, by the paper's cross ratio.

Along a world-vertical line the image points A (its foot on the floor), B (where it crosses the
horizon: the camera's height), C (the point measured) and D (the vertical vanishing point) have
the cross ratio CR = (AC * BD) / (AD * BC), which projection keeps. With D at infinity it is
AC / BC, and in the world, where A is at height 0, B at the camera height h and C at height H,
AC / BC = H / (H - h); so H = h * CR / (CR - 1).

In the vertical view a world-vertical line is a column, and tan(elevation) is a projective
coordinate along it (the image of the line in a pinhole camera turned to face it): the cross
ratio is taken in it, so the height needs only the rows of A and C and the camera's height
above the floor plane (n0 / |n| of the plane: the view's camera_height_m).
"""
from __future__ import annotations

import math


def cross_ratio(t_a: float, t_b: float, t_c: float, t_d: float = math.inf) -> float:
    """
    Return (AC * BD) / (AD * BC) of four points on a line given by a projective coordinate.

    t_d = inf puts D at infinity, where the ratio is AC / BC.
    """
    if math.isinf(t_d):
        return (t_c - t_a) / (t_c - t_b)
    return ((t_c - t_a) * (t_d - t_b)) / ((t_d - t_a) * (t_c - t_b))


def cross_ratio_height(foot_elevation_rad: float, top_elevation_rad: float,
                       camera_height_m: float) -> float:
    """
    Return the height above the floor of the point at top_elevation_rad on a vertical line.

    The line's foot is seen at foot_elevation_rad (below the horizon), the camera camera_height_m
    above the floor; NaN when the points cannot be a foot and a point above it.
    """
    t_a, t_b, t_c = math.tan(foot_elevation_rad), 0.0, math.tan(top_elevation_rad)
    if not t_a < 0 or not t_c > t_a:
        return math.nan
    if t_c == t_b:        # C on the horizon: the ratio is infinite, the height the camera's
        return camera_height_m
    ratio = cross_ratio(t_a, t_b, t_c)
    return camera_height_m * ratio / (ratio - 1.0)


__all__ = ['cross_ratio', 'cross_ratio_height']
