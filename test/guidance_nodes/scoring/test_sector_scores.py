"""Sector bin agreement and free-cell IoU against ground truth."""
from __future__ import annotations

import math

import numpy as np
import pytest

from guidance_nodes.scoring.sectors import free_iou, resample_free, sector_bin_agreement


def test_share_of_sectors_whose_bin_equals_the_truth():
    truth = [[0.5, 2.0, 20.0, 6.0, 14.0], [1.0, 1.0, 1.0, 1.0, 1.0]]
    pred = [[0.9, 2.9, 16.0, 7.5, 14.0], [1.2, 1.0, 0.2, 1.0, 1.0]]   # 7.5 -> '15' vs '7'; 1.2 -> '3' vs '1'
    score = sector_bin_agreement(pred, truth)
    assert (score.matches, score.total) == (8, 10)
    assert score.share == pytest.approx(0.8)
    assert score.per_sector['Front-left'] == pytest.approx(0.5) and score.per_sector['Front'] == 1.0
    assert math.isnan(sector_bin_agreement(np.zeros((0, 5)), np.zeros((0, 5))).share)
    with pytest.raises(ValueError):
        sector_bin_agreement(np.zeros((2, 5)), np.zeros((3, 5)))


def test_free_iou_on_grids_of_different_resolution():
    # Truth: 0.1 m cells, free for 0 <= x < 4, |y| < 1. Ours: 0.05 m cells, free for 0 <= x < 3, |y| < 1.
    truth = np.zeros((40, 80), bool)                       # y from -2, x from -2 (0.1 m)
    truth[10:30, 20:60] = True
    ours = np.full((80, 160), -1, np.int8)                 # y from -2, x from -2 (0.05 m)
    ours[20:60, 40:100] = 0
    iou = free_iou(ours, 0.05, (-2.0, -2.0), truth, 0.1, (-2.0, -2.0))
    assert iou == pytest.approx(3.0 / 4.0)
    region = np.zeros(ours.shape, bool)
    region[:, :100] = True                                 # only x < 3 m
    assert free_iou(ours, 0.05, (-2.0, -2.0), truth, 0.1, (-2.0, -2.0), region=region) == pytest.approx(1.0)


def test_resampling_outside_the_truth_is_not_free():
    truth = np.ones((10, 10), bool)
    out = resample_free(truth, 0.1, (0.0, 0.0), (4, 4), 0.5, (-0.5, -0.5))
    assert out.tolist() == [[False] * 4, [False, True, True, False], [False, True, True, False], [False] * 4]


def test_the_true_free_cells_of_a_true_mask_score_iou_1_against_the_same_grid():
    from guidance_nodes import paths
    from guidance_nodes.geometry.camera_models import fisheye_model
    from guidance_nodes.geometry.floor_frame import FloorPlane, footprint_transform, invert_transform
    from guidance_nodes.free_space import GridSpec, compute_free_space
    from guidance_nodes.rig import load_rig
    from guidance_nodes.scoring.sectors import true_free_cells
    rig = load_rig(paths.default_rig_file())
    model = fisheye_model(rig.fisheye)
    plane = FloorPlane(np.array([0.0, -math.cos(math.pi / 4), -math.sin(math.pi / 4)]), 1.3)
    T = invert_transform(rig.T_fisheye_depth @ footprint_transform(plane))
    rays, valid = model.pixel_rays()
    d = rays.reshape(-1, 3).astype(np.float64) @ T[:3, :3].T
    down = valid.ravel() & (d[:, 2] < -1e-6)
    t = -T[2, 3] / np.where(down, d[:, 2], -1.0)
    x, y = T[0, 3] + t * d[:, 0], T[1, 3] + t * d[:, 1]
    mask = np.where(down & (x > -1) & (x < 5) & (np.abs(y) < 1.5), 255, 0).astype(np.uint8).reshape(960, 1280)
    spec = GridSpec()
    truth = true_free_cells(mask, plane, rig.T_fisheye_depth, model, spec)
    X, Y = np.meshgrid(*spec.cell_centres())
    assert truth[(X > 0.5) & (X < 4.8) & (np.abs(Y) < 1.3)].all() and not truth[X > 5.3].any()
    cells = compute_free_space(mask, plane, rig.T_fisheye_depth, model, None, spec).cells
    assert free_iou(cells, spec.resolution_m, spec.origin_xy, truth, spec.resolution_m, spec.origin_xy) == 1.0
    half = np.where(X < 2.5, cells, -1).astype(np.int8)      # a grid that saw only the near half
    assert 0.3 < free_iou(half, spec.resolution_m, spec.origin_xy, truth, spec.resolution_m, spec.origin_xy) < 0.7
