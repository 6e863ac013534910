# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The superpixel flood.

Minimax steps over the adjacency graph, and the floor followed to the image circle.
"""
from __future__ import annotations

import math

from guidance_nodes.floor_expansion.expander import FloorExpander
from guidance_nodes.floor_expansion.expansion_options import ExpansionOptions
from guidance_nodes.floor_expansion.expansion_options import FloodOptions
from guidance_nodes.floor_expansion.superpixel_flood import minimax_steps
from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.options import with_values
import numpy as np
from rendered_room import precision_recall
from rendered_room import Rect
from rendered_room import render
from rendered_room import room_scene
from rendered_room import stage1 as run_stage1


def _chain(steps: list[float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """CSR adjacency of a chain 0 - 1 - ... - n with these steps between neighbours."""
    n = len(steps) + 1
    pairs = [(i, i + 1, s) for i, s in enumerate(steps)]
    edges = sorted([(a, b, s) for a, b, s in pairs] + [(b, a, s) for a, b, s in pairs])
    src = np.array([e[0] for e in edges])
    return (np.searchsorted(src, np.arange(n + 1)), np.array([e[1] for e in edges]),
            np.array([e[2] for e in edges], float))


def test_minimax_steps_are_the_largest_step_on_the_best_way_and_stop_at_a_large_one():
    starts, neighbours, steps = _chain([0.2, 0.9, 0.3, 2.0, 0.1])
    markers = np.array([True, False, False, False, False, False])
    every = np.ones(6, bool)
    best = minimax_steps(starts, neighbours, steps, markers, every, max_step=1.0)
    np.testing.assert_allclose(best[:4], [0.0, 0.2, 0.9, 0.9])
    assert np.all(np.isinf(best[4:]))                       # the 2.0 step is no gradual change
    assert minimax_steps(starts, neighbours, steps, markers, every)[5] == 2.0
    closed = every.copy()
    closed[2] = False                                       # a superpixel it may not enter
    assert np.all(np.isinf(minimax_steps(starts, neighbours, steps, markers, closed)[2:]))


def test_the_other_side_wins_where_its_largest_step_is_smaller():
    # floor 0 -0.3- 1 -0.6- 2 -0.2- 3 (wall marker): 2 is reached by the wall with 0.2, by the
    # floor with 0.6.
    starts, neighbours, steps = _chain([0.3, 0.6, 0.2])
    every = np.ones(4, bool)
    floor = minimax_steps(starts, neighbours, steps, np.array([1, 0, 0, 0], bool), every, 1.0)
    other = minimax_steps(starts, neighbours, steps, np.array([0, 0, 0, 1], bool), every)
    assert list(floor < other) == [True, True, False, False]


def _wide_room() -> list[Rect]:
    """
    Build a grey floor 16 m wide under lighter walls, and the wearer (room_scene's).

    The floor fills the periphery.
    """
    big = 50.0
    wearer = room_scene()[4:10]
    return [Rect(2, 0.0, (-big, -8.0, 0), (10, 8.0, 0), (150, 152, 155), floor=True),
            Rect(1, 8.0, (-big, 8.0, 0), (10, 8.0, 3), (205, 205, 200)),
            Rect(1, -8.0, (-big, -8.0, 0), (10, -8.0, 3), (200, 205, 205)),
            Rect(0, 10.0, (10, -8.0, 0), (10, 8.0, 3), (190, 200, 195))] + wearer


def _vignetted(bgr: np.ndarray, rig) -> np.ndarray:
    """Darken toward the rim as the simulator's lens does (45 % at the circle)."""
    rays, valid = fisheye_model(rig.fisheye).pixel_rays()
    theta = np.arccos(np.clip(rays[..., 2], -1, 1))
    gain = np.where(valid, 1 - 0.45 * (theta / math.radians(91.0)) ** 2.5, 0)
    return np.clip(bgr * gain[..., None], 0, 255).astype(np.uint8)


def _reach_at_the_rim(mask: np.ndarray, truth: np.ndarray, valid: np.ndarray,
                      margin_px: int = 3) -> tuple[float, float]:
    """
    (left, right).

    Share of the image rows whose true floor meets the image circle on that side (its outermost
    margin_px pixels) where the mask meets it too.
    """
    shares = []
    for side in (0, -1):
        hits = rows = 0
        for r in range(mask.shape[0]):
            cols = np.flatnonzero(valid[r])
            if len(cols) < 2 * margin_px:
                continue
            edge = cols[:margin_px] if side == 0 else cols[-margin_px:]
            if truth[r, edge].all():
                rows += 1
                hits += bool(mask[r, edge].any())
        assert rows > 50, rows
        shares.append(hits / rows)
    return shares[0], shares[1]


def test_the_floor_is_followed_to_the_image_circle_at_both_sides(rig):
    # Pitched 30 deg down the fisheye's left and right rims look at the floor over ~150 rows each.
    room = render(rig, _wide_room(), pitch_deg=30.0)
    bgr = _vignetted(room.bgr, rig)
    stage1 = run_stage1(rig, room.depth_m)
    valid = fisheye_model(rig.fisheye).pixel_rays()[1]
    result = FloorExpander(rig).expand(bgr, stage1.plane, stage1.floor_mask,
                                       obstacle_points=stage1.obstacle_points)
    precision, recall = precision_recall(result.mask, room.truth)
    assert precision >= 0.98 and recall >= 0.95, (precision, recall)
    left, right = _reach_at_the_rim(result.mask, room.truth, valid)
    assert left >= 0.9 and right >= 0.9, (left, right)
    # Compared with the seed alone (no flood), the darkened rim is lost.
    seed_only = FloorExpander(rig, options=with_values(ExpansionOptions(),
                                                       {'flood.enabled': False}))
    alone = seed_only.expand(bgr, stage1.plane, stage1.floor_mask,
                             obstacle_points=stage1.obstacle_points)
    print('reach with the flood', (left, right), 'without',
          _reach_at_the_rim(alone.mask, room.truth, valid),
          'P R', precision, recall, precision_recall(alone.mask, room.truth))
    assert min(_reach_at_the_rim(alone.mask, room.truth, valid)) < min(left, right)


def test_flood_options_are_in_range():
    o = FloodOptions()
    assert 0 < o.similarity_step < 1 and o.value_step > 1 and o.max_floor_step > 0
