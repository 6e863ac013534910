# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The wall check of a Two-line pair.

Does the floor boundary say its jambs stand in one wall?

Beside the pair (the margins) the boundary must continue along the line through the two feet,
and between them it must run along that line (a closed door) or behind it (floor seen through an
open door), never in front of it (something standing before the wall). A wardrobe or cupboard
stands out of the wall, so beside it the boundary steps back to the wall behind: refused. A
margin in front of the line (a pillar or cabinet beside it, an open leaf standing in the room) is
no evidence either way, but one margin must be on the wall line. A jamb whose outside is nearer
than the wall is the edge of something standing in front of the wall (it hides part of it):
refused, as are pairs whose position along an obliquely seen wall is uncertain by more than
max_along_error_m.
"""
from __future__ import annotations

from enum import Enum
import math

from guidance_nodes.doors.floor_boundary import FloorBoundary
from guidance_nodes.doors.medians import fast_median
from guidance_nodes.doors.options import HypothesisOptions
from guidance_nodes.doors.vertical_view import VerticalView
import numpy as np

MIN_COLUMNS = 2           # a stretch of boundary of fewer view columns tells nothing
# the per-row tolerance is that of a camera at least this high (no division by 0)
MIN_HEIGHT_M = 0.1


class Rejection(Enum):
    """Which check refused a pair (code branches on this, people read the message beside it)."""

    INCIDENCE = 'incidence'                   # the wall seen too obliquely
    ALONG_ERROR = 'along_error'               # its place along the wall is too uncertain
    MARGIN_BEHIND = 'margin_behind'           # a margin behind the wall line: the pair protrudes
    # a margin neither on, behind nor in front of the line
    MARGIN_OFF = 'margin_off'
    NO_WALL_BESIDE = 'no_wall_beside'         # no margin on the wall line
    TOO_NARROW = 'too_narrow'                 # too few view columns between the jambs
    INSIDE_UNSEEN = 'inside_unseen'           # the boundary between the jambs not seen
    IN_FRONT = 'in_front'                     # something in front of the wall between the jambs
    NOT_STRAIGHT = 'not_straight'             # a closed door's bottom that is not on the line
    # a jamb that is the edge of something before the wall
    OCCLUDING_JAMB = 'occluding_jamb'
    # wider than a single door, and no line between the jambs where a double door's leaves meet
    NO_MEETING_STILES = 'no_meeting_stiles'


class Margin(Enum):
    """What the boundary does beside a jamb."""

    WALL = 'wall'        # continues along the wall line
    FRONT = 'front'      # in front of it (a pillar, an open leaf)
    BEHIND = 'behind'    # behind it (the pair stands out of the wall)
    UNSEEN = 'unseen'
    MIXED = 'mixed'


Refused = tuple[Rejection, str]   # the check that refused a pair and why, in words


def rays_line_distance(origin: np.ndarray, rays: np.ndarray, point: np.ndarray,
                       direction: np.ndarray) -> np.ndarray:
    """Distance along horizontal unit rays (N, 2) from origin to the line point + s direction."""
    # origin + d ray = point + s direction  ->  d = cross(point - origin, direction) / cross(ray,
    # direction)
    dx, dy = float(direction[0]), float(direction[1])
    num = (float(point[0]) - float(origin[0])) * dy - (float(point[1]) - float(origin[1])) * dx
    den = rays[:, 0] * dy - rays[:, 1] * dx
    with np.errstate(divide='ignore', invalid='ignore'):
        d = num / den
    return np.where(d > 0, d, np.nan)


def column_range(view: VerticalView, p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """View columns between the bearings of floor points p and q (inclusive)."""
    lo, hi = column_bounds(view, p, q)
    return np.arange(lo, hi + 1)


def column_bounds(view: VerticalView, p: np.ndarray, q: np.ndarray) -> tuple[int, int]:
    """First and last view column between the bearings of floor points p and q (hi < lo: none)."""
    c = view.camera_xy
    azimuth_max, step = math.radians(view.spec.azimuth_max_deg), view.azimuth_step_rad
    cols = ((azimuth_max - math.atan2(p[1] - c[1], p[0] - c[0])) / step,
            (azimuth_max - math.atan2(q[1] - c[1], q[0] - c[0])) / step)
    lo, hi = int(math.ceil(min(cols))), int(math.floor(max(cols)))
    return max(lo, 0), min(hi, view.spec.width_px - 1)


def boundary_offsets(view: VerticalView, boundary: FloorBoundary, cols: np.ndarray,
                     point: np.ndarray, direction: np.ndarray,
                     options: HypothesisOptions) -> tuple[np.ndarray, np.ndarray]:
    """
    Return signed boundary offsets behind the wall line (m) and their tolerances.

    For the given columns.
    """
    expected = rays_line_distance(view.camera_xy, view.column_rays[cols], point, direction)
    delta = boundary.distance_m[cols] - expected
    if boundary.reach_m is not None:
        # A boundary beyond the line is behind it; a line the floor's colour reaches is on it
        # (the junction there is not seen); only one beyond the colour's reach has something in
        # front of it.
        delta = np.where(delta > 0, delta, np.minimum(boundary.reach_m[cols] - expected, 0.0))
    per_row = expected ** 2 / max(view.camera_height_m, MIN_HEIGHT_M) * view.elevation_step_rad
    tolerance = options.wall_tolerance_m + options.wall_tolerance_rows * per_row
    return delta, tolerance


def share(flags: np.ndarray) -> float:
    """Share of True in a boolean array (NaN when empty, as ndarray.mean)."""
    return np.count_nonzero(flags) / flags.size if flags.size else float('nan')


def margin_verdict(delta: np.ndarray, tolerance: np.ndarray, along_m: np.ndarray,
                   options: HypothesisOptions) -> Margin:
    """
    Return what one margin's boundary does.

    Offsets behind the wall line (m), their tolerances and the boundary points' positions along the
    line (m from the jamb, outwards).
    """
    seen = np.isfinite(delta)
    if len(delta) < MIN_COLUMNS or share(seen) < options.min_margin_seen:
        return Margin.UNSEEN
    d, tol, s = delta[seen], tolerance[seen], along_m[seen]
    on = np.abs(d) <= tol
    # The wall must continue along the margin: points bunched at the jamb are a corner seen
    # edge-on.
    spread = float(np.ptp(s[on])) if on.any() else 0.0
    if share(on) >= options.min_margin_on_wall and \
            spread >= options.min_margin_spread * (options.margin_m - options.margin_gap_m):
        return Margin.WALL
    if share(d > tol) >= options.min_margin_behind:
        return Margin.BEHIND
    if share(d <= tol) >= options.min_margin_front and not on.all():
        return Margin.FRONT
    return Margin.MIXED


def check_wall(view: VerticalView, boundary: FloorBoundary, foot_a: np.ndarray, foot_b: np.ndarray,
               *, variant: str = 'inner',
               options: HypothesisOptions = HypothesisOptions()) -> Refused | None:
    """None when the floor boundary says the two feet are jambs in one wall, else why not."""
    o = options
    width = math.hypot(*(foot_b - foot_a))
    along = (foot_b - foot_a) / width
    margins = ((foot_a - o.margin_m * along, foot_a - o.margin_gap_m * along),
               (foot_b + o.margin_gap_m * along, foot_b + o.margin_m * along))
    verdicts = []
    for side, (p, q) in zip(('left', 'right'), margins):
        cols = column_range(view, p, q)
        delta, tol = boundary_offsets(view, boundary, cols, foot_a, along, o)
        jamb = foot_a if side == 'left' else foot_b
        outwards = -along if side == 'left' else along
        verdict = margin_verdict(delta, tol, (boundary.foot_xy[cols] - jamb) @ outwards, o)
        if verdict is Margin.BEHIND:
            return Rejection.MARGIN_BEHIND, f'{side} margin behind the wall line (protrudes)'
        if verdict is Margin.MIXED:
            return Rejection.MARGIN_OFF, f'{side} margin off the wall line (protrudes)'
        verdicts.append(verdict)
    # (two margins in front: a recess's reveal looks like that too)
    if Margin.WALL not in verdicts:
        return Rejection.NO_WALL_BESIDE, 'no wall seen beside the jambs'
    inset = o.inside_inset * width * along
    inside = column_range(view, foot_a + inset, foot_b - inset)
    if len(inside) < MIN_COLUMNS:
        return Rejection.TOO_NARROW, 'too narrow in the view'
    delta, tol = boundary_offsets(view, boundary, inside, foot_a, along, o)
    seen = np.isfinite(delta)
    if share(seen) < o.min_inside_seen:
        return Rejection.INSIDE_UNSEEN, 'floor boundary between the jambs not seen'
    in_front = share(delta[seen] < -tol[seen])
    if in_front > o.max_inside_in_front:
        return (
            Rejection.IN_FRONT,
            f'something in front of the wall between the jambs ({in_front:.0%})',)
    on_line = share(np.abs(delta[seen]) <= tol[seen])
    if variant == 'inner' and on_line < o.min_inside_on_wall:
        # The line was fitted to this stretch: a closed door's bottom is straight (a corner is
        # not).
        return (
            Rejection.NOT_STRAIGHT,
            f'floor boundary between the jambs is not straight ({on_line:.0%} on the line)',)
    return None


def occluding(view: VerticalView, boundary: FloorBoundary, cols: np.ndarray, point: np.ndarray,
              direction: np.ndarray, options: HypothesisOptions) -> bool:
    """
    Tell whether the floor just outside a jamb is in front of the wall line.

    Then the line is the edge of an object standing before the wall (a cabinet hiding part of it),
    not a jamb in it.
    """
    cols = cols[(cols >= 0) & (cols < view.spec.width_px)]
    delta, tolerance = boundary_offsets(view, boundary, cols, point, direction, options)
    seen = np.isfinite(delta)
    return bool(seen.sum() >= MIN_COLUMNS and fast_median(delta[seen] + tolerance[seen]) < 0)


def wall_normal(view: VerticalView, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(2,) unit normal of the wall through feet a and b, pointing away from the camera."""
    along = (b - a) / math.hypot(*(b - a))
    normal = np.array([-along[1], along[0]])
    centre = (a + b) / 2
    view_dir = (centre - view.camera_xy) / max(math.hypot(*(centre - view.camera_xy)), 1e-9)
    return -normal if normal @ view_dir < 0 else normal   # through the door: away from the wearer


def check_view_of_wall(view: VerticalView, a: np.ndarray, b: np.ndarray, normal: np.ndarray,
                       options: HypothesisOptions) -> Refused | None:
    """None when the wall through feet a and b is seen squarely enough to place the pair on it."""
    centre = (a + b) / 2
    view_dir = (centre - view.camera_xy) / max(math.hypot(*(centre - view.camera_xy)), 1e-9)
    cos_incidence = min(1.0, abs(float(normal @ view_dir)))
    incidence = math.degrees(math.acos(cos_incidence))
    # A jamb's bearing is known to about a column; along a wall seen obliquely that moves its
    # foot by distance * bearing error / cos(incidence).
    distance = max(math.hypot(*(a - view.camera_xy)), math.hypot(*(b - view.camera_xy)))
    along_error = (
        distance * options.bearing_error_px * view.azimuth_step_rad / max(cos_incidence, 1e-3)
    )
    if incidence > options.max_incidence_deg:
        return Rejection.INCIDENCE, f'wall seen at {incidence:.0f} deg incidence'
    if along_error > options.max_along_error_m:
        return Rejection.ALONG_ERROR, f'position along the wall uncertain by {along_error:.2f} m'
    return None
