# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
What the depth camera tells stage 2.

The seed in the fisheye, obstacles and the floor under them.
"""
from __future__ import annotations

import cv2
from guidance_nodes.floor_expansion.depth_evidence import seed_mask
from guidance_nodes.floor_expansion.expander import FloorExpander
from guidance_nodes.floor_expansion.expansion_options import ExpansionOptions
from guidance_nodes.floor_expansion.working_grid import working_grid
from guidance_nodes.geometry.camera_models import depth_model
from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.options import with_values
import numpy as np
from rendered_room import precision_recall
from rendered_room import render
from rendered_room import room_scene
from rendered_room import stage1 as run_stage1


def test_seed_mask_marks_the_fisheye_pixels_of_the_depth_floor(rig, room):
    dm, fm = depth_model(rig.depth), fisheye_model(rig.fisheye)
    points = dm.backproject(room.depth_m)
    with np.errstate(invalid='ignore'):
        depth_floor = (
            np.abs(room.plane.signed_distance(points.reshape(-1, 3))).reshape(room.depth_m.shape)
            < 0.02)
    grid = working_grid(fm, 2)
    seeds = seed_mask(depth_floor, dm, room.plane, rig, fm, grid)
    # The forward way: every depth floor pixel's point projected into the fisheye.
    p = points[depth_floor]
    uv, ok = fm.project((rig.R @ p.T).T + rig.t)
    rc = np.floor((uv[ok][:, ::-1] + 0.5) / 2).astype(int)
    forward = np.zeros(grid.shape, bool)
    forward[np.clip(rc[:, 0], 0, grid.shape[0] - 1), np.clip(rc[:, 1], 0, grid.shape[1]
                                                             - 1)] = True
    truth = cv2.resize(room.truth.view(np.uint8), grid.shape[::-1],
                       interpolation=cv2.INTER_NEAREST).astype(bool)
    assert seeds.sum() > 500
    assert np.count_nonzero(seeds & forward) >= 0.95 * np.count_nonzero(forward)   # all of it ...
    # ... and floor only
    assert np.count_nonzero(seeds & truth) >= 0.98 * np.count_nonzero(seeds)
    assert not seed_mask(np.zeros_like(depth_floor), dm, room.plane, rig, fm, grid).any()


def test_floor_under_obstacles_is_removed(rig, expander):
    # The floor under a table is seen, of the floor's colour, but not walkable.
    scene = render(rig, room_scene(table=True))
    stage1 = run_stage1(rig, scene.depth_m)
    assert len(stage1.obstacle_points) > 500
    blind = expander.expand(scene.bgr, stage1.plane, stage1.floor_mask)
    seen = expander.expand(scene.bgr, stage1.plane, stage1.floor_mask,
                           obstacle_points=stage1.obstacle_points)
    under = scene.under_table
    assert np.count_nonzero(under) > 2000
    assert np.count_nonzero(blind.mask & under) > 0.8 * np.count_nonzero(under)
    # its edges may stay
    assert np.count_nonzero(seen.mask & under) < 0.08 * np.count_nonzero(under)
    precision, recall = precision_recall(seen.mask, scene.truth)
    assert precision > 0.98 and recall > 0.9, (precision, recall)


def test_a_band_of_floor_noise_just_over_the_obstacle_threshold_does_not_cut_the_floor(rig, room):
    # Far floor points lifted 6 cm by depth noise or a slightly tilted plane become 'obstacles' in
    # stage 1; a band of them across the room must not cut off the floor beyond it, while the
    # box (0.5 m tall) stays out.
    stage1 = run_stage1(rig, room.depth_m)
    up = (
        np.sign(np.median(stage1.plane.signed_distance(stage1.obstacle_points)))
        * stage1.plane.normal)
    floor = stage1.floor_points[np.isfinite(stage1.floor_points).all(axis=1)]
    ahead = floor[np.abs(np.linalg.norm(floor, axis=1) - 2.6) < 0.15]
    assert len(ahead) > 200
    band = ahead + 0.06 * up
    obstacles = np.concatenate([stage1.obstacle_points, band]).astype(np.float32)
    masks = {h: FloorExpander(rig, options=with_values(ExpansionOptions(),
                                                       {'not_floor.obstacle_min_height_m': h}))
             .expand(room.bgr, stage1.plane, stage1.floor_mask,
                     obstacle_points=obstacles).mask for h in (0.0, 0.07)}
    kept = {h: np.count_nonzero(m & room.truth) / np.count_nonzero(room.truth) for h,
            m in masks.items()}
    assert kept[0.07] >= 0.95 and kept[0.07] > kept[0.0] + 0.01, kept
    precision, _ = precision_recall(masks[0.07], room.truth)
    assert precision >= 0.98
