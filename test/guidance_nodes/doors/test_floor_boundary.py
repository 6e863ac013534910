# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The floor boundary of the vertical view.

The wall's distance from a rendered floor mask, and the boundary of hand-made floor views (holes
bridged, the horizon and max_distance_m respected).
"""
from __future__ import annotations

import math

from door_scenes import PLANE
from door_scenes import RIG
from guidance_nodes.doors.floor_boundary import floor_boundary
from guidance_nodes.doors.floor_boundary import nearest_foot_distance
from guidance_nodes.doors.options import BoundaryOptions
from guidance_nodes.doors.vertical_view import build_view
from guidance_nodes.doors.vertical_view import view_transform
from guidance_nodes.geometry.camera_models import fisheye_model
import numpy as np
import pytest


@pytest.fixture(scope='module')
def view():
    return build_view(fisheye_model(RIG.fisheye), view_transform(PLANE, RIG.T_fisheye_depth))


def test_floor_boundary_gives_the_wall_distance(doors_render, view):
    img, mask, _ = doors_render
    T = view.T_footprint_fisheye
    boundary = floor_boundary(view, view.sample(mask, nearest=True))
    col = int(round(float(view.col_of_azimuth(math.atan2(-0.3 - T[1, 3], 3.0 - T[0, 3])))))
    expected = math.hypot(3.0 - T[0, 3], -0.3 - T[1, 3])
    assert boundary.distance_m[col] == pytest.approx(expected, rel=0.03)


def _floor_below(view, row: int) -> np.ndarray:
    floor = np.zeros((view.spec.height_px, view.spec.width_px), np.uint8)
    floor[row:] = 255
    return floor


def test_the_boundary_is_the_top_of_the_lowest_floor_run(view):
    col = view.spec.width_px // 2
    floor = _floor_below(view, 400)
    boundary = floor_boundary(view, floor)
    assert boundary.row[col] == 400
    depression = -float(view.elevation_of_row(400))
    assert boundary.distance_m[col] == pytest.approx(view.camera_height_m / math.tan(depression))
    assert np.allclose(boundary.foot_xy[col], view.camera_xy + boundary.distance_m[col]
                       * view.column_rays[col])
    floor[405:410] = 0                                         # a hole (a marker on the floor)
    assert floor_boundary(view, floor).row[col] == 400         # bridged
    assert floor_boundary(view, floor, options=BoundaryOptions(close_px=1)).row[col] == 410


def test_no_boundary_near_the_horizon_or_too_far(view):
    col = view.spec.width_px // 2
    horizon = int(round(float(view.row_of_elevation(0.0))))
    # < 1 deg down
    assert np.isnan(floor_boundary(view, _floor_below(view, horizon + 2)).distance_m[col])
    far_row = int(round(float(view.row_of_elevation(-math.atan2(view.camera_height_m, 12.0)))))
    # 12 m > 10 m
    assert np.isnan(floor_boundary(view, _floor_below(view, far_row)).distance_m[col])
    near = floor_boundary(view, _floor_below(view, far_row),
                          options=BoundaryOptions(max_distance_m=15.0))
    assert near.distance_m[col] == pytest.approx(12.0, rel=0.05)


def test_nearest_foot_distance_is_the_minimum_within_the_window(view):
    boundary = floor_boundary(view, _floor_below(view, 400))
    distance = boundary.distance_m.copy()
    distance[100] = 1.0
    near = nearest_foot_distance(type(boundary)(row=boundary.row, distance_m=distance,
                                                foot_xy=boundary.foot_xy), 4)
    assert near[96] == near[104] == 1.0 and near[95] > 1.0 and near[105] > 1.0
