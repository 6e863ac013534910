"""Two-line door hypotheses: pairs of vertical lines whose feet lie on one straight wall.

Two lines 0.6 to 1.4 m apart on the floor may be the jambs of a door. The floor boundary then
tells whether they stand in a wall: beside the pair (the margins) the boundary must continue
along the line through the two feet, and between them it must run along that line (a closed
door) or behind it (floor seen through an open door), never in front of it (something standing
before the wall). A wardrobe or cupboard stands out of the wall, so beside it the boundary steps
back to the wall behind: rejected. A margin in front of the line (a pillar or cabinet beside it,
an open leaf standing in the room) is no evidence either way, but one margin must be on the
wall line. A jamb whose outside is nearer than the wall is the edge of something standing in
front of the wall (it hides part of it): rejected, as are pairs whose position along an
obliquely seen wall is uncertain by more than max_along_error_m.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from guidance_nodes.door_lines import FloorBoundary, VerticalLine, VerticalView, small_median


@dataclass(frozen=True)
class HypothesisOptions:
    width_min_m: float = 0.6
    width_max_m: float = 1.4
    margin_m: float = 0.3               # wall checked beside each jamb
    wall_tolerance_m: float = 0.06      # boundary within this of the wall line is "on the wall"
    wall_tolerance_rows: float = 2.5    # plus this many view rows' worth of distance (far walls)
    min_margin_on_wall: float = 0.7     # share of a seen margin's columns on the wall line
    min_margin_behind: float = 0.3      # ... behind it: the pair stands out of the wall (wardrobe)
    min_margin_front: float = 0.8       # ... on or in front of it: a recess, a pillar, an open leaf
    min_margin_seen: float = 0.5        # a margin counts as seen when this share has a boundary
    max_inside_in_front: float = 0.1    # share of the columns between the jambs in front of the wall
    min_inside_seen: float = 0.6
    min_inside_on_wall: float = 0.8     # 'inner' pairs: share of the boundary between them on the line
    max_distance_m: float = 6.0         # jambs further than this are not paired
    max_incidence_deg: float = 75.0     # the wall seen too obliquely gives unreliable widths
    bearing_error_px: float = 1.0       # how well a jamb's column is known (sub-column bearings)
    jamb_window_px: int = 4             # columns just outside a jamb checked for an occluder
    max_along_error_m: float = 0.1      # pairs placed less precisely than this are not doors
    guess_slack: tuple[float, float] = (0.66, 1.6)   # pairs whose first guess of the width is outside
    #   guess_slack x (width_min_m, width_max_m) are not fitted (the fit moves it by less than that)


@dataclass(frozen=True)
class DoorHypothesis:
    """A pair of jambs on one wall; positions in user_footprint of the view's plane (z = 0)."""

    first: VerticalLine          # the jamb with the larger azimuth (left in the view)
    second: VerticalLine
    foot_a_xy: np.ndarray        # (2,) foot of the first jamb
    foot_b_xy: np.ndarray
    width_m: float
    normal_xy: np.ndarray        # (2,) unit, in the floor, pointing away from the camera
    on_wall: bool
    reason: str                  # why on_wall is False ('' when it is True)
    variant: str = 'inner'       # which feet: 'inner' (between the jambs) or 'outer' (beside them)

    @property
    def centre_xy(self) -> np.ndarray:
        return (self.foot_a_xy + self.foot_b_xy) / 2

    @property
    def along_xy(self) -> np.ndarray:
        return (self.foot_b_xy - self.foot_a_xy) / self.width_m

    @property
    def yaw_rad(self) -> float:
        return math.atan2(self.normal_xy[1], self.normal_xy[0])


def _rays_line_distance(origin: np.ndarray, rays: np.ndarray, point: np.ndarray,
                        direction: np.ndarray) -> np.ndarray:
    """Distance along horizontal unit rays (N, 2) from origin to the line point + s direction."""
    # origin + d ray = point + s direction  ->  d = cross(point - origin, direction) / cross(ray, direction)
    dx, dy = float(direction[0]), float(direction[1])
    num = (float(point[0]) - float(origin[0])) * dy - (float(point[1]) - float(origin[1])) * dx
    den = rays[:, 0] * dy - rays[:, 1] * dx
    with np.errstate(divide='ignore', invalid='ignore'):
        d = num / den
    return np.where(d > 0, d, np.nan)


def _column_range(view: VerticalView, p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """View columns between the bearings of floor points p and q (inclusive)."""
    lo, hi = _column_bounds(view, p, q)
    return np.arange(lo, hi + 1)


def _column_bounds(view: VerticalView, p: np.ndarray, q: np.ndarray) -> tuple[int, int]:
    """First and last view column between the bearings of floor points p and q (hi < lo: none)."""
    c = view.camera_xy
    azimuth_max, step = math.radians(view.spec.azimuth_max_deg), view.azimuth_step_rad
    cols = ((azimuth_max - math.atan2(p[1] - c[1], p[0] - c[0])) / step,
            (azimuth_max - math.atan2(q[1] - c[1], q[0] - c[0])) / step)
    lo, hi = int(math.ceil(min(cols))), int(math.floor(max(cols)))
    return max(lo, 0), min(hi, view.spec.width_px - 1)


def _offsets(view: VerticalView, boundary: FloorBoundary, cols: np.ndarray, point: np.ndarray,
             direction: np.ndarray, options: HypothesisOptions) -> tuple[np.ndarray, np.ndarray]:
    """Signed boundary offsets behind the wall line (m) and their tolerances, for the given columns."""
    expected = _rays_line_distance(view.camera_xy, view.column_rays[cols], point, direction)
    delta = boundary.distance_m[cols] - expected
    per_row = expected ** 2 / max(view.camera_height_m, 0.1) * view.elevation_step_rad
    tolerance = options.wall_tolerance_m + options.wall_tolerance_rows * per_row
    return delta, tolerance


def _share(flags: np.ndarray) -> float:
    """Share of True in a boolean array (NaN when empty, as ndarray.mean)."""
    return np.count_nonzero(flags) / flags.size if flags.size else float('nan')


def margin_verdict(delta: np.ndarray, tolerance: np.ndarray, along_m: np.ndarray,
                   options: HypothesisOptions) -> str:
    """'wall', 'front' (a pillar or an open leaf before it), 'behind' (the pair protrudes),
    'unseen' or 'mixed' for one margin: boundary offsets behind the wall line (m), their
    tolerances and the boundary points' positions along the line (m from the jamb, outwards)."""
    seen = np.isfinite(delta)
    if len(delta) < 2 or _share(seen) < options.min_margin_seen:
        return 'unseen'
    d, tol, s = delta[seen], tolerance[seen], along_m[seen]
    on = np.abs(d) <= tol
    # The wall must continue along the margin: points bunched at the jamb are a corner seen edge-on.
    spread = float(np.ptp(s[on])) if on.any() else 0.0
    if _share(on) >= options.min_margin_on_wall and spread >= 0.5 * (options.margin_m - 0.05):
        return 'wall'
    if _share(d > tol) >= options.min_margin_behind:
        return 'behind'
    if _share(d <= tol) >= options.min_margin_front and not on.all():
        return 'front'
    return 'mixed'


def check_wall(view: VerticalView, boundary: FloorBoundary, foot_a: np.ndarray, foot_b: np.ndarray,
               *, variant: str = 'inner', options: HypothesisOptions = HypothesisOptions()) -> str:
    """'' when the floor boundary says the two feet are jambs in one wall, else the reason."""
    width = math.hypot(*(foot_b - foot_a))
    along = (foot_b - foot_a) / width
    margins = ((foot_a - options.margin_m * along, foot_a - 0.05 * along),
               (foot_b + 0.05 * along, foot_b + options.margin_m * along))
    verdicts = []
    for side, (p, q) in zip(('left', 'right'), margins):
        cols = _column_range(view, p, q)
        delta, tol = _offsets(view, boundary, cols, foot_a, along, options)
        jamb = foot_a if side == 'left' else foot_b
        outwards = -along if side == 'left' else along
        verdict = margin_verdict(delta, tol, (boundary.foot_xy[cols] - jamb) @ outwards, options)
        if verdict in ('behind', 'mixed'):
            return f'{side} margin {"behind" if verdict == "behind" else "off"} the wall line (protrudes)'
        verdicts.append(verdict)
    if 'wall' not in verdicts:   # (two margins in front: a recess's reveal looks like that too)
        return 'no wall seen beside the jambs'
    inside = _column_range(view, foot_a + 0.1 * width * along, foot_b - 0.1 * width * along)
    if len(inside) < 2:
        return 'too narrow in the view'
    delta, tol = _offsets(view, boundary, inside, foot_a, along, options)
    seen = np.isfinite(delta)
    if _share(seen) < options.min_inside_seen:
        return 'floor boundary between the jambs not seen'
    in_front = _share(delta[seen] < -tol[seen])
    if in_front > options.max_inside_in_front:
        return f'something in front of the wall between the jambs ({in_front:.0%})'
    on_line = _share(np.abs(delta[seen]) <= tol[seen])
    if variant == 'inner' and on_line < options.min_inside_on_wall:
        # The line was fitted to this stretch: a closed door's bottom is straight (a corner is not).
        return f'floor boundary between the jambs is not straight ({on_line:.0%} on the line)'
    return ''


def _variants(left: VerticalLine, right: VerticalLine, tolerance_m: float) -> list[tuple[str, float, float]]:
    """Foot distances to start from: 'inner' (the boundary between the jambs: a closed or
    recessed door) and 'outer' (beside them: the wall of an open door) when they differ."""
    inner = (left.distance_right_m, right.distance_left_m)
    outer = (left.distance_left_m, right.distance_right_m)
    out = [('inner',) + inner] if all(map(math.isfinite, inner)) else []
    if all(map(math.isfinite, outer)) and not (
            out and abs(outer[0] - inner[0]) <= tolerance_m and abs(outer[1] - inner[1]) <= tolerance_m):
        out.append(('outer',) + outer)
    return out


def fit_wall(points: np.ndarray, point: np.ndarray, direction: np.ndarray, tolerance_m: float,
             *, iterations: int = 2, min_points: int = 5) -> tuple[np.ndarray, np.ndarray] | None:
    """Line (point, unit direction) through the floor points near a first guess (total least squares)."""
    for _ in range(iterations):
        rel = points - point
        offset = np.abs(rel[:, 0] * direction[1] - rel[:, 1] * direction[0])
        near = points[offset <= tolerance_m]
        if len(near) < min_points or len(near) < 0.5 * len(points):
            return None
        point = near.sum(axis=0) / len(near)
        centred = near - point
        (sxx, sxy), (_syx, syy) = centred.T @ centred
        angle = 0.5 * math.atan2(2 * sxy, sxx - syy)     # the 2x2 scatter's main axis: the line
        main = np.array([math.cos(angle), math.sin(angle)])
        direction = main if main @ direction >= 0 else -main
    return point, direction


def _ray_hit(origin: np.ndarray, azimuth: float, point: np.ndarray, direction: np.ndarray) -> np.ndarray | None:
    c, s = math.cos(azimuth), math.sin(azimuth)
    den = c * direction[1] - s * direction[0]
    d = ((point[0] - origin[0]) * direction[1] - (point[1] - origin[1]) * direction[0]) / den if den else math.nan
    if not d > 0:
        return None
    return origin + d * np.array([c, s])


def _wall_columns(view: VerticalView, left: VerticalLine, right: VerticalLine, a: np.ndarray,
                  b: np.ndarray, variant: str, margin_m: float) -> np.ndarray:
    """Columns whose floor boundary is the wall to fit: beside the jambs, and between them for
    'inner' pairs (a closed door's bottom is in the wall line; an open door's floor is not).
    The margins make the line long enough that a noisy boundary does not turn it."""
    along = (b - a) / max(math.hypot(*(b - a)), 1e-6)
    left_lo, left_hi = _column_bounds(view, a - margin_m * along, a)
    right_lo, right_hi = _column_bounds(view, b, b + margin_m * along)
    parts = [np.arange(left_lo, min(left_hi, left.col - 2) + 1),      # beside the jambs, not on them
             np.arange(max(right_lo, right.col + 2), right_hi + 1)]
    if variant == 'inner':
        parts.append(np.arange(left.col + 2, right.col - 1))
    return np.concatenate(parts)


def two_line_hypotheses(view: VerticalView, boundary: FloorBoundary, lines: list[VerticalLine], *,
                        options: HypothesisOptions = HypothesisOptions()) -> list[DoorHypothesis]:
    """Every pair of lines a door's width apart (per foot variant), with the wall check's verdict.

    The jambs' feet are where their bearings meet the wall line fitted to the floor boundary
    (between the jambs, or beside them for an open door): at oblique views this is far more
    accurate than each jamb's own boundary distance.
    """
    result = []
    camera = view.camera_xy
    near = [line for line in lines if line.distance_m <= options.max_distance_m]
    rays = {id(line): (math.cos(line.azimuth_rad), math.sin(line.azimuth_rad)) for line in near}
    low, high = options.guess_slack[0] * options.width_min_m, options.guess_slack[1] * options.width_max_m
    for i, first in enumerate(near):
        for second in near[i + 1:]:
            left, right = (first, second) if first.azimuth_rad > second.azimuth_rad else (second, first)
            (cl, sl), (cr, sr) = rays[id(left)], rays[id(right)]
            for variant, d_left, d_right in _variants(left, right, options.wall_tolerance_m):
                guess_width = math.hypot(d_right * cr - d_left * cl, d_right * sr - d_left * sl)
                if not low <= guess_width <= high:
                    continue
                guess_a, guess_b = left.foot_xy(camera, d_left), right.foot_xy(camera, d_right)
                hypothesis = _fitted(view, boundary, left, right, guess_a, guess_b, variant, options)
                if hypothesis is not None:
                    result.append(hypothesis)
    return result


def _fitted(view: VerticalView, boundary: FloorBoundary, left: VerticalLine, right: VerticalLine,
            guess_a: np.ndarray, guess_b: np.ndarray, variant: str,
            options: HypothesisOptions) -> DoorHypothesis | None:
    cols = _wall_columns(view, left, right, guess_a, guess_b, variant, options.margin_m)
    points = boundary.foot_xy[cols]
    points = points[np.isfinite(points[:, 0])]
    direction = (guess_b - guess_a) / math.hypot(*(guess_b - guess_a))
    wall = fit_wall(points, guess_a, direction, 2 * options.wall_tolerance_m)
    if wall is None:
        return None
    a = _ray_hit(view.camera_xy, left.azimuth_rad, *wall)
    b = _ray_hit(view.camera_xy, right.azimuth_rad, *wall)
    if a is None or b is None:
        return None
    width = math.hypot(*(b - a))
    if not options.width_min_m <= width <= options.width_max_m:
        return None
    if max(math.hypot(*(a - view.camera_xy)), math.hypot(*(b - view.camera_xy))) > options.max_distance_m:
        return None
    hypothesis = _hypothesis(view, boundary, left, right, a, b, width, variant, options)
    window = 2 + np.arange(options.jamb_window_px)
    occluding = _occluding(view, boundary, left.col - window, *wall, options) and 'left' \
        or _occluding(view, boundary, right.col + window, *wall, options) and 'right'
    if occluding and hypothesis.on_wall:
        return replace(hypothesis, on_wall=False,
                       reason=f'{occluding} jamb is the edge of something in front of the wall')
    return hypothesis


def _occluding(view: VerticalView, boundary: FloorBoundary, cols: np.ndarray, point: np.ndarray,
               direction: np.ndarray, options: HypothesisOptions) -> bool:
    """Is the floor just outside a jamb in front of the wall line? Then the line is the edge
    of an object standing before the wall (a cabinet hiding part of it), not a jamb in it."""
    cols = cols[(cols >= 0) & (cols < view.spec.width_px)]
    delta, tolerance = _offsets(view, boundary, cols, point, direction, options)
    seen = np.isfinite(delta)
    return bool(seen.sum() >= 2 and small_median(delta[seen] + tolerance[seen]) < 0)


def _hypothesis(view: VerticalView, boundary: FloorBoundary, left: VerticalLine, right: VerticalLine,
                a: np.ndarray, b: np.ndarray, width: float, variant: str,
                options: HypothesisOptions) -> DoorHypothesis:
    along = (b - a) / width
    normal = np.array([-along[1], along[0]])
    centre = (a + b) / 2
    view_dir = (centre - view.camera_xy) / max(math.hypot(*(centre - view.camera_xy)), 1e-9)
    if normal @ view_dir < 0:   # through the door: away from the wearer
        normal = -normal
    cos_incidence = min(1.0, abs(float(normal @ view_dir)))
    incidence = math.degrees(math.acos(cos_incidence))
    # A jamb's bearing is known to about a column; along a wall seen obliquely that moves its
    # foot by distance * bearing error / cos(incidence).
    distance = max(math.hypot(*(a - view.camera_xy)), math.hypot(*(b - view.camera_xy)))
    along_error = distance * options.bearing_error_px * view.azimuth_step_rad / max(cos_incidence, 1e-3)
    if incidence > options.max_incidence_deg:
        reason = f'wall seen at {incidence:.0f} deg incidence'
    elif along_error > options.max_along_error_m:
        reason = f'position along the wall uncertain by {along_error:.2f} m'
    else:
        reason = check_wall(view, boundary, a, b, variant=variant, options=options)
    return DoorHypothesis(first=left, second=right, foot_a_xy=a, foot_b_xy=b, width_m=width,
                          normal_xy=normal, on_wall=not reason, reason=reason, variant=variant)
