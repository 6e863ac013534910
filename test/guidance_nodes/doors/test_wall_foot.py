# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The wall's foot from the image.

The boundary carried up to the floor-wall junction on hand-made and rendered views, and straight
walls fitted along it across a gap.
"""
from __future__ import annotations

from dataclasses import replace
import math

from door_scenes import PLANE
from door_scenes import RIG
from floor_plans import plan_boundary
from floor_plans import plan_view
from floor_plans import wall
from guidance_nodes.doors.floor_boundary import boundary_at_rows
from guidance_nodes.doors.floor_boundary import floor_boundary
from guidance_nodes.doors.options import WallFootOptions
from guidance_nodes.doors.vertical_view import build_view
from guidance_nodes.doors.vertical_view import view_transform
from guidance_nodes.doors.wall_foot import fit_walls
from guidance_nodes.doors.wall_foot import refine_boundary
from guidance_nodes.doors.wall_foot import wall_distances
from guidance_nodes.doors.wall_foot import wall_foot
from guidance_nodes.geometry.camera_models import fisheye_model
import numpy as np
import pytest

FLOOR_BGR, WALL_BGR = (110, 125, 140), (200, 212, 222)
JUNCTION_ROW, MASK_ROW = 380, 410


@pytest.fixture(scope='module')
def view():
    return build_view(fisheye_model(RIG.fisheye), view_transform(PLANE, RIG.T_fisheye_depth))


def _scene(view, *, wall_bgr=WALL_BGR):
    """Make a view whose floor meets the wall at JUNCTION_ROW and a mask stopping at MASK_ROW."""
    h, w = view.spec.height_px, view.spec.width_px
    bgr = np.empty((h, w, 3), np.uint8)
    bgr[:] = wall_bgr
    bgr[JUNCTION_ROW:] = FLOOR_BGR
    bgr += np.random.default_rng(0).integers(0, 4, bgr.shape, dtype=np.uint8)   # a little noise
    mask = np.zeros((h, w), np.uint8)
    mask[MASK_ROW:] = 255
    return bgr, floor_boundary(view, mask)


def test_the_boundary_climbs_to_the_junction_the_image_shows(view):
    bgr, boundary = _scene(view)
    refined, moved = refine_boundary(view, bgr, boundary)
    col = view.spec.width_px // 2
    assert boundary.row[col] == MASK_ROW and refined.row[col] == JUNCTION_ROW and moved[col]
    assert refined.distance_m[col] > boundary.distance_m[col] + 0.25
    assert np.isfinite(refined.foot_xy[col]).all()


def test_short_interruptions_are_bridged_and_lone_columns_do_not_move(view):
    bgr, boundary = _scene(view)
    bgr[395:397] = (60, 60, 60)                 # a grout line two rows tall across the floor
    # a floor-coloured stripe up the wall in one column
    bgr[JUNCTION_ROW - 60:JUNCTION_ROW, 300] = FLOOR_BGR
    refined, moved = refine_boundary(view, bgr, boundary)
    assert refined.row[200] == JUNCTION_ROW                 # the grout line did not stop it
    # the lone column moved unlike its neighbours: unknown
    assert np.isnan(refined.row[300]) and not moved[300]
    coarse = refine_boundary(view, bgr, boundary, options=WallFootOptions(gap_rows=0))[0]
    # without bridging it stops at the grout
    assert coarse.row[200] == 397
    assert moved[200]


def test_a_wall_of_the_floor_colour_keeps_the_mask_boundary(view):
    bgr, boundary = _scene(view, wall_bgr=FLOOR_BGR)
    refined, moved = refine_boundary(view, bgr, boundary)
    assert not moved.any() and np.array_equal(refined.row, boundary.row, equal_nan=True)


def test_the_floor_colour_reach_is_the_junction_or_a_few_rows_beyond(view):
    """
    A junction seen: the reach is the foot.

    A wall of the floor's colour: reach_rows beyond the mask's boundary, or the climb's limit
    (max_gain_m) when that is nearer.
    """
    col = view.spec.width_px // 2
    refined = refine_boundary(view, *_scene(view))[0]
    assert refined.reach_m[col] == pytest.approx(refined.distance_m[col])
    bgr, boundary = _scene(view, wall_bgr=FLOOR_BGR)
    refined = refine_boundary(view, bgr, boundary)[0]
    rows_beyond = boundary_at_rows(view, boundary.row - WallFootOptions().reach_rows)
    assert refined.reach_m[col] == pytest.approx(rows_beyond.distance_m[col])
    assert refined.reach_m[col] > refined.distance_m[col] + 0.05
    seen = np.isfinite(refined.distance_m)
    assert np.all(refined.reach_m[seen] >= refined.distance_m[seen])
    wide = refine_boundary(view, bgr, boundary, options=WallFootOptions(reach_rows=200))[0]
    gain = WallFootOptions().max_gain_m
    assert wide.reach_m[col] == pytest.approx(boundary.distance_m[col] + gain, rel=0.05)


def test_disabled_it_is_the_mask_boundary(view):
    bgr, boundary = _scene(view)
    foot = wall_foot(view, bgr, boundary, options=WallFootOptions(enabled=False, fit_walls=False))
    assert foot.boundary is boundary and foot.walls == () and np.isnan(foot.wall_distance_m).all()


def test_a_wall_is_fitted_across_the_gap_a_box_leaves():
    plan = plan_view()
    box = ((2.4, 0.4), (2.4, -0.4))                     # a box's front 0.6 m before the wall
    boundary = plan_boundary(plan, [wall(3.0), box])
    walls = fit_walls(plan, boundary)
    assert walls, 'no wall'
    front = walls[0]
    assert abs(front.direction_xy[0]) < 0.01             # along y: the wall at x = 3
    col = int(round(float(plan.col_of_azimuth(0.0))))      # straight ahead: behind the box
    assert boundary.distance_m[col] == pytest.approx(2.4, abs=0.01)
    distance = wall_distances(plan, walls)
    assert distance[col] == pytest.approx(3.0, abs=0.02)
    side = int(round(float(plan.col_of_azimuth(math.atan2(-3.5, 3.0)))))
    assert distance[side] == pytest.approx(math.hypot(3.0, 3.5), rel=0.01)


def test_walls_end_where_their_support_ends():
    """
    A wall along y = 2 (left) and one at x = 3 ahead, meeting in a corner.

    Two walls, each covering only its own columns.
    """
    plan = plan_view()
    boundary = plan_boundary(plan, [((3.0, 2.0), (3.0, -4.0)), ((-1.0, 2.0), (3.0, 2.0))])
    walls = fit_walls(plan, boundary)
    assert len(walls) >= 2
    directions = sorted(abs(w.direction_xy[0]) for w in walls[:2])
    assert directions[0] < 0.02 and directions[1] > 0.98
    corner_col = float(plan.col_of_azimuth(math.atan2(2.0, 3.0)))
    ahead = [w for w in walls[:2] if abs(w.direction_xy[0]) < 0.02][0]
    assert ahead.first_col >= corner_col - 6


def test_the_image_circle_is_no_junction(view):
    """
    The image circle cuts the floor at row 395 in columns 100..299 (a camera tilted down).

    The floor's colour ends there because the view does, so those columns keep the mask's boundary.
    """
    bgr, boundary = _scene(view, wall_bgr=FLOOR_BGR)
    valid = view.valid.copy()
    valid[:395, 100:300] = False
    bgr[~valid] = 0                                    # the view's pixels outside the fisheye
    refined, moved = refine_boundary(replace(view, valid=valid, tables={}), bgr, boundary)
    assert not moved[100:300].any() and (refined.row[100:300] == MASK_ROW).all()


def test_a_wall_is_not_fitted_across_a_gap_longer_than_bridge_m():
    """
    The wall at x = 3 has a 3 m opening in its middle (nothing behind it in the plan).

    Two walls, neither covering the opening's columns.
    """
    plan = plan_view()
    boundary = plan_boundary(plan, [((3.0, -4.0), (3.0, -1.5)), ((3.0, 1.5), (3.0, 4.0))])
    walls = fit_walls(plan, boundary)
    assert len(walls) == 2 and all(abs(w.direction_xy[0]) < 0.01 for w in walls)
    ahead = int(round(float(plan.col_of_azimuth(0.0))))
    assert not any(w.first_col <= ahead <= w.last_col for w in walls)
    assert np.isnan(wall_distances(plan, walls)[ahead])


def test_short_stretches_make_no_wall():
    """
    Short stretches on one line make no wall.

    Three 0.45 m stubs on one line 6 m away, 2.55 m apart (46 boundary columns on the line in all,
    each stretch fewer than min_wall_columns): no wall.
    """
    plan = plan_view()
    boundary = plan_boundary(plan, [((6.0, y0), (6.0, y0 + 0.45)) for y0 in (-3.2, -0.2, 2.8)])
    assert np.isfinite(boundary.distance_m).sum() >= WallFootOptions().min_wall_columns
    assert fit_walls(plan, boundary) == ()
