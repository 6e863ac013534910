# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
One-line door hypotheses (the paper's): a single jamb and a region to one side of it.

A door seen obliquely, half hidden by a person or a chair, cut by the image border, or with one
jamb against a room's corner shows one jamb line only. Each line gives two hypotheses, the door
to its left and to its right in the view. The jamb's foot is where its bearing meets the wall
(a wall fitted along the boundary covering it, else a line fitted to the boundary beside it);
the door then runs along that wall from the foot, away from the side where the wall continues.

The wall check, from the floor boundary: on the outer side the boundary runs along the wall line
(or the wall turns into a corner there, within corner_gap_m of the jamb); on the door's side, near
the jamb, nothing stands in front of the wall line (the bottom of a closed door is on it, the
floor of an open one behind it); the jamb is no edge of something standing before the wall.
Verification (one_line_verify.py) then measures the region along the wall.
"""
from __future__ import annotations

from dataclasses import dataclass
import math

from guidance_nodes.doors.floor_boundary import FloorBoundary
from guidance_nodes.doors.hypotheses import DoorHypothesis
from guidance_nodes.doors.hypotheses import fit_wall
from guidance_nodes.doors.hypotheses import ray_hit
from guidance_nodes.doors.lines import VerticalLine
from guidance_nodes.doors.options import HypothesisOptions
from guidance_nodes.doors.options import OneLineOptions
from guidance_nodes.doors.vertical_view import VerticalView
from guidance_nodes.doors.wall_check import boundary_offsets
from guidance_nodes.doors.wall_check import check_view_of_wall
from guidance_nodes.doors.wall_check import column_range
from guidance_nodes.doors.wall_check import Margin
from guidance_nodes.doors.wall_check import margin_verdict
from guidance_nodes.doors.wall_check import occluding
from guidance_nodes.doors.wall_check import Rejection
from guidance_nodes.doors.wall_check import share
from guidance_nodes.doors.wall_check import wall_normal
import numpy as np

LEFT, RIGHT = 'left', 'right'
MIN_CORNER_DEG = 30.0      # a wall beside that turns by at least this is a corner


@dataclass(frozen=True)
class OneLineHypothesis:
    """A jamb on a wall and the side its door lies on; positions in user_footprint of the view."""

    line: VerticalLine
    side: str                    # LEFT or RIGHT: where the door lies from the jamb in the view
    foot_xy: np.ndarray          # the jamb's foot on the wall line
    along_xy: np.ndarray         # unit, along the wall from the jamb into the door
    normal_xy: np.ndarray        # unit, through the wall away from the camera
    rejection: Rejection | None  # the wall check that refused it (None: on the wall)
    reason: str
    corner: bool = False         # the wall beside the jamb turns into a corner

    @property
    def on_wall(self) -> bool:
        return self.rejection is None

    def pair(self, reach_m: float) -> DoorHypothesis:
        """
        Return the wall from the jamb to reach_m into the door as a Two-line hypothesis.

        It is shaped for wall_texture: s = 0 at the jamb, growing into the door.
        """
        return DoorHypothesis(first=self.line, second=self.line, foot_a_xy=self.foot_xy,
                              foot_b_xy=self.foot_xy + reach_m * self.along_xy, width_m=reach_m,
                              normal_xy=self.normal_xy, rejection=self.rejection,
                              reason=self.reason,
                              variant='one_line')


def one_line_hypotheses(view: VerticalView, boundary: FloorBoundary, lines: list[VerticalLine], *,
                        walls: tuple = (), options: HypothesisOptions = HypothesisOptions(),
                        one_line: OneLineOptions = OneLineOptions()) -> list[OneLineHypothesis]:
    """Both sides of every line within max_distance_m, with the wall check's verdict."""
    out = []
    for line in lines:
        if not line.distance_m <= options.max_distance_m:
            continue
        for side in (LEFT, RIGHT):
            hypothesis = _hypothesis(view, boundary, line, side, walls, options, one_line)
            if hypothesis is not None:
                out.append(hypothesis)
    return out


def _outer_columns(view: VerticalView, line: VerticalLine, side: str, distance_m: float,
                   options: HypothesisOptions) -> np.ndarray:
    """
    Return the columns beside the jamb away from its door.

    A margin's worth at the given distance.
    """
    n = int(math.ceil(options.margin_m / max(distance_m * view.azimuth_step_rad, 1e-6)))
    clear = options.jamb_clearance_px
    cols = np.arange(line.col + clear + 1, line.col + clear + 1 + n) if side == LEFT \
        else np.arange(line.col - clear - n, line.col - clear)
    return cols[(cols >= 0) & (cols < view.spec.width_px)]


def _wall_lines(view: VerticalView, boundary: FloorBoundary, line: VerticalLine, side: str,
                walls: tuple,
                options: HypothesisOptions) -> list[tuple[np.ndarray, np.ndarray]]:
    """
    Wall lines the jamb may stand on.

    Fitted walls covering it and the door's side beyond it (the outer side may be a corner), then a
    line fitted to the boundary on its outer side.
    """
    cover = options.wall_cover_px
    lo, hi = (line.col - cover, line.col) if side == LEFT else (line.col, line.col + cover)
    out = [(w.point_xy, w.direction_xy) for w in walls if w.first_col <= lo and hi <= w.last_col]
    outer = line.distance_right_m if side == LEFT else line.distance_left_m
    if math.isfinite(outer):
        points = boundary.foot_xy[_outer_columns(view, line, side, outer, options)]
        points = points[np.isfinite(points[:, 0])]
        if len(points) >= options.fit_min_points:
            span = points[-1] - points[0]
            if np.hypot(*span) > 1e-6:
                local = fit_wall(points, points.mean(axis=0), span / np.hypot(*span),
                                 options.fit_tolerance_scale * options.wall_tolerance_m,
                                 iterations=options.fit_iterations,
                                 min_points=options.fit_min_points,
                                 min_share=options.fit_min_share)
                if local is not None:
                    out.append(local)
    return out


def _hypothesis(view: VerticalView, boundary: FloorBoundary, line: VerticalLine, side: str,
                walls: tuple,
                options: HypothesisOptions, one_line: OneLineOptions) -> OneLineHypothesis | None:
    """
    Return the jamb's hypothesis on the first wall line on which it stands in the wall.

    Else the first one tried, refused; None when no wall line meets its bearing.
    """
    first = None
    for point, direction in _wall_lines(view, boundary, line, side, walls, options):
        foot = ray_hit(view.camera_xy, line.azimuth_rad, point, direction)
        if foot is None or math.hypot(*(foot - view.camera_xy)) > options.max_distance_m:
            continue
        along = _into_door(view, foot, direction, side)
        normal = wall_normal(view, foot, foot + along)
        rejection, reason, corner = _check(view, boundary, line, side, foot, along, normal, walls,
                                           options, one_line)
        h = OneLineHypothesis(line=line, side=side, foot_xy=foot, along_xy=along, normal_xy=normal,
                              rejection=rejection, reason=reason, corner=corner)
        if h.on_wall:
            return h
        first = first or h
    return first


def _into_door(view: VerticalView, foot: np.ndarray, direction: np.ndarray,
               side: str) -> np.ndarray:
    """
    Return the wall's direction from the foot towards the door's side in the view.

    The left side is towards larger azimuth.
    """
    rel = foot - view.camera_xy
    # moving along it raises azimuth
    turns_left = float(rel[0] * direction[1] - rel[1] * direction[0]) > 0
    return np.asarray(direction, float) * (1.0 if turns_left == (side == LEFT) else -1.0)


def _check(view: VerticalView, boundary: FloorBoundary, line: VerticalLine, side: str,
           foot: np.ndarray,
           along: np.ndarray, normal: np.ndarray, walls: tuple, options: HypothesisOptions,
           one_line: OneLineOptions) -> tuple[Rejection | None, str, bool]:
    """
    Run the one-line wall check.

    It gives (rejection or None, why, whether the wall beside is a corner).
    """
    o = options
    refused = check_view_of_wall(view, foot, foot + one_line.assumed_width_m * along, normal, o)
    if refused:
        return refused + (False,)
    outer = column_range(view, foot - o.margin_m * along, foot - o.margin_gap_m * along)
    delta, tol = boundary_offsets(view, boundary, outer, foot, along, o)
    verdict = margin_verdict(delta, tol, (boundary.foot_xy[outer] - foot) @ -along, o)
    corner = verdict is not Margin.WALL and _is_corner(view, foot, along, outer, walls, one_line)
    if verdict is not Margin.WALL and not corner:
        return Rejection.NO_WALL_BESIDE, f'no wall beside the jamb ({verdict.value})', False
    inside = column_range(view, foot + one_line.inset_m * along, foot + one_line.check_m * along)
    delta, tol = boundary_offsets(view, boundary, inside, foot, along, o)
    seen = np.isfinite(delta)
    if len(inside) < 2 or share(seen) < o.min_inside_seen:
        return (
            Rejection.INSIDE_UNSEEN, 'floor boundary beside the jamb, in the door, not seen',
            corner,)
    in_front = share(delta[seen] < -tol[seen])
    if in_front > o.max_inside_in_front:
        return (
            Rejection.IN_FRONT, f'something in front of the wall beside the jamb ({in_front:.0%})',
            corner,)
    window = o.jamb_clearance_px + np.arange(o.jamb_window_px)
    cols = line.col + window if side == LEFT else line.col - window
    if not corner and occluding(view, boundary, cols, foot, along, o):
        return (
            Rejection.OCCLUDING_JAMB, 'the jamb is the edge of something in front of the wall',
            corner,)
    return None, '', corner


def _is_corner(view: VerticalView, foot: np.ndarray, along: np.ndarray, outer: np.ndarray,
               walls: tuple,
               one_line: OneLineOptions) -> bool:
    """
    Tell whether the jamb stands against a room's corner.

    That is, whether another fitted wall covers the outer side and meets this wall within
    corner_gap_m of the foot, turned by at least MIN_CORNER_DEG.
    """
    if len(outer) == 0:
        return False
    mid = int(outer[len(outer) // 2])
    for w in walls:
        if not w.first_col <= mid <= w.last_col:
            continue
        if abs(float(w.direction_xy @ along)) > math.cos(math.radians(MIN_CORNER_DEG)):
            continue
        meet = ray_hit(foot, math.atan2(-along[1], -along[0]), w.point_xy, w.direction_xy)
        if meet is not None and math.hypot(*(meet - foot)) <= one_line.corner_gap_m:
            return True
    return False


__all__ = ['LEFT', 'OneLineHypothesis', 'RIGHT', 'one_line_hypotheses']
