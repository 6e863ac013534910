# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Two-line door hypotheses: pairs of vertical lines whose feet lie on one straight wall.

Two lines a door's width apart on the floor (0.6 to 1.9 m) may be the jambs of a door (over
1.4 m, a double door's, with the line of its leaves meeting between them). Their
feet are where their bearings meet the wall line fitted to the floor boundary beside the jambs
(and between them for a closed door); wall_check.py then says whether the pair stands in that
wall. Every pair is kept with the check's verdict (on_wall, or the rejection and why).
"""
from __future__ import annotations

from dataclasses import dataclass
from dataclasses import replace
import math

from guidance_nodes.doors.floor_boundary import FloorBoundary
from guidance_nodes.doors.lines import VerticalLine
from guidance_nodes.doors.options import HypothesisOptions
from guidance_nodes.doors.vertical_view import VerticalView
from guidance_nodes.doors.wall_check import check_view_of_wall
from guidance_nodes.doors.wall_check import check_wall
from guidance_nodes.doors.wall_check import column_bounds
from guidance_nodes.doors.wall_check import occluding
from guidance_nodes.doors.wall_check import Rejection
from guidance_nodes.doors.wall_check import wall_normal
import numpy as np

# a pair's hypotheses on two wall lines are two when their centres are this far apart
DISTINCT_FEET_M = 0.15


@dataclass(frozen=True)
class DoorHypothesis:
    """A pair of jambs on one wall; positions in user_footprint of the view's plane (z = 0)."""

    first: VerticalLine          # the jamb with the larger azimuth (left in the view)
    second: VerticalLine
    foot_a_xy: np.ndarray        # (2,) foot of the first jamb
    foot_b_xy: np.ndarray
    width_m: float
    normal_xy: np.ndarray        # (2,) unit, in the floor, pointing away from the camera
    rejection: Rejection | None  # the wall check that refused it (None: on the wall)
    reason: str                  # why, in words ('' when on the wall)
    variant: str = 'inner'       # which feet: 'inner' (between the jambs) or 'outer' (beside them)

    @property
    def on_wall(self) -> bool:
        return self.rejection is None

    @property
    def centre_xy(self) -> np.ndarray:
        return (self.foot_a_xy + self.foot_b_xy) / 2

    @property
    def along_xy(self) -> np.ndarray:
        return (self.foot_b_xy - self.foot_a_xy) / self.width_m

    @property
    def yaw_rad(self) -> float:
        return math.atan2(self.normal_xy[1], self.normal_xy[0])


def two_line_hypotheses(view: VerticalView, boundary: FloorBoundary, lines: list[VerticalLine], *,
                        options: HypothesisOptions = HypothesisOptions(),
                        walls: tuple = ()) -> list[DoorHypothesis]:
    """
    Every pair of lines a door's width apart (per foot variant), with the wall check's verdict.

    The jambs' feet are where their bearings meet the wall line fitted to the floor boundary
    (between the jambs, or beside them for an open door): at oblique views this is far more
    accurate than each jamb's own boundary distance. Where straight walls were fitted along the
    boundary (wall_foot.WallLine, `walls`), one covering both jambs is preferred to the local fit:
    its support is longer, and near a corner the local fit turns towards the other wall.
    """
    result = []
    camera = view.camera_xy
    near = [line for line in lines if line.distance_m <= options.max_distance_m]
    rays = {id(line): (math.cos(line.azimuth_rad), math.sin(line.azimuth_rad)) for line in near}
    low, high = (
        options.guess_slack[0] * options.width_min_m, options.guess_slack[1] * options.width_max_m,
    )
    for i, first in enumerate(near):
        for second in near[i + 1:]:
            left, right = (first,
                           second) if first.azimuth_rad > second.azimuth_rad else (second, first)
            (cl, sl), (cr, sr) = rays[id(left)], rays[id(right)]
            for variant, d_left, d_right in _variants(left, right, options.wall_tolerance_m):
                guess_width = math.hypot(d_right * cr - d_left * cl, d_right * sr - d_left * sl)
                if not low <= guess_width <= high:
                    continue
                guess_a, guess_b = left.foot_xy(camera, d_left), right.foot_xy(camera, d_right)
                result += [_double_door_check(view, h, near, options)
                           for h in _fitted(view, boundary, left, right, guess_a, guess_b,
                                            variant, options, walls)]
    return result


def _double_door_check(view: VerticalView, hypothesis: DoorHypothesis,
                       lines: list[VerticalLine], o: HypothesisOptions) -> DoorHypothesis:
    """
    Refuse an on-wall pair wider than a single door without a line where two leaves meet.

    A double door (door6: 1.6 and 1.8 m) shows the vertical line of its meeting stiles between
    its jambs, leaving each leaf at least leaf_min_m; a door-coloured wall patch or a wardrobe
    front 1.6 m wide (indoor9) is one plain region between its edges.
    """
    if not hypothesis.on_wall or hypothesis.width_m <= o.single_width_max_m:
        return hypothesis
    low = min(hypothesis.first.azimuth_rad, hypothesis.second.azimuth_rad)
    high = max(hypothesis.first.azimuth_rad, hypothesis.second.azimuth_rad)
    for line in lines:
        if not low < line.azimuth_rad < high:
            continue
        foot = ray_hit(view.camera_xy, line.azimuth_rad, hypothesis.foot_a_xy,
                       hypothesis.along_xy)
        leaf = float((foot - hypothesis.foot_a_xy) @ hypothesis.along_xy) if foot is not None \
            else -1.0
        if o.leaf_min_m <= leaf <= hypothesis.width_m - o.leaf_min_m:
            return hypothesis
    return replace(hypothesis, rejection=Rejection.NO_MEETING_STILES,
                   reason=f'{hypothesis.width_m:.2f} m wide and no line where two leaves meet')


def _variants(left: VerticalLine, right: VerticalLine,
              tolerance_m: float) -> list[tuple[str, float, float]]:
    """
    Foot distances to start from.

    'inner' (the boundary between the jambs: a closed or recessed door) and 'outer' (beside them:
    the wall of an open door) when they differ.
    """
    inner = (left.distance_right_m, right.distance_left_m)
    outer = (left.distance_left_m, right.distance_right_m)
    out = [('inner',) + inner] if all(map(math.isfinite, inner)) else []
    if all(map(math.isfinite, outer)) and not (
            out and abs(outer[0] - inner[0]) <= tolerance_m and abs(outer[1]
                                                                    - inner[1]) <= tolerance_m):
        out.append(('outer',) + outer)
    return out


def fit_wall(points: np.ndarray, point: np.ndarray, direction: np.ndarray, tolerance_m: float,
             *, iterations: int = 2, min_points: int = 5, min_share: float = 0.5
             ) -> tuple[np.ndarray, np.ndarray] | None:
    """
    Fit a line (point, unit direction) to the floor points near a first guess.

    By total least squares; None when fewer than min_points, or less than min_share of them, are
    near it.
    """
    for _ in range(iterations):
        rel = points - point
        offset = np.abs(rel[:, 0] * direction[1] - rel[:, 1] * direction[0])
        near = points[offset <= tolerance_m]
        if len(near) < min_points or len(near) < min_share * len(points):
            return None
        point = near.sum(axis=0) / len(near)
        centred = near - point
        (sxx, sxy), (_syx, syy) = centred.T @ centred
        angle = 0.5 * math.atan2(2 * sxy, sxx - syy)     # the 2x2 scatter's main axis: the line
        main = np.array([math.cos(angle), math.sin(angle)])
        direction = main if main @ direction >= 0 else -main
    return point, direction


def _parallel(a: np.ndarray, b: np.ndarray, max_deg: float) -> bool:
    """Whether two unit directions are within max_deg of parallel (either sense)."""
    return abs(float(a[0] * b[1] - a[1] * b[0])) <= math.sin(math.radians(max_deg))


def ray_hit(origin: np.ndarray, azimuth: float, point: np.ndarray,
            direction: np.ndarray) -> np.ndarray | None:
    """
    Return where the horizontal ray from origin at azimuth meets the line point + s direction.

    None: never.
    """
    c, s = math.cos(azimuth), math.sin(azimuth)
    den = c * direction[1] - s * direction[0]
    d = ((point[0] - origin[0]) * direction[1] - (point[1] - origin[1])
         * direction[0]) / den if den else math.nan
    if not d > 0:
        return None
    return origin + d * np.array([c, s])


def _wall_columns(view: VerticalView, left: VerticalLine, right: VerticalLine, a: np.ndarray,
                  b: np.ndarray, variant: str, options: HypothesisOptions) -> np.ndarray:
    """
    Columns whose floor boundary is the wall to fit.

    Beside the jambs, and between them for 'inner' pairs (a closed door's bottom is in the wall
    line; an open door's floor is not). The margins make the line long enough that a noisy boundary
    does not turn it.
    """
    along = (b - a) / max(math.hypot(*(b - a)), 1e-6)
    clear = options.jamb_clearance_px
    left_lo, left_hi = column_bounds(view, a - options.margin_m * along, a)
    right_lo, right_hi = column_bounds(view, b, b + options.margin_m * along)
    # beside the jambs, not on them
    parts = [np.arange(left_lo, min(left_hi, left.col - clear) + 1),
             np.arange(max(right_lo, right.col + clear), right_hi + 1)]
    if variant == 'inner':
        parts.append(np.arange(left.col + clear, right.col - clear + 1))
    return np.concatenate(parts)


def _fitted(view: VerticalView, boundary: FloorBoundary, left: VerticalLine, right: VerticalLine,
            guess_a: np.ndarray, guess_b: np.ndarray, variant: str,
            options: HypothesisOptions, walls: tuple = ()) -> list[DoorHypothesis]:
    """
    Return the pair's hypotheses on the fitted walls and on the wall line near its feet.

    The walls are the fitted ones covering both jambs, and the wall line is fitted near the first
    guess of its feet: each hypothesis on which it stands in the wall (feet apart by more than
    DISTINCT_FEET_M: an alcove's back wall behind the corridor's line is another door), else the
    first one refused; none when no line gives feet a door's width apart and near enough.
    """
    o = options
    cols = _wall_columns(view, left, right, guess_a, guess_b, variant, o)
    points = boundary.foot_xy[cols]
    points = points[np.isfinite(points[:, 0])]
    direction = (guess_b - guess_a) / math.hypot(*(guess_b - guess_a))
    local = fit_wall(points, guess_a, direction, o.fit_tolerance_scale * o.wall_tolerance_m,
                     iterations=o.fit_iterations, min_points=o.fit_min_points,
                     min_share=o.fit_min_share)
    covering = [(w.point_xy, w.direction_xy) for w in walls
                if w.first_col <= left.col - o.wall_cover_px and right.col
                + o.wall_cover_px <= w.last_col]
    if local is not None and covering and not any(_parallel(local[1], d, o.local_parallel_deg)
                                                  for _p, d in covering):
        # The wall fitted along the whole boundary says where this wall runs; a short line fitted
        # at the feet that crosses it (a corner, a reveal, the floor entering the opening) is no
        # wall.
        local = None
    refused, on_wall = [], []
    for line in covering + ([local] if local is not None else []):
        h = _on_line(view, boundary, left, right, line, variant, o)
        if h is None:
            continue
        if not h.on_wall:
            refused.append(h)
        elif all(np.hypot(*(h.centre_xy - k.centre_xy)) > DISTINCT_FEET_M for k in on_wall):
            on_wall.append(h)
    return on_wall or refused[:1]


def _on_line(view: VerticalView, boundary: FloorBoundary, left: VerticalLine, right: VerticalLine,
             wall: tuple[np.ndarray, np.ndarray], variant: str,
             o: HypothesisOptions) -> DoorHypothesis | None:
    """
    Return the pair with its feet on the wall line, and the wall check's verdict.

    Its feet are where its bearings meet the wall line (None: no feet a door's width apart within
    max_distance_m).
    """
    a = ray_hit(view.camera_xy, left.azimuth_rad, *wall)
    b = ray_hit(view.camera_xy, right.azimuth_rad, *wall)
    if a is None or b is None:
        return None
    width = math.hypot(*(b - a))
    if not o.width_min_m <= width <= o.width_max_m:
        return None
    if max(math.hypot(*(a - view.camera_xy)), math.hypot(*(b
                                                           - view.camera_xy))) > o.max_distance_m:
        return None
    normal = wall_normal(view, a, b)
    refused = check_view_of_wall(view, a, b, normal, o) or check_wall(view, boundary, a, b,
                                                                      variant=variant,
                                                                      options=o)
    if refused is None:
        window = o.jamb_clearance_px + np.arange(o.jamb_window_px)
        side = occluding(view, boundary, left.col - window, *wall, o) and 'left' \
            or occluding(view, boundary, right.col + window, *wall, o) and 'right'
        if side:
            refused = (
                Rejection.OCCLUDING_JAMB,
                f'{side} jamb is the edge of something in front of the wall',)
    rejection, reason = refused or (None, '')
    return DoorHypothesis(first=left, second=right, foot_a_xy=a, foot_b_xy=b, width_m=width,
                          normal_xy=normal,
                          rejection=rejection, reason=reason, variant=variant)
