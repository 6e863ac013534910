# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Sector bin agreement and free-cell IoU against ground truth."""
from __future__ import annotations

import math

from guidance_nodes.scoring.sectors import free_iou
from guidance_nodes.scoring.sectors import resample_free
from guidance_nodes.scoring.sectors import sector_bin_agreement
import numpy as np
import pytest


def test_share_of_sectors_whose_bin_equals_the_truth():
    truth = [[0.5, 2.0, 20.0, 6.0, 14.0], [1.0, 1.0, 1.0, 1.0, 1.0]]
    # 7.5 -> '15' vs '7'; 1.2 -> '3' vs '1'
    pred = [[0.9, 2.9, 16.0, 7.5, 14.0], [1.2, 1.0, 0.2, 1.0, 1.0]]
    score = sector_bin_agreement(pred, truth)
    assert (score.matches, score.total) == (8, 10)
    assert score.share == pytest.approx(0.8)
    assert (
        score.per_sector['Front-left'] == pytest.approx(0.5) and score.per_sector['Front'] == 1.0
    )
    assert math.isnan(sector_bin_agreement(np.zeros((0, 5)), np.zeros((0, 5))).share)
    with pytest.raises(ValueError):
        sector_bin_agreement(np.zeros((2, 5)), np.zeros((3, 5)))


def test_free_iou_on_grids_of_different_resolution():
    # Truth: 0.1 m cells, free for 0 <= x < 4, |y| < 1. Ours: 0.05 m cells, free for 0 <= x < 3,
    # |y| < 1.
    truth = np.zeros((40, 80), bool)                       # y from -2, x from -2 (0.1 m)
    truth[10:30, 20:60] = True
    ours = np.full((80, 160), -1, np.int8)                 # y from -2, x from -2 (0.05 m)
    ours[20:60, 40:100] = 0
    iou = free_iou(ours, 0.05, (-2.0, -2.0), truth, 0.1, (-2.0, -2.0))
    assert iou == pytest.approx(3.0 / 4.0)
    region = np.zeros(ours.shape, bool)
    region[:, :100] = True                                 # only x < 3 m
    assert free_iou(ours, 0.05, (-2.0, -2.0), truth, 0.1, (-2.0, -2.0),
                    region=region) == pytest.approx(1.0)


def test_resampling_outside_the_truth_is_not_free():
    truth = np.ones((10, 10), bool)
    out = resample_free(truth, 0.1, (0.0, 0.0), (4, 4), 0.5, (-0.5, -0.5))
    assert out.tolist() == [[False] * 4, [False, True, True, False], [False, True, True, False],
                            [False] * 4]


@pytest.mark.parametrize('case, frame', [('clutter_office_unpaired', 0),
                                         ('door2_office_natural', 5)])
def test_the_simulators_walkable_cells_are_the_floor_its_true_mask_shows(case, frame):
    """
    The simulator's walkable cells are the floor its true mask shows, ahead of the wearer.

    Two truths made independently, from the scene's geometry (cells) and its rendering (the bag's
    mask pixels), agree ahead of the wearer (behind, the wearer's body hides floor in the mask).
    """
    from guidance_nodes import paths
    from guidance_nodes import topics
    from guidance_nodes.bag_reading import bag_info
    from guidance_nodes.bag_reading import messages
    from guidance_nodes.free_space import GridSpec
    from guidance_nodes.geometry.floor_frame import invert_transform
    from guidance_nodes.geometry.floor_frame import transform_points
    from guidance_nodes.rig import load_rig
    from guidance_nodes.scoring.sectors import WalkableTruth
    from guidance_nodes.sim import truth
    from guidance_nodes.sim.motion import fisheye_pose
    from msg_adapters import image_to_array
    bag = paths.bags_dir() / case
    rig = load_rig(bag / 'rig.yaml')
    walkable = WalkableTruth(bag_info(bag).custom_data['guidance_sim.case'], rig)
    message = list(messages(bag, (topics.TRUTH_FLOOR_MASK,)))[frame]
    mask = image_to_array(message.msg) > 127
    x, y = GridSpec().cell_centres()
    cells = walkable.cells(message.stamp_ns, x, y)
    X, Y = np.meshgrid(x, y)
    pose = walkable.world.pose_at(message.stamp_ns)
    T_fisheye_footprint = (invert_transform(fisheye_pose(pose.T_world_depth, rig.T_fisheye_depth))
                           @ truth.footprint_in_world(pose.T_world_depth)[1])
    uv, ok = walkable.model.project(transform_points(T_fisheye_footprint,
                                                     np.stack([X.ravel(), Y.ravel(),
                                                               np.zeros(X.size)], axis=1)))
    u, v = (np.rint(np.nan_to_num(uv[:, k], nan=-1)).astype(int) for k in (0, 1))
    ok &= (u >= 0) & (u < mask.shape[1]) & (v >= 0) & (v < mask.shape[0])
    shown = np.zeros(X.size, bool)
    shown[ok] = mask[v[ok], u[ok]]
    ahead = X.ravel() > 0.3
    cells, shown = cells.ravel()[ahead], shown[ahead]
    assert cells.sum() > 5000
    # a walkable cell shows floor in the mask ...
    assert (cells & shown).sum() >= 0.98 * cells.sum()
    # ... and the mask's floor is walkable cells
    assert (cells & shown).sum() >= 0.98 * shown.sum()
