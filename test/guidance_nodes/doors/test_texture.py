# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""The wall texture's colour conversion and block colours, and the texture of a rendered door."""
from __future__ import annotations

import cv2
from door_scenes import PLANE
from door_scenes import RIG
from guidance_nodes.doors.detector import DoorDetector
from guidance_nodes.doors.texture import bgr_to_lab
from guidance_nodes.doors.texture import block_colour
from guidance_nodes.doors.texture import wall_texture
from guidance_nodes.doors.texture import WallTexture
import numpy as np
import pytest


def test_bgr_to_lab_is_opencvs_float_conversion():
    rng = np.random.default_rng(0)
    bgr = rng.integers(0, 256, (64, 64, 3), dtype=np.uint8)
    # black, white, near black, red
    bgr[0, :4] = [(0, 0, 0), (255, 255, 255), (1, 2, 3), (0, 0, 255)]
    expected = cv2.cvtColor(bgr.astype(np.float32) / 255.0, cv2.COLOR_BGR2Lab)
    assert np.abs(bgr_to_lab(bgr) - expected).max() < 0.35


def test_a_block_needs_enough_seen_pixels():
    lab = np.zeros((10, 10, 3), np.float32)
    lab[:, :, 0] = np.arange(10)[None, :]
    seen = np.ones((10, 10), bool)
    texture = WallTexture(lab=lab, seen=seen, z_m=np.arange(10.0), s_m=np.arange(10.0),
                          floor_lab=lab[:2])
    rows, cols = np.ones(10, bool), np.arange(10) < 4
    assert block_colour(texture, rows, cols)[0] == pytest.approx(1.5)       # median of 0, 1, 2, 3
    assert block_colour(texture, np.arange(10) < 2, np.arange(10) < 4) is None   # 8 pixels
    hidden = WallTexture(lab=lab, seen=seen & (np.arange(10)[:, None] < 7), z_m=texture.z_m,
                         s_m=texture.s_m,
                         floor_lab=lab[:2])
    assert block_colour(hidden, rows, cols) is None                         # 70 % seen


def test_the_texture_of_a_rendered_door_shows_it(doors_render):
    """The closed door at x = 3 m: door colour between the jambs up to 2.05 m, wall above it."""
    img, mask, _ = doors_render
    result = DoorDetector().detect(img, mask, PLANE, RIG)
    h = next(h for h, v in zip(result.checked, result.verifications) if v.ok and v.kind == 'panel')
    texture = wall_texture(result.view, img, h)
    door = bgr_to_lab(np.array([[[50, 85, 140]]], np.uint8))[0, 0]
    middle = (texture.s_m > 0.2) & (texture.s_m < h.width_m - 0.2)
    low = (texture.z_m > 0.3) & (texture.z_m < 1.8)
    assert texture.seen[np.ix_(low, middle)].all()
    assert np.linalg.norm(np.median(texture.lab[np.ix_(low, middle)].reshape(-1, 3), axis=0)
                          - door) < 8
    assert texture.lab.shape[:2] == texture.seen.shape == (len(texture.z_m), len(texture.s_m))
