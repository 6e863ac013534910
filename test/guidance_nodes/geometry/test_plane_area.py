# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""The one footprint formula: pinhole mask, any model's mask, strided points, a working grid."""
from __future__ import annotations

import math

from guidance_nodes.floor_expansion.working_grid import ray_plane_cosines
from guidance_nodes.floor_expansion.working_grid import working_grid
from guidance_nodes.floor_plane import MountPrior
from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.geometry.camera_models import PinholeModel
from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.geometry.plane_area import area_on_plane_m2
from guidance_nodes.geometry.plane_area import model_floor_area_m2
from guidance_nodes.geometry.plane_area import pinhole_floor_area_m2
from guidance_nodes.geometry.plane_area import points_floor_area_m2
from guidance_nodes.paths import default_rig_file
from guidance_nodes.rig import load_rig
import numpy as np
import pytest

XTION = PinholeModel(width=640, height=480, fx=570.3, fy=570.3, cx=319.5, cy=239.5)


def _view_polygon_area(plane: FloorPlane) -> float:
    """
    Return the area of the floor quadrilateral the whole depth image sees.

    Its corner rays cast onto the plane.
    """
    corners = np.array([[-0.5, -0.5], [639.5, -0.5], [639.5, 479.5], [-0.5, 479.5]])
    rays = np.stack([(corners[:, 0] - 319.5) / 570.3, (corners[:, 1] - 239.5) / 570.3, np.ones(4)],
                    axis=1)
    pts = rays * (-plane.offset / (rays @ plane.normal))[:, None]
    return float(np.linalg.norm(sum(np.cross(pts[i], pts[(i + 1) % 4]) for i in range(4))) / 2)


def test_a1_of_the_whole_depth_image_is_the_floor_quadrilateral_it_sees():
    plane = FloorPlane(normal=MountPrior(pitch_deg=45).up_vector(), offset=1.3)
    polygon = _view_polygon_area(plane)
    assert pinhole_floor_area_m2(np.ones((480, 640), bool), XTION,
                                 plane) == pytest.approx(polygon, rel=1e-3)
    assert pinhole_floor_area_m2(np.zeros((480, 640), bool), XTION, plane) == 0.0


def test_strided_points_on_the_plane_cover_the_same_area():
    plane = FloorPlane(normal=MountPrior(pitch_deg=45).up_vector(), offset=1.3)
    v, u = np.mgrid[0:480:4, 0:640:4]
    rays = np.stack([(u.ravel() + 1.5 - 319.5) / 570.3, (v.ravel() + 1.5 - 239.5) / 570.3,
                     np.ones(u.size)], axis=1)
    points = rays * (-plane.offset / (rays @ plane.normal))[:, None]
    assert points_floor_area_m2(points, XTION, plane,
                                4) == pytest.approx(_view_polygon_area(plane), rel=1e-2)


def test_a_disc_seen_from_straight_above_by_the_fisheye_pixel_by_pixel_and_on_the_working_grid():
    model = fisheye_model(load_rig(default_rig_file()).fisheye)
    plane = FloorPlane(normal=np.array([0.0, 0.0, -1.0]), offset=1.3)
    rays, valid = model.pixel_rays()
    with np.errstate(invalid='ignore'):
        ground_radius = 1.3 * np.hypot(rays[..., 0], rays[..., 1]) / rays[..., 2]
    disc = valid & (rays[..., 2] > 0) & (ground_radius <= 3.0)
    assert model_floor_area_m2(disc, model, plane) == pytest.approx(math.pi * 9.0, rel=0.01)
    grid = working_grid(model, 2)
    with np.errstate(invalid='ignore'):
        small_radius = 1.3 * np.hypot(grid.rays[0], grid.rays[1]) / grid.rays[2]
    small = grid.valid & (grid.rays[2] > 0) & (small_radius <= 3.0)
    cos_n = ray_plane_cosines(grid, plane)
    assert area_on_plane_m2(cos_n[small], grid.omega[small], 1.3,
                            max_range_m=20.0) == pytest.approx(
        math.pi * 9.0, rel=0.02)


def test_rays_beyond_the_range_limit_or_above_the_horizon_count_nothing():
    cos_n = np.array([-1.0, -0.01, 0.5, 0.0])
    # 1.3 m / 0.01 = 130 m away: beyond 20 m; the last two miss the floor.
    assert area_on_plane_m2(cos_n, np.full(4, 1e-4), 1.3,
                            max_range_m=20.0) == pytest.approx(1.69e-4)
