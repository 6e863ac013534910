# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
preview.png of a case.

The fisheye with the true floor tinted and the true doors outlined, beside the depth image
colourised (no return = black), with the true sectors written on it.
"""
from __future__ import annotations

import cv2
from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.geometry.floor_frame import invert_transform
from guidance_nodes.geometry.floor_frame import transform_points
from guidance_nodes.rig import Rig
from guidance_nodes.sim.generate import DepthSample
from guidance_nodes.sim.generate import FisheyeSample
import numpy as np

SECTOR_NAMES = ('R', 'FR', 'F', 'FL', 'L')


def _door_outline(sample: FisheyeSample, rig: Rig, door_truth) -> list[np.ndarray]:
    """
    Return the opening's rectangle as polylines in the fisheye.

    Its straight edges are sampled densely.
    """
    d = door_truth.door
    T_fisheye_footprint = invert_transform(sample.T_world_fisheye) @ sample.T_world_footprint
    half_w = 0.5 * d.width_m
    corners = np.array([[0, -half_w, 0], [0, half_w, 0], [0, half_w, d.height_m],
                        [0, -half_w, d.height_m]])
    pts_door = np.concatenate([np.linspace(corners[i], corners[(i + 1) % 4],
                                           40) for i in range(4)])
    pts = transform_points(T_fisheye_footprint @ door_truth.T_footprint_door, pts_door)
    uv, ok = fisheye_model(rig.fisheye).project(pts)
    runs, current = [], []
    for p, good in zip(uv, ok):
        if good:
            current.append(p)
        elif current:
            runs.append(np.array(current))
            current = []
    if current:
        runs.append(np.array(current))
    return runs


def fisheye_panel(sample: FisheyeSample, rig: Rig) -> np.ndarray:
    img = sample.bgr.astype(np.float32)
    floor = sample.floor_mask > 0
    img[floor] = 0.55 * img[floor] + 0.45 * np.array([40, 220, 40], np.float32)
    img = img.astype(np.uint8)
    edges = cv2.morphologyEx(sample.floor_mask, cv2.MORPH_GRADIENT, np.ones((3, 3), np.uint8))
    img[edges > 0] = (0, 255, 0)
    for dt in sample.doors:
        colour = (0, 0, 255) if dt.door.state == 'closed' else (0, 165, 255)
        for run in _door_outline(sample, rig, dt):
            cv2.polylines(img, [np.rint(run).astype(np.int32)], False, colour, 4, cv2.LINE_AA)
    return img


def depth_panel(depth: DepthSample, rig: Rig) -> np.ndarray:
    units = depth.depth_units.astype(np.float32) * rig.depth.depth_scale
    scaled = np.clip((units - rig.depth.min_range) / (rig.depth.max_range - rig.depth.min_range)
                     * 255, 0, 255)
    colour = cv2.applyColorMap(scaled.astype(np.uint8), cv2.COLORMAP_TURBO)
    colour[depth.depth_units == 0] = 0
    return colour


def make_preview(case_name: str, fish: FisheyeSample, depth: DepthSample, rig: Rig) -> np.ndarray:
    """One picture 480 px high: fisheye (left, its own aspect) and depth (right), labelled."""
    h, w = fish.bgr.shape[:2]
    left = cv2.resize(fisheye_panel(fish, rig), (int(round(480 * w / h)), 480),
                      interpolation=cv2.INTER_AREA)
    right = cv2.resize(depth_panel(depth, rig), (640, 480), interpolation=cv2.INTER_AREA)
    out = np.concatenate([left, right], axis=1)
    sectors = ' '.join(f'{n} {v:.1f}' for n, v in zip(SECTOR_NAMES, fish.sectors_m))
    doors = ', '.join(f'{d.door.state} {d.door.width_m:.2f}m' for d in fish.doors) or 'none'
    lines = [case_name, f'true sectors (m): {sectors}', f'doors in view: {doors}',
             f'depth valid {100 * (depth.depth_units > 0).mean():.0f}%']
    for i, text in enumerate(lines):
        y = 20 + 20 * i
        (w, h), _base = cv2.getTextSize(text, cv2.FONT_HERSHEY_SIMPLEX, 0.5, 1)
        cv2.rectangle(out, (4, y - h - 4), (12 + w, y + 5), (0, 0, 0), -1)
        cv2.putText(out, text, (8, y), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (255, 255, 255), 1,
                    cv2.LINE_AA)
    return out
