# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The wall's foot from the image.

The floor boundary carried up to the floor-wall junction, and the straight walls fitted along it
(across the gaps a person or a box leaves).

The expanded floor mask often stops short of the wall's foot (a shadow, a colour change near
the wall, the expansion's own caution): its boundary then says the wall is nearer than it is,
and a jamb standing on it is looked for at the wrong rows. In the vertical view the floor that
the mask left out lies between its boundary and the wall's foot in the same column, of the
colour of the floor just below the boundary. `refine_boundary` climbs each column from the
mask's boundary while the colour stays the floor's (short interruptions, a grout line, bridged)
and stops where it leaves it for good: the junction. A column whose climb reaches its limit
(the wall as the floor's colour, the horizon) keeps the mask's boundary.

`fit_walls` then finds the straight walls along the refined boundary (RANSAC over its feet, a
total-least-squares refit), each with the columns it covers; gaps in its support up to
bridge_m (a person, a chair, an open door) are spanned, so a jamb beside them is still looked
for on the wall. The wall check keeps using the boundary itself, obstacles included.
"""
from __future__ import annotations

from dataclasses import dataclass
from dataclasses import replace

import cv2
from guidance_nodes.doors.floor_boundary import boundary_at_rows
from guidance_nodes.doors.floor_boundary import distance_of_row
from guidance_nodes.doors.floor_boundary import FloorBoundary
from guidance_nodes.doors.floor_boundary import row_of_distance
from guidance_nodes.doors.hypotheses import fit_wall
from guidance_nodes.doors.medians import fast_median
from guidance_nodes.doors.options import BoundaryOptions
from guidance_nodes.doors.options import WallFootOptions
from guidance_nodes.doors.vertical_view import VerticalView
from guidance_nodes.doors.wall_check import rays_line_distance
import numpy as np

MIN_HEIGHT_M = 0.1     # the per-row tolerance is that of a camera at least this high


@dataclass(frozen=True)
class WallLine:
    """
    A straight wall at floor level and the view columns it covers.

    The wall is in user_footprint of the view.
    """

    point_xy: np.ndarray
    direction_xy: np.ndarray
    first_col: int
    last_col: int
    inliers: int


@dataclass(frozen=True)
class WallFoot:
    """The refined boundary, which columns moved, and the fitted walls' distance per column."""

    boundary: FloorBoundary
    extended: np.ndarray          # (W,) bool: the junction was found above the mask's boundary
    walls: tuple[WallLine, ...]
    # (W,) along each column's bearing to the wall covering it (NaN: none)
    wall_distance_m: np.ndarray


def colour_rows(view: VerticalView, boundary: FloorBoundary,
                options: WallFootOptions) -> tuple[int, int]:
    """
    (first, stop) view rows refine_boundary reads.

    From its highest search limit down to the floor's reference rows below the lowest boundary.
    """
    finite = np.isfinite(boundary.row)
    if not finite.any():
        return 0, 0
    limit = _search_limit(view, boundary, options)
    first = int(np.floor(np.nanmin(np.where(finite, limit, np.nan))))
    stop = int(np.nanmax(boundary.row)) + options.floor_rows + 1
    return max(first, 0), min(stop, view.spec.height_px)


def _search_limit(view: VerticalView, boundary: FloorBoundary,
                  options: WallFootOptions) -> np.ndarray:
    """Per column the highest row the junction may be at: max_gain_m beyond the mask's boundary."""
    return row_of_distance(view, boundary.distance_m + options.max_gain_m)


def refine_boundary(
    view: VerticalView,
    view_bgr: np.ndarray,
    boundary: FloorBoundary,
    *,
    options: WallFootOptions = WallFootOptions(),
    boundary_options: BoundaryOptions = BoundaryOptions(),
) -> tuple[FloorBoundary, np.ndarray]:
    """
    Carry the boundary up each column to where the view's colour leaves the floor's for good.

    It also returns which columns moved; view_bgr must hold colour_rows.
    """
    first, stop = colour_rows(view, boundary, options)
    w = view.spec.width_px
    if stop - first <= options.floor_rows:
        return boundary, np.zeros(w, bool)
    band = view_bgr[first:stop]
    finite = np.isfinite(boundary.row)
    # band row of the boundary
    row_b = np.where(finite, boundary.row, first).astype(int) - first
    ref_rows = np.clip(row_b[:, None] + np.arange(options.floor_rows)[None, :], 0, stop - first
                       - 1)
    cols = np.arange(w)
    # the floor just below, per column
    reference = np.empty_like(band)
    reference[:] = fast_median(band[ref_rows, cols[:, None]].astype(np.int16),
                               axis=1).astype(np.uint8)[None]
    # (the largest channel's difference)
    b, g, r = cv2.split(cv2.absdiff(band, reference))
    floorlike = (cv2.max(cv2.max(b, g), r) <= options.floor_tolerance).astype(np.uint8)
    if options.gap_rows > 0:   # bridge short interruptions (grout, a mark) of the floor's colour
        # odd: an even kernel shifts the closing
        size = options.gap_rows + 1 + options.gap_rows % 2
        floorlike = cv2.morphologyEx(floorlike, cv2.MORPH_CLOSE, np.ones((size, 1), np.uint8))
    rows = np.arange(stop - first)[:, None]
    gap = (floorlike == 0) & (rows < row_b[None, :])
    # nearest non-floor row above
    above = np.where(gap.any(axis=0), (gap * (rows + 1)).max(axis=0) - 1, -1)
    # the new last floor row
    junction = above + 1 + first
    limit = _search_limit(view, boundary, options)
    moved = finite & (junction < boundary.row) & (junction >= np.nan_to_num(limit, nan=np.inf)) \
        & view.valid[np.clip(junction - 1, 0, None), cols]
    gain = np.where(moved, np.nan_to_num(boundary.row) - junction, 0).clip(0, 255).astype(np.uint8)
    # The junction is a continuous curve: a column that moved unlike its neighbours is noise.
    typical = cv2.medianBlur(gain[None, :], 2 * options.agree_cols + 1)[0].astype(int)
    unlike = np.abs(gain.astype(int) - typical) > options.agree_rows
    moved &= ~unlike
    new_rows = np.where(moved, junction, boundary.row)
    # Left behind where its neighbours moved up: the junction there is not known (a reflection, a
    # mark), and the mask's boundary would say something stands in front of the wall.
    new_rows = np.where(finite & unlike & (typical > options.agree_rows), np.nan, new_rows)
    refined = boundary_at_rows(view, new_rows, boundary_options)
    top = np.fmax(np.fmax(junction, limit), new_rows - options.reach_rows)
    reach_rows = np.where(finite, np.fmin(boundary.row, top), np.nan)
    return replace(refined, reach_m=_reach(view, refined, reach_rows)), moved


def _reach(view: VerticalView, refined: FloorBoundary, reach_rows: np.ndarray) -> np.ndarray:
    """
    Return per column how far the floor's colour runs on unbroken: the distance of reach_rows.

    Where the climb found no junction (a wall of the floor's colour, within floor_tolerance of
    it: door6's white wall on a cream floor differs by 19 of 255, door1's grey wall on grey
    tiles by 17) the foot lies somewhere between the mask's boundary and the climb's top, and
    only the image's colour, not the mask, can say that something stands in front of a wall
    line there. Never nearer than the refined foot; inf at or above the horizon, NaN where the
    refined foot is unknown. At most reach_rows above it: where the climb reached its limit the
    mask's boundary was 9 rows or less short of the true junction in 95 % of the columns (door1
    4914 columns, door6 8 rows of 4152), while a floor-coloured panel standing in front of the
    wall (door9, a wood-brown leaf on a wood floor) leaves the boundary 30 rows short.
    """
    reach = np.where(np.isfinite(reach_rows), distance_of_row(view, reach_rows),
                     refined.distance_m)
    return np.where(np.isfinite(refined.distance_m), np.fmax(reach, refined.distance_m), np.nan)


def fit_walls(view: VerticalView, boundary: FloorBoundary, *,
              options: WallFootOptions = WallFootOptions(),
              rng: np.random.Generator | None = None) -> tuple[WallLine, ...]:
    """Straight walls along the boundary, largest first (sequential RANSAC, then a refit)."""
    # the same walls for the same boundary
    rng = rng if rng is not None else np.random.default_rng(0)
    cols = np.flatnonzero(np.isfinite(boundary.distance_m))
    walls: list[WallLine] = []
    while len(walls) < options.max_walls and len(cols) >= options.min_wall_columns:
        found = _best_wall(view, boundary, cols, options, rng)
        if found is None:
            break
        wall, used = found
        walls.append(wall)
        cols = cols[~np.isin(cols, used)]
    return tuple(_extended(view, boundary, w, options) for w in walls)


def _extended(view: VerticalView, boundary: FloorBoundary, wall: WallLine,
              options: WallFootOptions) -> WallLine:
    """
    Carry the wall's columns on over neighbouring boundary feet near its line.

    Those an earlier wall took are included (near a corner a column's foot is near both walls).
    """
    finite = np.isfinite(boundary.distance_m)
    offsets = np.abs((boundary.foot_xy - wall.point_xy) @ np.array([-wall.direction_xy[1],
                                                                    wall.direction_xy[0]]))
    near = finite & (offsets <= _tolerance(view, np.nan_to_num(boundary.distance_m), options))
    first, last = wall.first_col, wall.last_col
    while first > 0 and near[first - 1]:
        first -= 1
    while last < len(near) - 1 and near[last + 1]:
        last += 1
    return WallLine(wall.point_xy, wall.direction_xy, first, last, wall.inliers)


def _tolerance(view: VerticalView, distance_m: np.ndarray, options: WallFootOptions) -> np.ndarray:
    """How far a boundary foot may lie off a wall line: a fixed part and some view rows' worth."""
    per_row = distance_m ** 2 / max(view.camera_height_m, MIN_HEIGHT_M) * view.elevation_step_rad
    return options.wall_tolerance_m + options.wall_tolerance_rows * per_row


def _best_wall(view: VerticalView, boundary: FloorBoundary, cols: np.ndarray,
               options: WallFootOptions,
               rng: np.random.Generator) -> tuple[WallLine, np.ndarray] | None:
    """
    Find the wall with the most boundary feet near it, and the columns it used.

    One contiguous stretch of columns; None when no line has min_wall_columns.
    """
    points = boundary.foot_xy[cols]
    tolerance = _tolerance(view, boundary.distance_m[cols], options)
    n = options.ransac_iterations
    i = rng.integers(0, len(cols), n)
    j = np.clip(i + rng.integers(options.min_wall_columns // 2, 4 * options.min_wall_columns, n),
                0, len(cols) - 1)
    d = points[j] - points[i]
    length = np.hypot(d[:, 0], d[:, 1])
    normal = np.stack([-d[:, 1], d[:, 0]], axis=1) / np.maximum(length, 1e-9)[:, None]
    offset = np.abs(np.einsum('nk,mk->nm', normal, points)
                    - np.einsum('nk,nk->n', normal, points[i])[:, None])
    inlier = (offset <= tolerance[None, :]) & (length[:, None] > 1e-6)
    best = int(np.argmax(inlier.sum(axis=1)))
    if inlier[best].sum() < options.min_wall_columns:
        return None
    point, direction = points[i[best]], d[best] / max(length[best], 1e-9)
    refit = fit_wall(points[inlier[best]], point, direction, float(np.median(tolerance)),
                     iterations=2, min_points=options.min_wall_columns, min_share=0.5)
    if refit is not None:
        point, direction = refit
    offsets = np.abs((points - point) @ np.array([-direction[1], direction[0]]))
    return _stretch(view, cols, points, offsets <= tolerance, point, direction, options)


def _stretch(view: VerticalView, cols: np.ndarray, points: np.ndarray, near: np.ndarray,
             point: np.ndarray,
             direction: np.ndarray,
             options: WallFootOptions) -> tuple[WallLine, np.ndarray] | None:
    """
    Return the longest run of the wall's near columns with gaps of at most bridge_m.

    The gaps are measured along the wall.
    """
    idx = np.flatnonzero(near)
    if len(idx) < options.min_wall_columns:
        return None
    along = (points[idx] - point) @ direction
    order = np.argsort(cols[idx])
    idx, along = idx[order], along[order]
    breaks = np.flatnonzero(np.abs(np.diff(along)) > options.bridge_m) + 1
    runs = np.split(np.arange(len(idx)), breaks)
    run = max(runs, key=len)
    if len(run) < options.min_wall_columns:
        return None
    used = cols[idx[run]]
    wall = WallLine(point_xy=np.asarray(point, float), direction_xy=np.asarray(direction, float),
                    first_col=int(used.min()), last_col=int(used.max()), inliers=len(run))
    return wall, used


def wall_distances(view: VerticalView, walls: tuple[WallLine, ...]) -> np.ndarray:
    """
    Return per view column the distance along its bearing to the furthest wall that covers it.

    NaN: none. Behind a box or a person that is the wall (the boundary itself gives the nearer
    one).
    """
    out = np.full(view.spec.width_px, np.nan)
    for wall in walls:
        cols = np.arange(wall.first_col, wall.last_col + 1)
        d = rays_line_distance(view.camera_xy, view.column_rays[cols], wall.point_xy,
                               wall.direction_xy)
        out[cols] = np.fmax(out[cols], d)
    return out


def wall_foot(view: VerticalView, view_bgr: np.ndarray, boundary: FloorBoundary, *,
              options: WallFootOptions = WallFootOptions(),
              boundary_options: BoundaryOptions = BoundaryOptions()) -> WallFoot:
    """Return the refined boundary, the walls along it and their distances per column."""
    if options.enabled:
        refined, moved = refine_boundary(view, view_bgr, boundary, options=options,
                                         boundary_options=boundary_options)
    else:
        refined, moved = boundary, np.zeros(view.spec.width_px, bool)
    walls = fit_walls(view, refined, options=options) if options.fit_walls else ()
    return WallFoot(boundary=refined, extended=moved, walls=walls,
                    wall_distance_m=wall_distances(view, walls))
