# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The overlay picture.

Floor, horizon, sectors, doors and command where they belong; its size and decoding.
"""
from __future__ import annotations

import math

import cv2
from guidance_nodes import paths
from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.geometry.floor_frame import footprint_transform
from guidance_nodes.geometry.floor_frame import transform_points
from guidance_nodes.overlay import decode_reduction
from guidance_nodes.overlay import DOOR_BGR
from guidance_nodes.overlay import HORIZON_BGR
from guidance_nodes.overlay import horizon_mask
from guidance_nodes.overlay import OverlayOptions
from guidance_nodes.overlay import picture_bgr
from guidance_nodes.overlay import picture_size
from guidance_nodes.overlay import render_overlay
from guidance_nodes.rig import load_rig
from msg_adapters import array_to_image
from msg_adapters import bgr_to_compressed
from msg_adapters import make_header
from msg_adapters import MessageError
import numpy as np
import pytest

RIG = load_rig(paths.default_rig_file())
MODEL = fisheye_model(RIG.fisheye)
PITCH = math.radians(45)
PLANE = FloorPlane(np.array([0.0, -math.cos(PITCH), -math.sin(PITCH)]), 1.3)
T_FISHEYE_FOOTPRINT = RIG.T_fisheye_depth @ footprint_transform(PLANE)


def pixel_of(x: float, y: float, z: float = 0.0) -> tuple[int, int]:
    uv, valid = MODEL.project(transform_points(T_FISHEYE_FOOTPRINT, np.array([[x, y, z]])))
    assert valid[0]
    return int(round(uv[0, 0])), int(round(uv[0, 1]))


def scene() -> tuple[np.ndarray, np.ndarray]:
    """Render a grey room: floor (darker) in the lower part of the image, and its mask."""
    image = np.full((MODEL.height, MODEL.width, 3), (150, 160, 170), np.uint8)
    mask = np.zeros((MODEL.height, MODEL.width), np.uint8)
    u0, v0 = pixel_of(4.0, 0.0)
    mask[v0:, :] = 255
    image[mask > 0] = (80, 80, 80)
    return image, mask


def test_horizon_is_where_rays_are_parallel_to_the_floor():
    n_fisheye = RIG.T_fisheye_depth[:3, :3] @ PLANE.normal
    horizon = horizon_mask(MODEL, n_fisheye)
    rays, _valid = MODEL.pixel_rays()
    assert horizon.sum() > 500
    assert np.abs(rays[horizon] @ n_fisheye).max() < 0.01
    # With the axis 45 deg down, the horizon straight ahead is 45 deg above the image centre.
    col = horizon[:, int(MODEL.width // 2)]
    assert abs(np.flatnonzero(col).mean() - (479.5 - 330 * math.radians(45))) < 2


def test_overlay_draws_every_layer_and_leaves_the_input_alone(tmp_path):
    image, mask = scene()
    before = image.copy()
    door = np.eye(4)
    door[:3, 3] = (6.0, 0.0, 0.0)
    sectors = [1.5, 4.0, 12.0, 2.5, 0.8]        # Right .. Left
    out = render_overlay(image, MODEL, RIG.T_fisheye_depth, floor_mask=mask, plane=PLANE,
                         sector_distances_m=sectors, doors=[(door, 0.9, 2.0)], command='Front 15')
    cv2.imwrite(str(tmp_path / 'overlay_test.png'), out)
    np.testing.assert_array_equal(image, before)
    assert out.shape == image.shape and out.dtype == np.uint8
    # Floor tinted green: a floor pixel away from the drawings has more green than the input.
    u, v = 40, MODEL.height - 20
    assert int(out[v, u, 1]) - int(out[v, u, 2]) > int(image[v, u, 1]) - int(image[v, u, 2]) + 20
    assert (np.all(out == HORIZON_BGR, axis=-1)).sum() > 500
    # The door's opening edge, 1 m up its left jamb, is drawn in the door colour (within a few
    # pixels).
    du, dv = pixel_of(6.0, 0.45, 1.0)
    patch = out[dv - 3:dv + 4, du - 3:du + 4]
    assert np.any(np.all(patch == DOOR_BGR, axis=-1))
    # The Front wedge reaches 12 m: its tint is on the floor 8 m ahead; the Left wedge (0.8 m) does
    # not reach 3 m out. Against the same picture with no sector reaching anywhere (floor tint,
    # door alike).
    no_wedges = render_overlay(image, MODEL, RIG.T_fisheye_depth, floor_mask=mask, plane=PLANE,
                               sector_distances_m=[0.0] * 5, doors=[(door, 0.9, 2.0)],
                               command='Front 15')
    fu, fv = pixel_of(8.0, 0.0)
    lu, lv = pixel_of(0.0, 3.0)
    assert mask[lv, lu]                                   # 3 m left is on the (tinted) floor
    assert not np.array_equal(out[fv, fu], no_wedges[fv, fu])
    assert np.array_equal(out[lv, lu], no_wedges[lv, lu])


def test_overlay_without_a_plane_still_shows_the_image_and_command():
    image, mask = scene()
    out = render_overlay(image, MODEL, RIG.T_fisheye_depth, floor_mask=mask, plane=None,
                         sector_distances_m=[0, 0, 0, 0, 0], command='Stop, Front 1')
    assert out.shape == image.shape
    assert not np.array_equal(out[:80], image[:80])          # the command banner
    assert not np.any(np.all(out == HORIZON_BGR, axis=-1))   # no horizon without a plane


def test_a_half_size_picture_has_every_layer_where_the_full_size_one_has_it(tmp_path):
    image, mask = scene()
    door = np.eye(4)
    door[:3, 3] = (6.0, 0.0, 0.0)
    sectors = [1.5, 4.0, 12.0, 2.5, 0.8]
    half = cv2.resize(image, (MODEL.width // 2, MODEL.height // 2), interpolation=cv2.INTER_AREA)
    # full-size mask
    out = render_overlay(half, MODEL, RIG.T_fisheye_depth, floor_mask=mask, plane=PLANE,
                         sector_distances_m=sectors, doors=[(door, 0.9, 2.0)], command='Front 15')
    cv2.imwrite(str(tmp_path / 'overlay_test_half.png'), out)
    assert out.shape == half.shape and out.dtype == np.uint8
    u, v = 20, MODEL.height // 2 - 10                                   # floor tint
    assert int(out[v, u, 1]) - int(out[v, u, 2]) > int(half[v, u, 1]) - int(half[v, u, 2]) + 20
    assert (np.all(out == HORIZON_BGR, axis=-1)).sum() > 250
    # the door's jamb, at half the pixels
    du, dv = pixel_of(6.0, 0.45, 1.0)
    du, dv = int(round((du + 0.5) / 2 - 0.5)), int(round((dv + 0.5) / 2 - 0.5))
    # (anti-aliased: near the colour)
    patch = out[dv - 2:dv + 3, du - 2:du + 3].astype(int)
    assert np.any(np.abs(patch - DOOR_BGR).max(axis=-1) <= 60)
    assert not np.any(np.abs(half[dv - 2:dv + 3, du - 2:du + 3].astype(int)
                             - DOOR_BGR).max(axis=-1) <= 60)
    # horizon on the horizon pixels
    n_fisheye = RIG.T_fisheye_depth[:3, :3] @ PLANE.normal
    rows, cols = np.nonzero(np.all(out == HORIZON_BGR, axis=-1))
    full = horizon_mask(MODEL, n_fisheye)
    near = cv2.dilate(full.astype(np.uint8), np.ones((7, 7), np.uint8))
    assert near[np.clip(2 * rows, 0, MODEL.height - 1), np.clip(2 * cols, 0, MODEL.width
                                                                - 1)].mean() > 0.95


def door_columns(picture: np.ndarray) -> int:
    """Count the picture's columns with a pixel of the door's colour."""
    return int(np.all(picture == DOOR_BGR, axis=-1).any(axis=0).sum())


def door_picture(*doors, options: OverlayOptions = OverlayOptions()) -> np.ndarray:
    """Draw only doors (no mask, no sectors) on a grey picture."""
    image = np.full((MODEL.height, MODEL.width, 3), (150, 160, 170), np.uint8)
    return render_overlay(image, MODEL, RIG.T_fisheye_depth, plane=PLANE, doors=doors,
                          options=options)


def test_a_double_door_is_drawn_twice_as_wide_as_a_single_one(tmp_path):
    pose = np.eye(4)
    pose[:3, 3] = (4.0, 0.0, 0.0)
    single, double = door_picture((pose, 0.9, 2.0)), door_picture((pose, 1.8, 2.0))
    cv2.imwrite(str(tmp_path / 'doors_0.9_1.8.png'), np.vstack([single, double]))
    ratio = door_columns(double) / door_columns(single)
    assert door_columns(single) > 40 and 1.8 < ratio < 2.2, ratio
    # the jambs where the marker says: 0.9 m either side of the centre, 1 m up
    for y in (-0.9, 0.9):
        du, dv = pixel_of(4.0, y, 1.0)
        assert np.all(double[dv - 3:dv + 4, du - 3:du + 4] == DOOR_BGR, axis=-1).any()
    # a taller door's lintel is higher in the picture (a smaller row straight ahead)
    tall = door_picture((pose, 0.9, 2.4))
    column = pixel_of(4.0, 0.3, 2.0)[0]    # on the lintel, beside the label

    def top_row(picture):
        return np.flatnonzero(np.all(picture[:, column] == DOOR_BGR, axis=-1)).min()

    assert top_row(tall) < top_row(single) - 5


@pytest.mark.parametrize('width_m, height_m', [(None, None), (float('nan'), 0.0),
                                               (-1.0, float('inf'))])
def test_a_door_without_a_usable_size_is_drawn_at_the_options_size(width_m, height_m):
    pose = np.eye(4)
    pose[:3, 3] = (4.0, 0.5, 0.0)
    options = OverlayOptions(door_width_m=1.2, door_height_m=2.2)
    np.testing.assert_array_equal(door_picture((pose, width_m, height_m), options=options),
                                  door_picture((pose, 1.2, 2.2), options=options))


def _fisheye(width: int = 1280, height: int = 960) -> np.ndarray:
    """Make a picture with structure at every scale (gradients and a bright disc)."""
    v, u = np.mgrid[0:height, 0:width]
    image = np.stack([u * 255 // width, v * 255 // height, (u + v) % 256],
                     axis=-1).astype(np.uint8)
    cv2.circle(image, (width // 3, height // 2), height // 5, (255, 255, 255), -1)
    return image


def test_picture_size_and_decode_reduction_follow_the_scale():
    assert picture_size(1280, 960, 0.5) == (640, 480)
    assert picture_size(1280, 960, 1.0) == (1280, 960)
    assert decode_reduction(1280, 960, (640, 480)) == 2
    assert decode_reduction(1280, 960, (1280, 960)) == 1
    assert decode_reduction(1280, 960, (320, 240)) == 4
    # never decoded below the picture's size
    assert decode_reduction(1280, 960, (500, 375)) == 2


@pytest.mark.parametrize('scale', [0.5, 0.4, 1.0])
def test_compressed_and_raw_images_come_at_the_picture_size(scale):
    image = _fisheye()
    header = make_header(5, 'fisheye_optical_frame')
    size = picture_size(1280, 960, scale)
    expected = cv2.resize(image, size, interpolation=cv2.INTER_AREA)
    for msg in (bgr_to_compressed(image, header, quality=95),
                array_to_image(image, 'bgr8', header)):
        out = picture_bgr(msg, size, decode_reduction(1280, 960, size))
        assert (out.shape[1], out.shape[0]) == size and out.dtype == np.uint8
        assert np.abs(out.astype(int) - expected).mean() < 4      # the same picture, JPEG or not


def test_undecodable_data_is_a_message_error():
    msg = bgr_to_compressed(_fisheye(64, 48), make_header(5, 'f'))
    msg.data = b'not a jpeg'
    with pytest.raises(MessageError):
        picture_bgr(msg, (32, 24), 2)
