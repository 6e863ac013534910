# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""The floor plane and the user_footprint frame."""
from __future__ import annotations

from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.geometry.floor_frame import footprint_transform
from guidance_nodes.geometry.floor_frame import invert_transform
from guidance_nodes.geometry.floor_frame import plane_from_footprint
from guidance_nodes.geometry.floor_frame import transform_points
import numpy as np
import pytest


def _pitched_plane(pitch_deg: float, height_m: float) -> FloorPlane:
    """Floor seen by a camera pitched down by pitch_deg at height_m (optical frame, y down)."""
    p = np.radians(pitch_deg)
    up = np.array([0.0, -np.cos(p), -np.sin(p)])   # world up seen from the pitched camera
    return FloorPlane(normal=up, offset=height_m)


def test_from_coefficients_orients_the_camera_above():
    plane = FloorPlane.from_coefficients(0.0, 2.0, 0.0, -2.6)   # y = 1.3 m, camera above
    np.testing.assert_allclose(plane.normal, [0, -1, 0])
    assert plane.height_m == pytest.approx(1.3)
    with pytest.raises(ValueError):
        FloorPlane.from_coefficients(0, 0, 0, 1)


def test_footprint_axes_and_origin():
    plane = _pitched_plane(45, 1.3)
    T = footprint_transform(plane)
    R = T[:3, :3]
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
    assert np.linalg.det(R) == pytest.approx(1.0)
    camera_in_footprint = transform_points(invert_transform(T), np.zeros((1, 3)))[0]
    np.testing.assert_allclose(camera_in_footprint, [0, 0, 1.3], atol=1e-12)
    # A point on the floor ahead of the optical axis has x > 0, y = 0, z = 0.
    axis_hit = np.array([[0.0, 0.0, 1.3 / np.sin(np.radians(45))]])
    foot = transform_points(invert_transform(T), axis_hit)[0]
    np.testing.assert_allclose(foot, [1.3, 0, 0], atol=1e-9)
    # The camera's right (+x optical) is the footprint's -y (y points left).
    right = transform_points(invert_transform(T), axis_hit + [[1.0, 0, 0]])[0]
    assert right[1] == pytest.approx(-1.0)


def test_plane_round_trips_through_the_transform():
    plane = _pitched_plane(38, 1.42)
    back = plane_from_footprint(footprint_transform(plane))
    np.testing.assert_allclose(back.normal, plane.normal, atol=1e-12)
    assert back.offset == pytest.approx(plane.offset)


def test_transformed_plane_keeps_points_on_it():
    plane = _pitched_plane(45, 1.3)
    T = np.eye(4)
    T[:3, 3] = [0.0, -0.06, 0.0]
    on_floor = transform_points(footprint_transform(plane), np.array([[2.0, 1.0, 0.0],
                                                                      [5.0, -3.0, 0.0]]))
    moved = plane.transformed(T)
    np.testing.assert_allclose(moved.signed_distance(transform_points(T, on_floor)), 0, atol=1e-12)
    # frame b sits 6 cm along +y (down the image) of the depth camera: lower by 0.06 cos(45 deg)
    assert moved.height_m == pytest.approx(1.3 - 0.06 * np.cos(np.radians(45)))
